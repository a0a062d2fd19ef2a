// Elastic moduli of the confined layer from small strain steps applied through the driver's
// top row, with the drive and servo stopped: bulk modulus from a uniaxial compression step
// (for an isotropic medium any strain with volumetric part e_v changes the mean stress by
// K e_v), P-wave modulus from the normal-stress change.
#pragma once
#include "config/schema.hpp"
#include "engine/simulation.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

struct ModulusProbeSettings {
  long relax_steps = 10000;   // relaxation before and after the step (the paper's 10,000)
  double strain = 5e-6;       // uniaxial compressive strain of the gouge
  double ramp_time = 0.005;   // the step is applied at constant speed over this time
  void register_keys(ConfigSchema& s);
};

struct LayerAverages {
  double pressure = 0, sigma_yy = 0, thickness = 0;  // compression positive
};

struct BulkModulusResult {
  LayerAverages before, after;
  double strain;         // measured from the face rows
  double bulk_modulus;   // K = dp / e_v
  double p_wave_modulus; // M = d sigma_yy / e_yy
  double density;        // gouge mass / layer volume
  double sound_speed;    // sqrt(K / rho), as the paper defines it
};

BulkModulusResult measure_bulk_modulus(Simulation& sim, const GougeSceneSettings& scene,
                                       const ModulusProbeSettings& s, bool show_progress);

}  // namespace gouge
