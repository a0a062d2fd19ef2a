#include "drive/shear_drive.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace gouge {

std::vector<Index> group_members(const Particles& p, const std::string& group) {
  const int g = p.find_group(group);
  if (g < 0) throw Error("the scene has no group '" + group + "'");
  std::vector<Index> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] == g) out.push_back(static_cast<Index>(i));
  if (out.empty()) throw Error("group '" + group + "' is empty");
  return out;
}

void DriveSettings::register_keys(ConfigSchema& s) {
  s.add("drive.mode", &mode, "shear drive of the driver's top row", {"kinematic", "spring", "off"});
  s.add("drive.velocity", &velocity, "shear velocity in +X (L0/t0)", Range::non_negative());
  s.add("drive.spring_stiffness", &spring_stiffness, "spring mode: drive spring stiffness", Range::positive());
  s.add("drive.group", &group, "group of kinematic particles that is driven");
  s.add("servo.enabled", &servo, "hold the normal stress with a velocity servo on the driven row");
  s.add("servo.normal_stress", &normal_stress, "target normal stress", Range::positive());
  s.add("servo.gain", &servo_gain, "servo gain: v_y = -gain (target - measured)", Range::positive());
  s.add("servo.integral_time", &integral_time, "servo integral time (0 = proportional only)",
        Range::non_negative());
  s.add("servo.max_speed", &servo_max_speed, "servo speed limit", Range::positive());
}

namespace {

// The schema admits only these three values (register_keys).
ShearDrive::Mode parse_mode(const std::string& mode) {
  if (mode == "kinematic") return ShearDrive::Mode::kinematic;
  if (mode == "spring") return ShearDrive::Mode::spring;
  if (mode == "off") return ShearDrive::Mode::off;
  throw Error("drive.mode '" + mode + "' is none of kinematic, spring, off");
}

}  // namespace

ShearDrive::ShearDrive(const DriveSettings& settings, const State& state)
    : settings_(settings), mode_(parse_mode(settings.mode)), members_(group_rows(state.particles, settings.group)) {
  for (Index i : members_.rows(state.particles))
    if (!state.particles.is_kinematic(i))
      throw UsageError("drive.group = '" + settings.group +
                       "' names a group with particles that are not kinematic: the drive moves a kinematic row "
                       "(the gouge scene's is driver_top)");
  area_ = state.box.edges[0] * state.box.edges[2];
  measure(state);
}

void ShearDrive::measure(const State& s) {
  Vec3 f = Vec3::Zero();
  for (Index i : members_.rows(s.particles)) f += s.particles.force[i];
  normal_stress_ = f[1] / area_;
  shear_stress_ = -f[0] / area_;
}

void ShearDrive::before_step(Simulation& sim) {
  State& s = sim.state();
  measure(s);
  const double dt = sim.dt();
  double vx = 0.0, vy = 0.0;
  if (mode_ == Mode::kinematic) {
    vx = settings_.velocity;
  } else if (mode_ == Mode::spring) {
    // The row moves as one body in X: M a = k (x_load - x_row) + F_x (symplectic Euler). Its
    // mass summed here, in storage order, as a run restarted at any step would sum it.
    double row_mass = 0.0;
    for (Index i : members_.rows(s.particles)) row_mass += s.particles.mass[i];
    const double fx = -shear_stress_ * area_;
    load_point_ += settings_.velocity * dt;
    row_velocity_x_ += dt * (settings_.spring_stiffness * (load_point_ - displacement_) + fx) / row_mass;
    vx = row_velocity_x_;
  }
  if (settings_.servo) {
    const double error = settings_.normal_stress - normal_stress_;
    const bool approaching = settings_.approach_speed > 0.0 && normal_stress_ < 0.1 * settings_.normal_stress;
    double integral_part = 0.0;
    if (settings_.integral_time > 0.0 && !approaching) {
      error_integral_ += error * dt;
      // Anti-windup: the integral alone never asks for more than the speed limit.
      const double limit = settings_.servo_max_speed * settings_.integral_time / settings_.servo_gain;
      error_integral_ = std::clamp(error_integral_, -limit, limit);
      integral_part = error_integral_ / settings_.integral_time;
    }
    vy = -settings_.servo_gain * (error + integral_part);
    vy = std::clamp(vy, -settings_.servo_max_speed, settings_.servo_max_speed);
    if (approaching) vy = -settings_.approach_speed;
  }
  for (Index i : members_.rows(s.particles)) s.particles.velocity[i] = Vec3(vx, vy, 0.0);
  displacement_ += vx * dt;
}

void ShearDrive::write(const h5::File& f) const {
  h5::create_group(f, "/gouge/drive");
  h5::set_attr(f, "/gouge/drive", "displacement", displacement_);
  h5::set_attr(f, "/gouge/drive", "load_point", load_point_);
  h5::set_attr(f, "/gouge/drive", "row_velocity_x", row_velocity_x_);
  h5::set_attr(f, "/gouge/drive", "error_integral", error_integral_);
  h5::set_attr(f, "/gouge/drive", "mode", settings_.mode);
}

void ShearDrive::read(const h5::File& f) {
  if (!h5::exists(f, "/gouge/drive")) return;  // a scene never sheared starts from zero travel
  displacement_ = h5::attr_double(f, "/gouge/drive", "displacement");
  load_point_ = h5::attr_double(f, "/gouge/drive", "load_point");
  row_velocity_x_ = h5::attr_double(f, "/gouge/drive", "row_velocity_x");
  if (h5::has_attr(f, "/gouge/drive", "error_integral"))
    error_integral_ = h5::attr_double(f, "/gouge/drive", "error_integral");
  const std::string stored_mode = h5::has_attr(f, "/gouge/drive", "mode") ? h5::attr_text(f, "/gouge/drive", "mode") : "";
  if (mode_ == Mode::spring && stored_mode != "spring") {
    // Switching to the spring: pre-stretch it to carry the present shear force, moving at V.
    load_point_ = displacement_ + shear_stress_ * area_ / settings_.spring_stiffness;
    row_velocity_x_ = settings_.velocity;
  }
}

std::size_t hold_drive_group(State& state, const DriveSettings& settings) {
  Particles& p = state.particles;
  const int g = p.find_group(settings.group);
  if (g < 0) return 0;
  std::size_t stopped = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.group[i] == g && p.is_kinematic(i) && p.velocity[i] != Vec3::Zero()) {
      p.velocity[i] = Vec3::Zero();
      ++stopped;
    }
  return stopped;
}

}  // namespace gouge
