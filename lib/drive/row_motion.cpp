#include "drive/row_motion.hpp"

#include "core/error.hpp"

namespace gouge {

RowMotion::RowMotion(const State& s, const std::string& group, Profile profile)
    : members_(group_rows(s.particles, group)), profile_(std::move(profile)), start_(s.time) {
  for (Index i : members_.rows(s.particles))
    if (!s.particles.is_kinematic(i)) throw Error("group '" + group + "' holds particles that are not kinematic");
}

void RowMotion::set_profile(Profile profile, double start_time) {
  profile_ = std::move(profile);
  start_ = start_time;
}

void RowMotion::before_step(Simulation& sim) {
  const Vec3 v = profile_(sim.state().time - start_);
  Particles& p = sim.state().particles;
  for (Index i : members_.rows(p)) p.velocity[i] = v;
  displacement_ += v * sim.dt();
}

Vec3 RowMotion::total_force(const State& s) const {
  Vec3 f = Vec3::Zero();
  for (Index i : members_.rows(s.particles)) f += s.particles.force[i];
  return f;
}

}  // namespace gouge
