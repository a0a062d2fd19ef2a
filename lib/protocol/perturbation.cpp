#include "protocol/perturbation.hpp"

#include <cmath>
#include <random>

#include "core/error.hpp"
#include "drive/controller.hpp"

namespace gouge {

namespace {
constexpr const char* kGroup = "/gouge/perturbation";

double attr_or_nan(const h5::File& f, const std::string& name) {
  if (!h5::has_attr(f, kGroup, name)) return NAN;
  const std::string text = h5::attr_text(f, kGroup, name);
  return text == "nan" ? NAN : std::stod(text);
}
}  // namespace

void PerturbationRecord::write(const h5::File& f) const {
  h5::create_group(f, kGroup);
  auto num = [&](const char* name, double v) {
    // NaN (no modulus file) is stored as the text "nan": attr_double refuses non-finite numbers.
    if (std::isfinite(v))
      h5::set_attr(f, kGroup, name, v);
    else
      h5::set_attr(f, kGroup, name, std::string("nan"));
  };
  h5::set_attr(f, kGroup, "start_checkpoint", start_checkpoint);
  h5::set_attr(f, kGroup, "start_sha256", start_sha256);
  num("start_time", start_time);
  num("amplitude", amplitude);
  num("frequency", frequency);
  num("duration", duration);
  num("vibration_start", vibration_start);
  num("taper", taper);
  h5::set_attr(f, kGroup, "direction", direction);
  h5::set_attr(f, kGroup, "envelope", envelope);
  h5::set_attr(f, kGroup, "group", group);
  num("bulk_modulus", bulk_modulus);
  num("density", density);
  num("sound_speed", sound_speed);
  num("wavelength", wavelength);
  num("strain", strain);
  num("mean_diameter", mean_diameter);
  num("null_jitter", null_jitter);
  h5::set_attr(f, kGroup, "null_seed", null_seed);
  num("dt", dt);
  num("match_after", match.after);
  num("match_mu_level", match.mu_level);
  num("match_min_drop", match.min_drop);
  if (reference) write_stick_metadata(f, std::string(kGroup) + "/reference", *reference);
  h5::set_attr(f, kGroup, "stop_reason", stop_reason);
  if (slip) {
    const std::string g = std::string(kGroup) + "/slip";
    h5::create_group(f, g);
    h5::set_attr(f, g, "t_start", slip->t_start);
    h5::set_attr(f, g, "t_end", slip->t_end);
    h5::set_attr(f, g, "mu_start", slip->mu_start);
    h5::set_attr(f, g, "mu_end", slip->mu_end);
    h5::set_attr(f, g, "drop", slip->drop);
  }
}

void PerturbationRecord::read(const h5::File& f) {
  if (!h5::exists(f, kGroup)) throw Error(f.path() + ": no /gouge/perturbation (not written by perturb)");
  auto text = [&](const char* name) { return h5::attr_text(f, kGroup, name); };
  start_checkpoint = text("start_checkpoint");
  start_sha256 = text("start_sha256");
  start_time = attr_or_nan(f, "start_time");
  amplitude = attr_or_nan(f, "amplitude");
  frequency = attr_or_nan(f, "frequency");
  duration = attr_or_nan(f, "duration");
  vibration_start = attr_or_nan(f, "vibration_start");
  taper = attr_or_nan(f, "taper");
  direction = text("direction");
  envelope = text("envelope");
  group = text("group");
  bulk_modulus = attr_or_nan(f, "bulk_modulus");
  density = attr_or_nan(f, "density");
  sound_speed = attr_or_nan(f, "sound_speed");
  wavelength = attr_or_nan(f, "wavelength");
  strain = attr_or_nan(f, "strain");
  mean_diameter = attr_or_nan(f, "mean_diameter");
  null_jitter = attr_or_nan(f, "null_jitter");
  null_seed = h5::attr_int(f, kGroup, "null_seed");
  dt = attr_or_nan(f, "dt");
  match.after = attr_or_nan(f, "match_after");
  match.mu_level = attr_or_nan(f, "match_mu_level");
  match.min_drop = h5::has_attr(f, kGroup, "match_min_drop") ? attr_or_nan(f, "match_min_drop") : 0.0;
  stop_reason = text("stop_reason");
  reference = read_stick_metadata(f, std::string(kGroup) + "/reference");
  slip.reset();
  const std::string s = std::string(kGroup) + "/slip";
  if (h5::exists(f, s)) {
    SlipEvent e{};
    e.t_start = h5::attr_double(f, s, "t_start");
    e.t_end = h5::attr_double(f, s, "t_end");
    e.mu_start = h5::attr_double(f, s, "mu_start");
    e.mu_end = h5::attr_double(f, s, "mu_end");
    e.drop = h5::attr_double(f, s, "drop");
    slip = e;
  }
}

void jitter_group(State& state, const std::string& group, double jitter, std::uint64_t seed) {
  std::mt19937_64 draws(seed);  // mt19937_64's sequence is fixed by the standard
  // 53 random bits to [-1, 1): std::uniform_real_distribution is not the same on every library.
  auto uniform = [&] { return 2.0 * static_cast<double>(draws() >> 11) * 0x1.0p-53 - 1.0; };
  for (Index i : group_members(state.particles, group))
  {
    for (int a = 0; a < 3; ++a) state.particles.position[i][a] += jitter * uniform();
    state.box.wrap(state.particles.position[i], state.particles.image[i]);
  }
}

}  // namespace gouge
