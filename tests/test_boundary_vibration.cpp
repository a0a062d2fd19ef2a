// The boundary vibration prescribes positions: a kinematic row follows u(t) = A w(s) sin(2 pi F t')
// at every step, to round-off, for every envelope (also across the periodic boundary), and is
// back at rest when the interval ends; its state survives a checkpoint round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "core/error.hpp"
#include "drive/boundary_vibration.hpp"
#include "io/checkpoint.hpp"
#include "scene_builders.hpp"

namespace gouge {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Three kinematic spheres (group "base") touching a free sphere above them, in a box periodic in X.
State row_scene() {
  State s;
  s.box = test::open_box(Vec3(6, 6, 6));
  s.box.periodic = {true, false, false};
  s.config = test::linear_config(1e5);
  const int base = s.particles.group_index("base");
  s.particles.group_index("free");
  for (int k = 0; k < 3; ++k) {
    const Index i = s.particles.add(k + 1, base, 0.5, 1.0, Vec3(0.5 + 2.0 * k, 1.0, 3.0), kKinematic);
    (void)i;
  }
  // The first sits 1e-9 from X = 0: a vibration along X carries it across the boundary.
  s.particles.position[0][0] = 1e-9;
  s.particles.add(10, 1, 0.5, 1.0, Vec3(2.5, 1.98, 3.0));
  return s;
}

VibrationSettings settings(const std::string& axis, const std::string& envelope) {
  VibrationSettings v;
  v.amplitude = 1e-3;
  v.frequency = 50;
  v.duration = 0.1;
  v.direction = axis;
  v.envelope = envelope;
  v.taper = 0.4;
  v.group = "base";
  return v;
}

double unwrapped(const State& s, Index i, int a) {
  return s.particles.position[i][a] + (s.box.periodic[a] ? s.particles.image[i][a] * s.box.edges[a] : 0.0);
}

TEST(EnvelopeWeight, ShapesAndBounds) {
  EXPECT_DOUBLE_EQ(envelope_weight(Envelope::hann, 0, 0.5), 1.0);
  EXPECT_NEAR(envelope_weight(Envelope::hann, 0, 0.25), 0.5, 1e-15);
  EXPECT_EQ(envelope_weight(Envelope::hann, 0, 0.0), 0.0);
  EXPECT_EQ(envelope_weight(Envelope::hann, 0, 1.5), 0.0);
  EXPECT_EQ(envelope_weight(Envelope::flat, 0, 0.3), 1.0);
  // Tukey with taper 0.4: the tapers take 0.2 at each end, the top is flat in between.
  EXPECT_EQ(envelope_weight(Envelope::tukey, 0.4, 0.5), 1.0);
  EXPECT_EQ(envelope_weight(Envelope::tukey, 0.4, 0.2), 1.0);
  EXPECT_NEAR(envelope_weight(Envelope::tukey, 0.4, 0.1), 0.5, 1e-15);
  EXPECT_NEAR(envelope_weight(Envelope::tukey, 0.4, 0.9), 0.5, 1e-15);
}

class RowFollowsFormula : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(RowFollowsFormula, EveryStepToRoundOff) {
  const auto [axis_name, envelope] = GetParam();
  State s = row_scene();
  Simulation sim(s);
  const double t_v = sim.state().time + 5 * sim.dt();  // starts a few steps into the run
  VibrationSettings v = settings(axis_name, envelope);
  v.start = t_v;
  BoundaryVibration shaker(v, sim.state(), 0.0);
  const int a = v.axis();
  // By id: the engine may sort its storage during the run (neighbor.sort_every).
  std::map<ParticleId, Vec3> rest;
  for (Index i : shaker.members(sim.state().particles)) rest[sim.state().particles.id[i]] = sim.state().particles.position[i];
  const std::int64_t steps = std::llround((5 * sim.dt() + v.duration) / sim.dt()) + 20;
  double worst = 0, largest = 0;
  int moved_steps = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    shaker.before_step(sim);
    sim.step();
    const double t = sim.state().time;
    const double s_rel = (t - t_v) / v.duration;
    const double expect = s_rel >= 0 && s_rel <= 1
                              ? v.amplitude * envelope_weight(v.envelope_kind(), v.taper, s_rel) *
                                    std::sin(2 * kPi * v.frequency * (t - t_v))
                              : 0.0;
    EXPECT_EQ(shaker.displacement_at(t), expect);
    for (Index i : shaker.members(sim.state().particles)) {
      const Vec3& x0 = rest.at(sim.state().particles.id[i]);
      const double u = unwrapped(sim.state(), i, a) - x0[a];
      worst = std::max(worst, std::abs(u - expect));
      largest = std::max(largest, std::abs(u));
      for (int b = 0; b < 3; ++b)
        if (b != a) {
          EXPECT_EQ(sim.state().particles.position[i][b], x0[b]) << "off-axis motion";
        }
    }
    if (std::abs(expect) > 0) ++moved_steps;
  }
  EXPECT_GT(moved_steps, 100) << "the vibration must actually run";
  EXPECT_GT(largest, 0.5 * v.amplitude) << "the row must swing by about A";
  EXPECT_LT(worst, 1e-14) << "positions follow the formula to round-off";
  // At rest again: back where it started, and no velocity left.
  for (Index i : shaker.members(sim.state().particles)) {
    EXPECT_NEAR(unwrapped(sim.state(), i, a), rest.at(sim.state().particles.id[i])[a], 1e-14);
    shaker.before_step(sim);
    EXPECT_EQ(sim.state().particles.velocity[i].norm(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Envelopes, RowFollowsFormula,
                         ::testing::Combine(::testing::Values("x", "y", "z"),
                                            ::testing::Values("hann", "tukey", "flat")));

TEST(BoundaryVibration, ZeroAmplitudeLeavesTheRowAlone) {
  State s = row_scene();
  Simulation sim(s);
  VibrationSettings v = settings("y", "hann");
  v.amplitude = 0;
  BoundaryVibration shaker(v, sim.state(), sim.state().time);
  const auto before = sim.state().particles.position;
  for (int k = 0; k < 50; ++k) {
    shaker.before_step(sim);
    sim.step();
  }
  for (Index i : shaker.members(sim.state().particles)) EXPECT_EQ(sim.state().particles.position[i], before[i]);
}

TEST(BoundaryVibration, StateSurvivesACheckpoint) {
  State s = row_scene();
  Simulation sim(s);
  VibrationSettings v = settings("y", "hann");
  BoundaryVibration shaker(v, sim.state(), sim.state().time);
  for (int k = 0; k < 30; ++k) {
    shaker.before_step(sim);
    sim.step();
  }
  const std::string path = ::testing::TempDir() + "vibration_state.h5";
  write_checkpoint(path, sim.snapshot(), {}, Provenance{}, {&shaker});
  // A controller made from the moved state would take the moved positions as rest: read() restores them.
  BoundaryVibration restored(v, sim.state(), 123.0);
  read_parts(path, {&restored});
  EXPECT_EQ(restored.start_time(), shaker.start_time());
  for (double t : {0.01, 0.037, 0.08})
    EXPECT_EQ(restored.displacement_at(shaker.start_time() + t), shaker.displacement_at(shaker.start_time() + t));
  Simulation a = sim, b = sim;
  shaker.before_step(a);
  restored.before_step(b);
  for (Index i : shaker.members(sim.state().particles)) EXPECT_EQ(a.state().particles.velocity[i], b.state().particles.velocity[i]);
  // Another amplitude is another vibration: refused.
  VibrationSettings other = v;
  other.amplitude = 2e-3;
  BoundaryVibration wrong(other, sim.state(), 0.0);
  EXPECT_THROW(read_parts(path, {&wrong}), Error);
  std::remove(path.c_str());
}

TEST(BoundaryVibration, AmplitudeLimitFromTheNearestNeighbour) {
  State s = row_scene();
  Simulation sim(s);
  BoundaryVibration shaker(settings("y", "hann"), sim.state(), 0.0);
  // The free sphere sits 0.98 above the middle base sphere: overlap 0.02; the guard allows 0.1 r = 0.05.
  EXPECT_NEAR(shaker.amplitude_limit(sim.state()), 0.98 - 1.0 + 0.1 * 0.5, 1e-12);
}

}  // namespace
}  // namespace gouge
