// Constant normal stress by a velocity servo on the driver's top row, and shear at constant
// velocity in +X, kinematically or through a spring.
#pragma once
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "drive/controller.hpp"

namespace gouge {

struct DriveSettings {
  std::string mode = "kinematic";  // kinematic | spring | off
  double velocity = 0.004;         // shear velocity V (L0/t0), +X
  double spring_stiffness = 1e6;   // spring mode: stiffness between the load point and the row
  bool servo = true;
  double normal_stress = 6000.0;   // target (40 MPa)
  // Servo (proportional-integral): v_y = -gain (e + I / integral_time), e = sigma_target -
  // sigma_measured, I = integral of e dt, clipped to +-max_speed. The gain gives a time
  // constant h / (gain K) of about 0.013 t0 for h ~ 6, K ~ 2.3e6, four times the layer's
  // elastic transit time h / c; the integral term removes the offset a steadily dilating or
  // compacting layer would otherwise need (integral_time = 0 switches it off).
  double servo_gain = 2e-4;
  double integral_time = 0.05;
  double servo_max_speed = 0.5;
  // While the measured stress is below a tenth of the target (nothing touches yet), close in
  // at this speed instead (0 = off); pack uses it to reach the loose gouge quickly.
  double approach_speed = 0.0;
  std::string group = "driver_top";

  void register_keys(ConfigSchema& schema);
};

// With drive.mode off and no servo a gouge scene runs freely, but its driven row is still
// the drive's: it is held at rest (mode off stops it along X, no servo along Y) instead of
// going on at the velocity the checkpoint stored. Returns how many rows were stopped.
std::size_t hold_drive_group(State& state, const DriveSettings& settings);

class ShearDrive : public Controller {
 public:
  enum class Mode { kinematic, spring, off };  // DriveSettings::mode
  ShearDrive(const DriveSettings& settings, const State& state);

  void before_step(Simulation& sim) override;
  void write(const h5::File& f) const override;
  void read(const h5::File& f) override;
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<ShearDrive>(*this); }

  // From the forces of the last step: stresses the block interior exerts on the driven row.
  double normal_stress() const { return normal_stress_; }
  double shear_stress() const { return shear_stress_; }
  double displacement() const { return displacement_; }  // travel of the driven row in X
  double area() const { return area_; }
  const std::vector<Index>& members(const Particles& p) const { return members_.rows(p); }
  double shear_velocity() const { return mode_ == Mode::off ? 0.0 : settings_.velocity; }
  // The normal stress the servo holds; 0 without a servo.
  double target_normal_stress() const { return settings_.servo ? settings_.normal_stress : 0.0; }

 private:
  void measure(const State& s);
  DriveSettings settings_;
  Mode mode_;  // settings_.mode, parsed once: before_step runs every step
  TrackedRows members_;
  double area_ = 1.0;
  double normal_stress_ = 0.0, shear_stress_ = 0.0;
  // Checkpointed state.
  double displacement_ = 0.0;   // X travel of the row since the drive began
  double load_point_ = 0.0;     // spring mode: X travel of the load point
  double row_velocity_x_ = 0.0; // spring mode: X velocity of the row
  double error_integral_ = 0.0; // servo: integral of the stress error
};

}  // namespace gouge
