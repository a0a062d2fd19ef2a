#include "protocol/perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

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

// The record's numbers and words, each named once for writing and reading.
using Number = double PerturbationRecord::*;
using Word = std::string PerturbationRecord::*;
const std::vector<std::pair<const char*, Number>> kNumbers = {
    {"start_time", &PerturbationRecord::start_time},       {"amplitude", &PerturbationRecord::amplitude},
    {"frequency", &PerturbationRecord::frequency},         {"duration", &PerturbationRecord::duration},
    {"vibration_start", &PerturbationRecord::vibration_start}, {"taper", &PerturbationRecord::taper},
    {"bulk_modulus", &PerturbationRecord::bulk_modulus},   {"density", &PerturbationRecord::density},
    {"sound_speed", &PerturbationRecord::sound_speed},     {"wavelength", &PerturbationRecord::wavelength},
    {"strain", &PerturbationRecord::strain},               {"mean_diameter", &PerturbationRecord::mean_diameter},
    {"null_jitter", &PerturbationRecord::null_jitter},     {"dt", &PerturbationRecord::dt}};
const std::vector<std::pair<const char*, Word>> kWords = {
    {"start_checkpoint", &PerturbationRecord::start_checkpoint}, {"start_sha256", &PerturbationRecord::start_sha256},
    {"direction", &PerturbationRecord::direction},               {"envelope", &PerturbationRecord::envelope},
    {"group", &PerturbationRecord::group},                       {"stop_reason", &PerturbationRecord::stop_reason}};
const std::vector<std::pair<const char*, double SlipEvent::*>> kSlipNumbers = {
    {"t_start", &SlipEvent::t_start}, {"t_end", &SlipEvent::t_end},  {"mu_start", &SlipEvent::mu_start},
    {"mu_end", &SlipEvent::mu_end},   {"drop", &SlipEvent::drop}};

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
  for (const auto& [name, field] : kNumbers) num(name, this->*field);
  for (const auto& [name, field] : kWords) h5::set_attr(f, kGroup, name, this->*field);
  h5::set_attr(f, kGroup, "null_seed", null_seed);
  num("match_after", match.after);
  num("match_mu_level", match.mu_level);
  num("match_min_drop", match.min_drop);
  if (reference) write_stick_metadata(f, std::string(kGroup) + "/reference", *reference);
  if (slip) {
    const std::string g = std::string(kGroup) + "/slip";
    h5::create_group(f, g);
    for (const auto& [name, field] : kSlipNumbers) h5::set_attr(f, g, name, (*slip).*field);
  }
}

void PerturbationRecord::read(const h5::File& f) {
  if (!h5::exists(f, kGroup)) throw Error(f.path() + ": no /gouge/perturbation (not written by perturb)");
  for (const auto& [name, field] : kNumbers) this->*field = attr_or_nan(f, name);
  for (const auto& [name, field] : kWords) this->*field = h5::attr_text(f, kGroup, name);
  null_seed = h5::attr_int(f, kGroup, "null_seed");
  match.after = attr_or_nan(f, "match_after");
  match.mu_level = attr_or_nan(f, "match_mu_level");
  match.min_drop = h5::has_attr(f, kGroup, "match_min_drop") ? attr_or_nan(f, "match_min_drop") : 0.0;
  reference = read_stick_metadata(f, std::string(kGroup) + "/reference");
  slip.reset();
  const std::string g = std::string(kGroup) + "/slip";
  if (h5::exists(f, g)) {
    SlipEvent e{};
    for (const auto& [name, field] : kSlipNumbers) e.*field = h5::attr_double(f, g, name);
    slip = e;
  }
}

void PerturbSettings::register_keys(ConfigSchema& s) {
  vibration.register_keys(s);
  match.register_keys(s);
  s.add("vibration.start_fraction", &start_fraction,
        "start the vibration at this fraction of the reference event's stick phase (from /gouge/stick) instead of "
        "vibration.start; < 0: not used",
        Range{-1.0, 1.0}, false);
  s.add("max-duration", &max_duration,
        "longest run (t0); 0: twice the reference's remaining stick time plus the vibration, at least 1",
        Range::non_negative(), false);
  s.add("null.jitter", &null_jitter, "null-ensemble member: random gouge displacements up to this (L0)",
        Range{0.0, 1e-3}, false);
  s.add("null.seed", &null_seed, "seed of the null-ensemble displacements", Range{0, 9e18}, false);
}

PerturbationPlan plan_perturbation(const PerturbSettings& s, const std::string& in, const State& start) {
  PerturbationPlan plan;
  PerturbationRecord& r = plan.record;
  {
    const h5::File f = h5::File::open_read(in);
    r.reference = read_stick_metadata(f);
  }
  r.start_checkpoint = in;
  r.start_time = start.time;
  const VibrationSettings& v = s.vibration;
  if (s.start_fraction >= 0.0 && v.start >= 0.0) throw UsageError("give vibration.start or vibration.start_fraction, not both");
  if (s.start_fraction >= 0.0 && !r.reference)
    throw UsageError(in + ": vibration.start_fraction needs the stick-phase metadata /gouge/stick");
  const double t_v = s.start_fraction >= 0.0 ? r.reference->stick_start + s.start_fraction * (r.reference->slip_onset -
                                                                                                r.reference->stick_start)
                     : v.start >= 0.0        ? v.start
                                             : r.start_time;
  if (t_v < r.start_time)
    throw UsageError("vibration.start " + format_double(t_v) + " is before the checkpoint's time " +
                     format_double(r.start_time));
  plan.max_duration = s.max_duration;
  if (plan.max_duration == 0.0) {
    const double remaining = r.reference ? r.reference->slip_onset - r.start_time : 0.0;
    plan.max_duration = std::max(1.0, 2.0 * std::max(remaining, 0.0) + (t_v - r.start_time) + v.duration);
  }
  if (t_v + v.duration > r.start_time + plan.max_duration)
    throw UsageError("the vibration ends at t = " + format_double(t_v + v.duration) + ", after the run's end at " +
                     format_double(r.start_time + plan.max_duration) + " (--max-duration " +
                     format_double(plan.max_duration) + ")");
  r.match = match_for(r.reference, s.match, t_v, in);
  r.amplitude = v.amplitude;
  r.frequency = v.frequency;
  r.duration = v.duration;
  r.vibration_start = t_v;
  r.taper = v.taper;
  r.direction = v.direction;
  r.envelope = v.envelope;
  r.group = v.group;
  r.null_jitter = s.null_jitter;
  r.null_seed = s.null_seed;
  return plan;
}

void check_vibration(const VibrationSettings& v, double dt, double amplitude_limit) {
  const double steps_per_period = 1.0 / (v.frequency * dt);
  if (steps_per_period < 20)
    throw UsageError("frequency " + format_double(v.frequency) + " leaves " + format_double(steps_per_period) +
                     " time steps per period (at least 20 needed): at dt " + format_double(dt) + " at most " +
                     format_double(1.0 / (20 * dt)) + " Hz");
  if (v.envelope == "flat" && std::abs(std::sin(2 * M_PI * v.frequency * v.duration)) > 1e-9)
    throw UsageError("a flat envelope must hold a whole number of half periods (F D = " +
                     format_double(v.frequency * v.duration) + "), or the row jumps back at its end");
  if (v.amplitude > amplitude_limit)
    throw UsageError("amplitude " + format_double(v.amplitude) + " would push the vibrated row into its neighbours " +
                     "beyond guard.max_overlap: at most " + format_double(amplitude_limit));
}

void record_strain(PerturbationRecord& r, const LayerElasticity& e) {
  r.bulk_modulus = e.bulk_modulus;
  r.density = e.density;
  r.sound_speed = e.sound_speed();
  r.wavelength = e.wavelength(r.frequency);
  r.strain = e.strain(r.amplitude, r.frequency);
}

void jitter_group(State& state, const std::string& group, double jitter, std::uint64_t seed) {
  std::mt19937_64 draws(seed);  // mt19937_64's sequence is fixed by the standard
  // 53 random bits to [-1, 1): std::uniform_real_distribution is not the same on every library.
  auto uniform = [&] { return 2.0 * static_cast<double>(draws() >> 11) * 0x1.0p-53 - 1.0; };
  // By ascending id: the same seed moves the same sphere by the same vector however the file
  // stores its rows (the engine re-sorts them, neighbor.sort_every).
  std::vector<Index> members = group_members(state.particles, group);
  const std::vector<ParticleId>& id = state.particles.id;
  std::sort(members.begin(), members.end(), [&](Index a, Index b) { return id[a] < id[b]; });
  for (Index i : members) {
    for (int a = 0; a < 3; ++a) state.particles.position[i][a] += jitter * uniform();
    state.box.wrap(state.particles.position[i], state.particles.image[i]);
  }
  // The stored forces (and touching flags) belong to the positions before the moves.
  state.forces_valid = false;
}

}  // namespace gouge
