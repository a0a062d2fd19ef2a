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
  // Servo: v_y = -gain (sigma_target - sigma_measured), clipped to +-max_speed. The default
  // gives a time constant h / (gain K) of about 0.01 t0 for a layer of h ~ 5, K ~ 3e6.
  double servo_gain = 2e-4;
  double servo_max_speed = 0.5;
  std::string group = "driver_top";

  void register_keys(ConfigSchema& schema);
};

class ShearDrive : public Controller {
 public:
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
  const std::vector<Index>& members() const { return members_; }
  double shear_velocity() const { return settings_.mode == "off" ? 0.0 : settings_.velocity; }
  bool active() const { return settings_.mode != "off" || settings_.servo; }

 private:
  void measure(const State& s);
  DriveSettings settings_;
  std::vector<Index> members_;
  double area_ = 1.0, row_mass_ = 0.0;
  double normal_stress_ = 0.0, shear_stress_ = 0.0;
  // Checkpointed state.
  double displacement_ = 0.0;   // X travel of the row since the drive began
  double load_point_ = 0.0;     // spring mode: X travel of the load point
  double row_velocity_x_ = 0.0; // spring mode: X velocity of the row
};

}  // namespace gouge
