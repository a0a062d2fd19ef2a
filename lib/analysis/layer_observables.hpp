// Macroscopic state of the gouge layer at one instant: stresses on the driven row, friction,
// thickness, packing fraction, kinetic energy, coordination number, inertia number.
#pragma once
#include <string>
#include <vector>

#include "drive/shear_drive.hpp"
#include "engine/simulation.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

struct LayerSample {
  double displacement, shear_stress, normal_stress, mu, thickness, packing_fraction, core_packing_fraction,
      gouge_ke, coordination, inertia_number, total_energy;
  std::vector<double> values() const {
    return {displacement, shear_stress,   normal_stress, mu,           thickness, packing_fraction,
            core_packing_fraction, gouge_ke, coordination, inertia_number, total_energy};
  }
  static std::vector<std::string> names() {
    return {"displacement", "shear_stress", "normal_stress", "mu", "thickness", "packing_fraction",
            "core_packing_fraction", "gouge_kinetic_energy", "coordination_number", "inertia_number",
            "total_energy"};
  }
};

class LayerProbe {
 public:
  LayerProbe(const State& s, const GougeSceneSettings& scene);
  LayerSample sample(const Simulation& sim, const ShearDrive& drive, double shear_velocity) const;
  // Solid fraction of the gouge in a slab one largest grain diameter away from both faces
  // (the boundary roughness does not enter).
  double core_packing_fraction(const State& s, const LayerGeometry& g) const;
  // Contacts per gouge particle (each gouge end of a contact, gouge_contacts.hpp, counts once).
  double coordination(const Simulation& sim) const;
  double gouge_volume() const { return gouge_volume_; }
  double gouge_mass() const { return gouge_mass_; }
  double mean_diameter() const { return mean_diameter_; }
  double particle_density() const { return particle_density_; }

 private:
  GougeSceneSettings scene_;
  std::vector<Index> gouge_;
  std::vector<std::uint8_t> is_gouge_;
  double gouge_volume_ = 0, gouge_mass_ = 0, mean_diameter_ = 0, particle_density_ = 0;
};

}  // namespace gouge

namespace gouge {

struct OverlapStats {
  long contacts = 0;
  double mean_fraction = 0, max_fraction = 0;  // overlap / smaller radius
};
OverlapStats overlap_stats(const Simulation& sim);

}  // namespace gouge
