// Critical time step: its value against the stability limit of velocity Verlet for the
// stiffest contact, that dt beyond it really is unstable, and that the engine refuses a
// configured dt above time.safety_fraction of it unless time.allow_unstable is set.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/error.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

// A sphere (r = 0.5, m = 4/3 pi r^3) squeezed between two walls x = 0 and x = 2 r - 2 d0: two
// springs kn in parallel, omega^2 = 2 kn / m, permanently in contact while the displacement
// stays below d0. Frictionless, undamped. A second, free sphere far away fixes nothing but
// makes the scene ordinary. The sphere starts displaced by A = 0.01 d0 at rest.
State squeezed_sphere(double kn, double dt, bool allow_unstable) {
  const double r = 0.5, d0 = 0.02;
  State s;
  s.box = open_box(Vec3(3, 3, 3));
  s.walls.push_back(PlaneWall{"left", Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3::Zero()});
  s.walls.push_back(PlaneWall{"right", Vec3(2 * r - 2 * d0, 0, 0), Vec3(-1, 0, 0), Vec3::Zero()});
  s.config = linear_config(kn, 0.0, 0.0, 1.0);
  s.config.time.dt = dt;
  s.config.time.allow_unstable = allow_unstable;
  add_sphere(s, 1, r, Vec3(r - d0 + 0.01 * d0, 1.5, 1.5));
  return s;
}

}  // namespace

// The highest contact frequency of two of the lightest spheres (mass m) on a linear spring kn
// is omega = sqrt(kn / m*) = sqrt(2 kn / m); with kt and rotation the tangential mode has
// 1/m_t = 1/m + 1/m + r^2/I + r^2/I = 7/m (I = 2/5 m r^2), omega_t = sqrt(7 kt / m).
// Velocity Verlet on x'' = -omega^2 x is stable iff omega dt < 2 (its amplification matrix has
// trace 2 - (omega dt)^2; e.g. Hairer, Lubich & Wanner 2006, or any MD text), so
//   dt_crit = 2 / max(omega_n, omega_t).
TEST(PhysicsTimeStep, CriticalStepIsTheVerletStabilityLimit) {
  const double kn = 1e5, m = sphere_mass(1.0, 0.5);
  // Value: normal mode only (kt = 0), and with a tangential mode that dominates.
  {
    Simulation sim(squeezed_sphere(kn, 1e-6, false));
    const double expected = 2.0 / std::sqrt(2.0 * kn / m);
    std::cout << "[timestep] critical dt " << sim.critical_dt() << ", 2/sqrt(2 kn/m) = " << expected << "\n";
    EXPECT_NEAR(sim.critical_dt() / expected, 1.0, 1e-12);
  }
  {
    State s = squeezed_sphere(kn, 1e-6, false);
    s.config.contact.kt = kn;
    Simulation sim(std::move(s));
    EXPECT_NEAR(sim.critical_dt() / (2.0 / std::sqrt(7.0 * kn / m)), 1.0, 1e-12);
  }
  // The same oscillator really is stable below and unstable above it: the squeezed sphere has
  // exactly omega^2 = 2 kn / m. Started at rest at x = A, velocity Verlet gives the recurrence
  // x_{n+1} = (2 - (omega dt)^2) x_n - x_{n-1} with x_1 = (1 - (omega dt)^2 / 2) A, so below
  // (omega dt = 1.8) x_n = A cos(n phi), cos phi = 1 - (omega dt)^2 / 2: bounded by A; above
  // (omega dt = 2.2) the roots are real, lambda = -2.42, and it grows by 2.42 per step.
  const double crit = 2.0 / std::sqrt(2.0 * kn / m);
  const double x_eq = 0.5 - 0.02, amp = 0.01 * 0.02;
  {
    Simulation sim(squeezed_sphere(kn, 0.9 * crit, true));
    double worst = 0.0;
    for (int k = 0; k < 20000; ++k) {
      sim.step();
      worst = std::max(worst, std::abs(sim.state().particles.position[0].x() - x_eq));
    }
    std::cout << "[timestep] dt = 0.9 dt_crit: max displacement " << worst / amp << " A over 20000 steps\n";
    EXPECT_LT(worst, amp * (1 + 1e-6));
  }
  {
    Simulation sim(squeezed_sphere(kn, 1.1 * crit, true));
    double worst = 0.0;
    bool guard = false;
    try {
      for (int k = 0; k < 200; ++k) {
        sim.step();
        worst = std::max(worst, std::abs(sim.state().particles.position[0].x() - x_eq));
      }
    } catch (const SimulationError&) {
      guard = true;  // the overlap guard or the box guard stopped the blow-up
    }
    std::cout << "[timestep] dt = 1.1 dt_crit: max displacement " << worst / amp << " A"
              << (guard ? " before a guard stopped the run" : "") << "\n";
    EXPECT_GT(worst, 50 * amp);
  }
}

// The refusal: dt > safety_fraction * dt_crit throws UsageError unless allow_unstable.
TEST(PhysicsTimeStep, RefusesUnsafeStepUnlessAllowed) {
  const double kn = 1e5, m = sphere_mass(1.0, 0.5);
  const double crit = 2.0 / std::sqrt(2.0 * kn / m);
  for (double safety : {0.5, 0.2, 1.0}) {
    auto make = [&](double dt, bool allow) {
      State s = squeezed_sphere(kn, dt, allow);
      s.config.time.safety_fraction = safety;
      return s;
    };
    EXPECT_THROW(Simulation sim(make(1.01 * safety * crit, false)), UsageError) << "safety " << safety;
    EXPECT_NO_THROW(Simulation sim(make(1.01 * safety * crit, true))) << "safety " << safety;
    EXPECT_NO_THROW(Simulation sim(make(0.99 * safety * crit, false))) << "safety " << safety;
    // dt_fraction above the safety fraction is refused the same way.
    State s = make(0.0, false);
    s.config.time.dt_fraction = 1.01 * safety;
    EXPECT_THROW(Simulation sim(std::move(s)), UsageError) << "safety " << safety;
  }
  // The message names the override.
  try {
    Simulation sim(squeezed_sphere(kn, crit, false));
    ADD_FAILURE() << "dt = dt_crit accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("time.allow_unstable"), std::string::npos) << e.what();
  }
}
