// The modulus probe on an elastic system with a known answer: a simple cubic lattice of
// equal spheres (spacing a, linear springs kn and kt, orientations fixed) between two lattice
// rows that stand for the blocks. In simple shear each vertical contact carries kt times its
// tangential displacement and nothing else changes to first order, so the gouge's shear
// stress (sigma_yx, the traction on planes parallel to the layer) is n kt gamma_gap / h for n
// gouge layers; in uniaxial compression the vertical
// contacts carry kn times their shortening. The probe measures the strain at the face rows
// over the gap h = n a - delta between their sphere surfaces, which spans n + 1 contact gaps:
//     G = n kt / ((n + 1) a),   M = n kn / ((n + 1) a),   K = M / 3
// (no Poisson coupling in a nearest-neighbour cubic lattice). The pre-load kn delta changes
// these only at order delta / a = 1e-4. Also: the settings that leave nothing to average are
// refused, an unphysical result is an error, and the probe leaves its input alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis/line_fit.hpp"
#include "core/error.hpp"
#include "protocol/modulus_probe.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

constexpr int kGougeLayers = 6, kCells = 4;
constexpr double kR = 0.5, kDelta = 1e-4, kKn = 1e5, kKt = 6e4;
constexpr double kA = 2 * kR - kDelta;

State cubic_layer() { return cubic_gouge_layer(kGougeLayers, kCells, kR, kDelta, kKn, kKt); }
GougeSceneSettings lattice_scene() { return cubic_gouge_scene(kR); }

ModulusProbeSettings quick_settings() {
  ModulusProbeSettings s;
  s.relax_steps = 1000;
  s.cycle_time = 0.4;  // ~30 elastic transit times h / c_s of the lattice
  return s;
}

}  // namespace

TEST(ModulusProbe, CubicLatticeMatchesClosedForm) {
  const Simulation sim(cubic_layer());
  const State before = sim.state();
  const ModulusProbeResult r = run_modulus_probe(sim, lattice_scene(), quick_settings(), false);
  const double factor = kGougeLayers / ((kGougeLayers + 1.0) * kA);
  const double g = kKt * factor, m = kKn * factor;
  std::cout << "[modulus probe] lattice G " << r.shear_modulus() << " (closed form " << g << "), K "
            << r.bulk_modulus << " (" << m / 3 << "), M " << r.p_wave_modulus << " (" << m << "), fit points "
            << r.cycle.fit_points << ", linearity " << r.linearity_difference << ", drift fraction "
            << r.control_drift_fraction << "\n";
  // The test exercises what it claims: a loop that was fitted, strained to the amplitude.
  EXPECT_GT(r.cycle.fit_points, 50);
  // The rows are held by contacts like the gouge: of the n + 3 gaps from the base to the top
  // row, the n + 1 between the faces take the face strain.
  const double face_share = (kGougeLayers + 1.0) / (kGougeLayers + 3.0);
  const double h = kGougeLayers * kA - kDelta, top = 8.6e-6 * h;
  EXPECT_NEAR(r.cycle.peak_strain, top * face_share / h, 0.01 * top * face_share / h);
  // The driving row feels the same traction: its stress against the face strain has the slope
  // G, within 5 %: one row's force keeps the residual ringing that the volume average smooths.
  const UnloadingFit boundary = fit_initial_unloading(r.cycle.curve.strain, r.cycle.curve.boundary_shear_stress,
                                                      quick_settings().unloading_fraction);
  EXPECT_NEAR(boundary.line.slope, g, 0.05 * g);
  EXPECT_NEAR(r.shear_modulus(), g, 0.02 * g);
  EXPECT_NEAR(r.p_wave_modulus, m, 0.02 * m);
  EXPECT_NEAR(r.bulk_modulus, m / 3, 0.02 * m / 3);
  EXPECT_NEAR(r.check_cycle.shear_modulus, g, 0.02 * g);
  EXPECT_LT(std::abs(r.linearity_difference), 0.01);
  EXPECT_LT(r.control_drift_fraction, 0.01) << "an elastic lattice at rest does not drift";
  EXPECT_LT(std::abs(r.relax_fn_change), 1e-6) << "the lattice starts in equilibrium";
  EXPECT_TRUE(r.warnings.empty());
  const double rho = kGougeLayers * kCells * kCells * sphere_mass(1.0, kR) /
                     (kCells * kA * kCells * kA * (kGougeLayers * kA - kDelta));
  EXPECT_NEAR(r.density, rho, 1e-9 * rho);
  EXPECT_NEAR(r.sound_speed, std::sqrt(r.bulk_modulus / r.density), 1e-12 * r.sound_speed);
  // RESULT.h5 round trip: what perturb --modulus reads is what the probe measured.
  const std::string path = ::testing::TempDir() + "modulus_probe_result.h5";
  Provenance prov;
  prov.tool = "test";
  write_modulus_result(path, r, quick_settings(), prov);
  const ModulusSummary back = read_modulus_result(path);
  EXPECT_EQ(back.bulk_modulus, r.bulk_modulus);
  EXPECT_EQ(back.shear_modulus, r.shear_modulus());
  EXPECT_EQ(back.density, r.density);
  EXPECT_EQ(back.sound_speed, r.sound_speed);
  std::remove(path.c_str());
  // The probe ran on its own copy.
  EXPECT_EQ(sim.state().step, before.step);
  EXPECT_EQ(sim.state().particles.position, before.particles.position);
}

TEST(ModulusProbe, RefusesSettingsThatLeaveNothingToAverage) {
  const Simulation sim(cubic_layer());
  ModulusProbeSettings s = quick_settings();
  s.ramp_time = 1e-300;  // issue 11 defect 13: 0 steps of ramp
  EXPECT_THROW(s.check(sim.dt()), UsageError);
  s = quick_settings();
  s.cycle_time = 50 * sim.dt();
  EXPECT_THROW(s.check(sim.dt()), UsageError);
  s = quick_settings();
  s.check_amplitude = s.shear_amplitude;
  EXPECT_THROW(s.check(sim.dt()), UsageError);
  EXPECT_NO_THROW(quick_settings().check(sim.dt()));
  // relax_steps below 1000 (defect 14: 1, 2, 10 divided by zero samples) is refused by the key.
  ConfigSchema schema;
  ModulusProbeSettings keys;
  keys.register_keys(schema);
  for (const char* v : {"1", "2", "10", "100", "999"})
    EXPECT_THROW(schema.apply({{"probe.relax_steps", v}}, "test"), UsageError) << v;
  EXPECT_NO_THROW(schema.apply({{"probe.relax_steps", "1000"}}, "test"));
}

TEST(ModulusProbe, UnphysicalResultsAreErrorsAndBoundsWarn) {
  const ModulusProbeSettings s;
  ModulusProbeResult good;
  good.strain = 5e-6;
  good.bulk_modulus = 2e6;
  good.p_wave_modulus = 3e6;
  good.density = 0.5;
  good.cycle.shear_modulus = 1e6;
  {
    ModulusProbeResult r = good;
    EXPECT_NO_THROW(judge_probe_result(r, s));
    EXPECT_TRUE(r.warnings.empty());
  }
  auto fails = [&](auto change) {
    ModulusProbeResult r = good;
    change(r);
    EXPECT_THROW(judge_probe_result(r, s), RefusedResult);
  };
  fails([](ModulusProbeResult& r) { r.bulk_modulus = -94e9 / 6666.67; });  // defect 13's K
  fails([](ModulusProbeResult& r) { r.cycle.shear_modulus = -1.0; });
  fails([](ModulusProbeResult& r) { r.bulk_modulus = std::nan(""); });
  fails([](ModulusProbeResult& r) { r.strain = 0.0; });
  fails([](ModulusProbeResult& r) { r.relax_ft_change = 0.3; });                 // not relaxed
  fails([](ModulusProbeResult& r) { r.linearity_difference = -0.6; });           // not linear
  ModulusProbeResult r = good;
  r.relax_fn_change = 0.05;
  r.linearity_difference = 0.08;
  r.control_drift_fraction = 0.2;
  judge_probe_result(r, s);
  EXPECT_EQ(r.warnings.size(), 3u);
}
