#include "drive/boundary_vibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.hpp"

namespace gouge {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kGroup = "/gouge/vibration";
}  // namespace

void VibrationSettings::register_keys(ConfigSchema& s) {
  s.add("amplitude", &amplitude, "vibration amplitude A (L0)", Range::non_negative(), false);
  s.add("frequency", &frequency, "vibration frequency F (1/t0 = Hz)", Range::positive(), false);
  s.add("direction", &direction, "axis of the vibration displacement (y: normal to the layer)", {"x", "y", "z"},
        false);
  s.add("vibration.duration", &duration, "vibration duration D (t0)", Range::positive(), false);
  s.add("vibration.start", &start, "vibration start t_v (t0, absolute time; negative: the input's time)", {}, false);
  s.add("vibration.envelope", &envelope,
        "envelope w over the interval: hann = sin^2, tukey = cosine tapers around a flat top, flat = rectangular",
        {"hann", "tukey", "flat"}, false);
  s.add("vibration.taper", &taper, "tukey envelope: fraction of the interval in the two tapers", Range{0.0, 1.0, true},
        false);
  s.add("vibration.group", &group, "kinematic group that is vibrated", {}, false);
}

int VibrationSettings::axis() const { return direction == "x" ? 0 : direction == "y" ? 1 : 2; }

Envelope VibrationSettings::envelope_kind() const {
  return envelope == "hann" ? Envelope::hann : envelope == "tukey" ? Envelope::tukey : Envelope::flat;
}

double envelope_weight(Envelope kind, double taper, double s) {
  if (!(s >= 0.0 && s <= 1.0)) return 0.0;
  switch (kind) {
    case Envelope::hann: {
      const double r = std::sin(kPi * s);
      return r * r;
    }
    case Envelope::tukey: {
      const double edge = std::min(s, 1.0 - s), half = 0.5 * taper;
      return edge >= half ? 1.0 : 0.5 * (1.0 - std::cos(kPi * edge / half));
    }
    case Envelope::flat:
      return 1.0;
  }
  return 0.0;
}

BoundaryVibration::BoundaryVibration(const VibrationSettings& settings, const State& state, double default_start)
    : settings_(settings),
      axis_(settings.axis()),
      envelope_(settings.envelope_kind()),
      members_(group_rows(state.particles, settings.group)),
      rest_(members_.size()),
      start_(settings.start >= 0.0 ? settings.start : default_start) {
  const std::vector<Index>& rows = members_.rows(state.particles);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!state.particles.is_kinematic(rows[k]))
      throw UsageError("vibration.group = '" + settings.group +
                       "' names a group with particles that are not kinematic: the vibration moves a kinematic row "
                       "(the gouge scene's is substrate_base)");
    rest_[members_.slots()[k]] = unwrapped(state, rows[k]);
  }
}

double BoundaryVibration::unwrapped(const State& s, Index i) const {
  const double x = s.particles.position[i][axis_];
  return s.box.periodic[axis_] ? x + s.particles.image[i][axis_] * s.box.edges[axis_] : x;
}

double BoundaryVibration::displacement_at(double t) const {
  const double elapsed = t - start_;
  const double w = envelope_weight(envelope_, settings_.taper, elapsed / settings_.duration);
  if (w == 0.0) return 0.0;
  return settings_.amplitude * w * std::sin(2.0 * kPi * settings_.frequency * elapsed);
}

void BoundaryVibration::before_step(Simulation& sim) {
  State& s = sim.state();
  const double dt = sim.dt();
  // The step moves a kinematic particle by dt * v; the chord velocity lands it on the target
  // to round-off, and the error does not accumulate because every step aims at the formula.
  const double u = displacement_at(s.time + dt);
  const std::vector<Index>& rows = members_.rows(s.particles);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    Vec3& v = s.particles.velocity[rows[k]];
    v.setZero();
    v[axis_] = (rest_[members_.slots()[k]] + u - unwrapped(s, rows[k])) / dt;
  }
}

double BoundaryVibration::amplitude_limit(const State& s) const {
  const Particles& p = s.particles;
  std::vector<std::uint8_t> member(p.size(), 0);
  const std::vector<Index>& rows = members_.rows(p);
  for (Index i : rows) member[i] = 1;
  double limit = std::numeric_limits<double>::infinity();
  // A rigid shift of the row by A along the axis changes a pair distance by at most A.
  for (Index i : rows)
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (member[j]) continue;
      const double reach = p.radius[i] + p.radius[j];
      const Vec3 d = s.box.min_image(p.position[j] - p.position[i]);
      if (d.squaredNorm() > 4.0 * reach * reach) continue;
      const double allowed = s.config.guard.max_overlap * std::min(p.radius[i], p.radius[j]);
      limit = std::min(limit, d.norm() - reach + allowed);
    }
  return std::max(limit, 0.0);
}

void BoundaryVibration::write(const h5::File& f) const {
  h5::create_group(f, kGroup);
  h5::set_attr(f, kGroup, "amplitude", settings_.amplitude);
  h5::set_attr(f, kGroup, "frequency", settings_.frequency);
  h5::set_attr(f, kGroup, "direction", settings_.direction);
  h5::set_attr(f, kGroup, "duration", settings_.duration);
  h5::set_attr(f, kGroup, "start", start_);
  h5::set_attr(f, kGroup, "envelope", settings_.envelope);
  h5::set_attr(f, kGroup, "taper", settings_.taper);
  h5::set_attr(f, kGroup, "group", settings_.group);
  const std::vector<ParticleId>& ids = members_.ids();
  h5::write(f, std::string(kGroup) + "/particle_id", std::vector<std::int64_t>(ids.begin(), ids.end()), {{ids.size()}});
  h5::write(f, std::string(kGroup) + "/rest_position", rest_, {{rest_.size()}});
}

void BoundaryVibration::read(const h5::File& f) {
  if (!h5::exists(f, kGroup)) return;  // the input is a plain stick-phase checkpoint
  const auto text = [&](const char* name) { return h5::attr_text(f, kGroup, name); };
  // A resumed run must continue this very vibration.
  const std::map<std::string, double> stored_numbers = {
      {"amplitude", settings_.amplitude}, {"frequency", settings_.frequency}, {"duration", settings_.duration},
      {"taper", settings_.taper}};
  for (const auto& [name, value] : stored_numbers)
    if (h5::attr_double(f, kGroup, name.c_str()) != value)
      throw Error(f.path() + ": its vibration has another " + name + " (" + text(name.c_str()) + ")");
  if (text("direction") != settings_.direction || text("envelope") != settings_.envelope ||
      text("group") != settings_.group)
    throw Error(f.path() + ": its vibration has another direction, envelope or group");
  start_ = h5::attr_double(f, kGroup, "start");
  // Matched by id: the run that wrote the file may have stored its row in another order.
  const auto ids = h5::read_ints(f, std::string(kGroup) + "/particle_id", {members_.size()});
  const auto rest = h5::read_doubles(f, std::string(kGroup) + "/rest_position", {members_.size()});
  std::map<ParticleId, double> rest_of;
  for (std::size_t k = 0; k < ids.size(); ++k) rest_of[ids[k]] = rest[k];
  const std::vector<ParticleId>& mine = members_.ids();
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const auto it = rest_of.find(mine[k]);
    if (it == rest_of.end() || rest_of.size() != mine.size())
      throw Error(f.path() + ": its vibrated row holds other particles");
    rest_[k] = it->second;
  }
}

}  // namespace gouge
