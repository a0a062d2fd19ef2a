// A sphere launched sliding without spin on a frictional floor under gravity comes to pure
// rolling at 5/7 of its launch speed (classical rigid-body result, e.g. Routh, Dynamics of a
// System of Rigid Bodies, 1905, or any billiards text).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

// While sliding the friction force is mu m g against the motion, so
//   v(t) = v0 - mu g t,   R Omega(t) = (5/2) mu g t   (Omega: rolling spin, -w_z here),
// and the slip velocity u = v - R Omega = v0 - (7/2) mu g t vanishes at t_r = 2 v0 / (7 mu g).
// Afterwards friction and gravity both pass through the contact point, so the angular momentum
// about it, m v R + I Omega = m v0 R, is conserved; with Omega = v / R that gives v = 5/7 v0.
// After sticking, the tangential spring (loaded to mu m g at that moment) oscillates; since
// m v R + I Omega is conserved, v = 5/7 v0 + 2/7 u with u oscillating about 0, so we compare the
// time average of v over many spring periods.
// Setup: floor y = 0, sphere at its static overlap m g / kn (so the normal force is m g from the
// first step and there is no normal bounce), no damping.
TEST(PhysicsRolling, SlidingSphereReachesFiveSeventhsAtPredictedTime) {
  const double R = 0.5, kn = 1e6, kt = 1e6, g = 9.81, v0 = 1.0;
  for (double mu : {0.2, 0.5}) {
    State s;
    s.box = open_box(Vec3(10, 4, 4));
    s.walls.push_back(PlaneWall{"floor", Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::Zero()});
    s.config = linear_config(kn, kt, mu, 1.0);
    s.config.gravity = Vec3(0, -g, 0);
    // Critical step 2 / sqrt(7 kt / m) (tangential mode); 0.1 of it gives ~ 1e3 steps to t_r.
    s.config.time.dt_fraction = 0.1;
    const double m = sphere_mass(1.0, R);
    add_sphere(s, 1, R, Vec3(1.0, R - m * g / kn, 2.0), Vec3(v0, 0, 0));
    Simulation sim(std::move(s));
    const double t_r = 2.0 * v0 / (7.0 * mu * g);
    const double dt = sim.dt();
    const auto& p = sim.state().particles;
    auto slip = [&] { return p.velocity[0].x() + R * p.angular_velocity[0].z(); };
    double t_stick = -1, u_prev = slip(), t_prev = 0.0;
    const std::int64_t total = static_cast<std::int64_t>(4.0 * t_r / dt);
    double v_sum = 0.0;
    std::int64_t v_count = 0;
    for (std::int64_t k = 0; k < total; ++k) {
      sim.step();
      const double u = slip(), t = sim.state().time;
      // The slip decreases linearly while sliding; interpolate its zero crossing.
      if (t_stick < 0 && u <= 0.0) t_stick = t_prev + (t - t_prev) * u_prev / (u_prev - u);
      u_prev = u;
      t_prev = t;
      if (t > 2.0 * t_r) {  // average over the last half (~ 2 t_r, dozens of spring periods)
        v_sum += p.velocity[0].x();
        ++v_count;
      }
    }
    ASSERT_GT(t_stick, 0.0);
    const double v_final = v_sum / v_count;
    const double v_err = std::abs(v_final - 5.0 / 7.0 * v0) / (5.0 / 7.0 * v0);
    const double t_err = std::abs(t_stick - t_r) / t_r;
    std::cout << "[rolling] mu=" << mu << " v_final=" << v_final << " theory " << 5.0 / 7.0 * v0
              << " (rel err " << v_err << "), t_roll=" << t_stick << " theory " << t_r << " (rel err " << t_err
              << "), " << t_r / dt << " steps to roll, final y overlap " << R - p.position[0].y() << "\n";
    EXPECT_LT(v_err, 0.005);
    EXPECT_LT(t_err, 0.02);
    // The sphere stays on the floor: overlap stays at m g / kn (no bounce).
    EXPECT_NEAR(R - p.position[0].y(), m * g / kn, 1e-3 * m * g / kn);
  }
}
