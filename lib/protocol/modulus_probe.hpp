// Elastic moduli of the confined layer in a checkpoint, by the protocol of Ferdowsi et al.
// (section "shear modulus"): stop shearing, relax, then strain the layer a little through the
// driver's top row and read the stress of the gouge (contact virial, analysis/stress.hpp).
//
// Stopping: the drive velocity is 0 and the servo is off; the driver's top row is held where
// it is (a kinematic row at rest). Holding the row, rather than keeping the servo on, keeps
// the gouge thickness fixed, so the shear cycle is a pure shear and the servo's own response
// (time constant ~0.013 t0, comparable to the cycle) does not enter the stress-strain loop.
// What relaxation then does to the normal load is reported (relax_fn_change).
//
// From the relaxed state, each branch on its own copy of the simulation:
//  * bulk modulus K: a uniaxial compressive step of the top row, relaxed again; for an
//    isotropic medium any strain with volumetric part e_v changes the mean stress by K e_v, so
//    K = dp / e_v (and the P-wave modulus M = d sigma_yy / e_yy); density rho = gouge mass /
//    layer volume and sound speed sqrt(K / rho) as the paper defines them;
//  * shear modulus G: one load-unload cycle of the top row's X displacement, u = gamma_max h
//    (1 - cos(2 pi t / T)) / 2 (at rest at both ends); G is the slope of shear stress
//    (sigma_yx) against shear strain on the initial unloading part of the loop, from
//    gamma_max down to (1 - unloading_fraction) gamma_max (analysis/line_fit.hpp);
//  * the same cycle at a second, smaller amplitude (linearity check: both below 9e-6, where
//    the paper found G independent of the amplitude);
//  * a control with no strain for the same time, whose stress drift is what the loop would
//    show without any strain.
// Strains are measured at the face rows of the blocks (the gouge's own strain: the bonded
// blocks take a few per cent of the applied displacement); the applied strain (top-row
// displacement / gouge thickness, the paper's definition) is kept beside it.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "engine/simulation.hpp"
#include "io/provenance.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

struct ModulusProbeSettings {
  long relax_steps = 10000;    // relaxation after stopping, and after the K step (the paper's 10,000)
  double strain = 5e-6;        // uniaxial compressive strain of the K step
  double ramp_time = 0.005;    // the K step is applied at constant speed over this time
  double shear_amplitude = 8.6e-6;   // gamma_max of the shear cycle (the paper's)
  double check_amplitude = 4.3e-6;   // second amplitude for the linearity check (0: no check)
  double cycle_time = 0.05;          // duration T of the load-unload shear cycle (docs/calibration.md)
  double unloading_fraction = 0.5;   // part of the unloading swing fitted (from gamma_max toward 0)
  // Stated bounds: above a tolerance the probe warns (and says so in its output); above a
  // limit the result is not a modulus of a relaxed, linear layer and the probe fails.
  double relax_tolerance = 0.02;     // |relative change| of mean fn and mean |ft| over the relaxation
  double relax_limit = 0.2;
  double linearity_tolerance = 0.05; // |G(check) / G - 1|
  double linearity_limit = 0.5;
  double drift_tolerance = 0.1;      // control drift / stress change of the cycle
  void register_keys(ConfigSchema& s);
  // Refuses settings that leave nothing to average or fit at time step dt (UsageError).
  void check(double dt) const;
};

// Averages over the last fifth of a relaxation (sampled every 10 steps).
struct LayerAverages {
  double pressure = 0, sigma_yy = 0, thickness = 0;  // compression positive
  long samples = 0;
};

struct ContactForceMeans {
  double fn = 0, ft = 0;  // mean normal force and mean friction-force magnitude over the gouge contacts
  long contacts = 0;
};

// One recorded curve (relaxation or strain cycle), one entry per sample.
struct ProbeCurve {
  std::vector<double> time;            // since the start of the branch
  std::vector<double> applied_strain;  // top-row displacement / thickness
  std::vector<double> strain;          // face rows' relative displacement / thickness
  std::vector<double> shear_stress;    // gouge virial sigma_yx (traction in X on planes normal to Y)
  std::vector<double> boundary_shear_stress;  // -(force on the top row in X) / area
};

struct ShearCycleResult {
  double amplitude = 0;          // applied gamma_max
  double shear_modulus = 0;      // slope on the initial unloading, face strain
  double shear_modulus_stderr = 0;
  double applied_shear_modulus = 0;  // the same slope against the applied strain
  double peak_strain = 0;        // largest face strain
  long fit_points = 0;
  ProbeCurve curve;
};

struct ModulusProbeResult {
  // Relaxation
  ContactForceMeans relax_start, relax_end;
  double relax_fn_change = 0, relax_ft_change = 0;  // (end - start) / start
  std::vector<double> relax_time, relax_fn, relax_ft;
  // Bulk modulus step
  LayerAverages before, after;
  double strain = 0;             // volumetric (uniaxial) strain measured from the face rows
  double bulk_modulus = 0;       // K = dp / e_v
  double p_wave_modulus = 0;     // M = d sigma_yy / e_yy
  double density = 0;            // gouge mass / layer volume
  double sound_speed = 0;        // sqrt(K / rho)
  // Shear modulus
  ShearCycleResult cycle, check_cycle;  // check_cycle.amplitude == 0: no check run
  double linearity_difference = 0;      // G(check) / G - 1
  ProbeCurve control;
  double control_drift = 0;             // largest |stress - first stress| of the control
  double control_drift_fraction = 0;    // control_drift / (G gamma_max)
  double shear_modulus() const { return cycle.shear_modulus; }
  // Steps the probe integrated (all branches) and its wall time.
  long steps = 0;
  double wall_seconds = 0;
  std::vector<std::string> warnings;
};

// Runs the whole probe on a copy of the simulation's state; sim itself is not advanced.
// Throws Error when the result is unphysical (a modulus or the density not positive and
// finite, a relaxation or non-linearity above its limit); bounds above a tolerance give
// warnings in the result.
ModulusProbeResult run_modulus_probe(const Simulation& sim, const GougeSceneSettings& scene,
                                     const ModulusProbeSettings& s, bool show_progress);

// The checks that make a result an error (throws Error naming what is wrong) or a warning.
void judge_probe_result(ModulusProbeResult& r, const ModulusProbeSettings& s);

// One scalar of the result, declared once for the HDF5 attributes, the CSV and the summary.
struct ProbeQuantity {
  std::string name;
  double value;
  std::string unit;     // model unit (lib/core/units.hpp names), "1" for pure numbers
  double si_factor;     // value * si_factor is in si_unit
  std::string si_unit;
};
std::vector<ProbeQuantity> probe_quantities(const ModulusProbeResult& r, const ModulusProbeSettings& s);

// RESULT.h5 (layout in docs/checkpoint-format.md, "Modulus probe file"): root attributes of
// every quantity in model units, /units attributes naming them, the curves under /probe.
// Atomic like every output.
void write_modulus_result(const std::string& path, const ModulusProbeResult& r, const ModulusProbeSettings& s,
                          const Provenance& provenance);
// The scalars a later tool needs from RESULT.h5 (perturb --modulus FILE), in model units;
// a missing or non-finite attribute is an Error naming the file.
struct ModulusSummary {
  double bulk_modulus, shear_modulus, density, sound_speed;
};
ModulusSummary read_modulus_result(const std::string& path);

// A CSV of the quantities (quantity,value,unit,value_si,unit_si) under a '#' header with the
// provenance and the units.
void write_modulus_csv(std::ostream& out, const ModulusProbeResult& r, const ModulusProbeSettings& s,
                       const Provenance& provenance);
// RESULT.h5 (when `h5_path` is not empty) and the CSV (when `csv_path` is not empty), published
// together: both appear or neither.
void write_modulus_outputs(const std::string& h5_path, const std::string& csv_path, const ModulusProbeResult& r,
                           const ModulusProbeSettings& s, const Provenance& provenance);

}  // namespace gouge
