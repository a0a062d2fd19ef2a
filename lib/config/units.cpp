#include "config/units.hpp"

#include <map>

namespace gouge {

namespace {
std::string lookup(const std::map<std::string, std::string>& table, const std::string& name) {
  const auto it = table.find(name);
  return it == table.end() ? std::string() : it->second;
}
}  // namespace

std::string unit_of_key(const std::string& key) {
  using namespace units::symbol;
  static const std::map<std::string, std::string> table = {
      {"contact.kn", std::string(kStress) + ", a modulus (" + kStiffness + " if scale_by_radius = false)"},
      {"contact.kt", std::string(kStress) + ", a modulus (" + kStiffness + " if scale_by_radius = false)"},
      {"contact.youngs_modulus", kStress},
      {"time.dt", kTime},
      {"neighbor.skin", kLength},
      {"damping.viscous", kRate},
      {"body.gravity", kAcceleration},
      {"scene.lx", kLength},
      {"scene.lz", kLength},
      {"scene.radius_min", kLength},
      {"scene.radius_max", kLength},
      {"scene.block_radius", kLength},
      {"scene.density", kDensity},
      {"scene.bond_kn", kStiffness},
      {"scene.bond_ks", kStiffness},
      {"drive.velocity", kVelocity},
      {"drive.spring_stiffness", kStiffness},
      {"servo.normal_stress", kStress},
      {"servo.gain", "L0^2 t0/M0 (velocity per stress)"},
      {"servo.integral_time", kTime},
      {"servo.max_speed", kVelocity},
      {"slip.merge_time", kTime},
      {"pack.damping", kRate},
      {"pack.max_duration", kTime},
      {"pack.speed_tolerance", kVelocity},
      {"pack.approach_speed", kVelocity},
      {"pack.check_every", kTime},
      {"output.series_every", kTime},
      {"output.checkpoint_every", kTime},
      {"output.checkpoint_times", kTime},
      {"output.stick_snapshot_every", kTime},
      {"duration", kTime},
      {"probe.ramp_time", kTime},
      {"probe.cycle_time", kTime},
      {"output.frame_every", kTime},
      {"output.frame_start", kTime},
      {"output.frame_end", kTime},
      {"amplitude", kLength},
      {"frequency", std::string(kRate) + " (Hz)"},
      {"vibration.duration", kTime},
      {"vibration.start", kTime},
      {"max-duration", kTime},
      {"null.jitter", kLength},
  };
  return lookup(table, key);
}

}  // namespace gouge
