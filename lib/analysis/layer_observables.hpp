// Macroscopic state of the gouge layer at one instant: stresses on the driven row, friction,
// thickness, packing fraction, kinetic energy, coordination number, inertia number, and
// whether the layer carries its load at all.
#pragma once
#include <string>
#include <vector>

#include "analysis/series.hpp"
#include "config/schema.hpp"
#include "drive/shear_drive.hpp"
#include "engine/simulation.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

// When a sample says nothing about friction: a layer that has lost its load (the driven row
// lifted off, or the stress collapsed in a violent slip) has no meaningful mu = tau / sigma_n,
// and a run far from the quasi-static regime is not the stick-slip the tools are built for.
struct LayerLoadSettings {
  double lost_fraction = 0.5;  // load lost: sigma_n below this fraction of servo.normal_stress (or <= 0)
  // Quasi-static regime: inertia number I below about 1e-3 (GDR MiDi, "On dense granular
  // flows", Eur. Phys. J. E 14 (2004) 341: I < 1e-3 quasi-static, 1e-3..1e-1 dense flow).
  double quasi_static_inertia = 1e-3;
  void register_keys(ConfigSchema& schema);
};

struct LayerSample {
  double displacement = 0, shear_stress = 0, normal_stress = 0, mu = 0, thickness = 0, packing_fraction = 0,
         core_packing_fraction = 0, gouge_ke = 0, coordination = 0, inertia_number = 0, total_energy = 0;
  bool load_lost = false;  // mu (and the inertia number) are NaN in such a sample

  // The series columns, each declared once: name, unit, meaning and the field it reads.
  struct Column {
    SeriesColumn declared;
    double (*value)(const LayerSample&);
  };
  static const std::vector<Column>& columns();
  static std::vector<SeriesColumn> declared_columns();
  std::vector<double> values() const;
};

// Sums over the gouge spheres of a state.
struct GougeTotals {
  double volume = 0, mass = 0, mean_diameter = 0;
  double particle_density() const { return mass / volume; }
};

class LayerProbe {
 public:
  LayerProbe(const State& s, const GougeSceneSettings& scene, const LayerLoadSettings& load = {});
  // The load counts as lost below lost_fraction of the drive's servo target (without a servo:
  // when sigma_n <= 0).
  LayerSample sample(const Simulation& sim, const ShearDrive& drive, double shear_velocity) const;
  // Solid fraction of the gouge in a slab one largest grain diameter away from both faces
  // (the boundary roughness does not enter).
  double core_packing_fraction(const State& s, const LayerGeometry& g) const;
  // Contacts per gouge particle (each gouge end of a contact, gouge_contacts.hpp, counts once).
  double coordination(const Simulation& sim) const;
  // Summed in s's storage order at each use: a run and its restart from a checkpoint store
  // their particles alike at every step, but not at their starts (the storage is re-sorted).
  GougeTotals totals(const State& s) const;
  const LayerLoadSettings& load_settings() const { return load_; }

 private:
  GougeSceneSettings scene_;
  LayerLoadSettings load_;
  TrackedRows gouge_;
};

}  // namespace gouge

namespace gouge {

struct OverlapStats {
  long contacts = 0;
  double mean_fraction = 0, max_fraction = 0;  // overlap / smaller radius
};
OverlapStats overlap_stats(const Simulation& sim);

}  // namespace gouge
