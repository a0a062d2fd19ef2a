// Frame indifference (objectivity) of the tangential spring: a loaded, sticking contact carried
// through a rigid rotation keeps its force magnitudes, and its force turns with the pair.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

struct FrameResult {
  double max_fn_change, max_ft_change;  // relative, over the whole turn
  double direction_error;               // angle (rad) between co-rotated final and initial F_t
  double max_vt;                        // largest tangential slip velocity seen (should be 0)
};

// Two spheres (r = 0.5) pressed together along x (overlap 0.01), with a tangential spring
// s0 loaded at 45 degrees between y and z, friction mu = 10 (F_t / F_n = 0.2, so it sticks),
// no damping. The pair is carried through a quarter turn about `axis` (through its centre) in
// `steps` steps.
//
// A free pair cannot rotate rigidly (the contact pushes, it cannot supply the centripetal
// force), so the motion is prescribed: both spheres get mass 1e20 (contact forces of ~1e3 then
// change velocities by ~1e-20 per step, below round-off), and before every step each sphere
// gets the chord velocity that carries it exactly onto the circle x_c + R(Omega t) (x0 - x_c),
// and both get the spin w that cancels the tangential relative velocity at the contact point
// (w x n |d| = tangential part of v_j - v_i) plus the component Omega (a . n) n about the line
// of centres, which is the rigid rotation's own twist. This is a rigid rotation sampled at the
// steps: distance, hence normal force, is exact, and there is no slip.
// Expected (objectivity): |F_n|, |F_t| constant, and R(Omega t)^T F_t(t) = F_t(0).
FrameResult rotate_pair(const Vec3& axis_in, int steps) {
  const Vec3 axis = axis_in.normalized();
  const double r = 0.5, overlap = 0.01, kn = 1e5, kt = 1e5, mass = 1e20, dt = 1e-3;
  const Vec3 centre(5, 5, 5);
  State s;
  s.box = open_box(Vec3(10, 10, 10));
  s.config = linear_config(kn, kt, 10.0, 1.0);
  s.config.time.dt = dt;
  s.config.neighbor.skin = 0.05;
  s.particles.group_index("all");
  const double dist = 2 * r - overlap;
  const Vec3 x0[2] = {centre - 0.5 * dist * Vec3::UnitX(), centre + 0.5 * dist * Vec3::UnitX()};
  s.particles.add(1, 0, r, mass, x0[0]);
  s.particles.add(2, 0, r, mass, x0[1]);
  const Vec3 s0 = 0.002 * Vec3(0, 1, 1).normalized();  // displacement of 2 relative to 1
  s.contacts.push_back(ContactRecord{1, 2, TangentialHistory{s0, 0}});
  Simulation sim(std::move(s));

  // The law at the current state (springs not advanced): the last pass's forces to round-off.
  auto forces = [&](Vec3& ft, double& fn) {
    ASSERT_EQ(sim.candidate_pair_count(), 1u);
    int touching = 0;
    sim.for_each_touching_load([&](const ContactView&, const ContactLoad& load) {
      ++touching;
      fn = load.normal_force;
      ft = load.tangential_force;
    });
    ASSERT_EQ(touching, 1);
  };
  Vec3 ft0;
  double fn0;
  forces(ft0, fn0);
  EXPECT_NEAR(fn0, kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR((ft0 - kt * s0).norm(), 0.0, 1e-9 * kt * s0.norm());

  const double theta = 0.5 * M_PI / steps, omega = theta / dt;
  FrameResult out{0, 0, 0, 0};
  auto& p = sim.state().particles;
  for (int k = 0; k < steps; ++k) {
    const Eigen::AngleAxisd next((k + 1) * theta, axis);
    for (int i = 0; i < 2; ++i) p.velocity[i] = (centre + next * (x0[i] - centre) - p.position[i]) / dt;
    const Vec3 d = next * (x0[1] - x0[0]);
    const Vec3 n = d.normalized();
    Vec3 dv = p.velocity[1] - p.velocity[0];
    dv -= n * n.dot(dv);
    const Vec3 w = n.cross(dv) / d.norm() + omega * axis.dot(n) * n;
    p.angular_velocity[0] = p.angular_velocity[1] = w;
    sim.step();
    Vec3 ft;
    double fn;
    forces(ft, fn);
    out.max_fn_change = std::max(out.max_fn_change, std::abs(fn - fn0) / fn0);
    out.max_ft_change = std::max(out.max_ft_change, std::abs(ft.norm() - ft0.norm()) / ft0.norm());
    // Slip velocity at the contact point, as the force pass saw it.
    const double a = r - 0.5 * overlap;
    const Vec3 vrel = (p.velocity[1] - a * p.angular_velocity[1].cross(n)) - (p.velocity[0] + a * p.angular_velocity[0].cross(n));
    out.max_vt = std::max(out.max_vt, (vrel - n * n.dot(vrel)).norm());
    sim.for_each_touching([](const ContactView& c) { EXPECT_FALSE(c.history.sliding); });
  }
  Vec3 ft;
  double fn;
  forces(ft, fn);
  const Vec3 back = Eigen::AngleAxisd(-steps * theta, axis) * ft;  // to the co-rotating frame
  out.direction_error = std::atan2(back.cross(ft0).norm(), back.dot(ft0));
  // Unless the axis is the line of centres (the spheres then only spin), the centres travel
  // ~0.8, so the pair list is rebuilt many times and must carry the history along.
  if (axis.cross(Vec3::UnitX()).norm() > 0.1) {
    EXPECT_GT(sim.diagnostics().neighbor_builds, 5) << "the pair list must be rebuilt during the turn";
  }
  return out;
}

}  // namespace

// The spring update first projects the spring onto the new tangent plane and restores its
// length (this turns it with the line of centres, to first order in the step rotation theta),
// then turns it about n by the twist angle (exact). Magnitudes are therefore kept to round-off;
// the direction error of the projection is O(theta^2) per step for a spring not aligned with
// the rotation plane, so O(theta) after a quarter turn: it must halve when the step count
// doubles. theta = (pi/2) / 1e5 = 1.6e-5 rad per step here. Measured: 6.2e-6 rad for the
// perpendicular axis (3.1e-6 at 2e5 steps), ~1e-15 for the pure twist, 2.5e-11 for the oblique
// axis (the first-order terms cancel there).
TEST(PhysicsFrame, StickingPairUnderRigidRotation) {
  const int steps = 100000;
  struct Case {
    const char* name;
    Vec3 axis;
  } cases[] = {{"perpendicular (z)", Vec3::UnitZ()},
               {"line of centres (x, twist only)", Vec3::UnitX()},
               {"oblique (1,1,1)", Vec3(1, 1, 1)}};
  for (const Case& c : cases) {
    const FrameResult r = rotate_pair(c.axis, steps);
    const FrameResult r2 = rotate_pair(c.axis, 2 * steps);
    std::cout << "[frame] axis " << c.name << ": max rel change |F_n| " << r.max_fn_change << ", |F_t| "
              << r.max_ft_change << "; direction error in the co-rotating frame " << r.direction_error
              << " rad (" << r2.direction_error << " with twice the steps); max slip velocity " << r.max_vt
              << "\n";
    EXPECT_LT(r.max_fn_change, 1e-6);
    EXPECT_LT(r.max_ft_change, 1e-6);
    EXPECT_LT(r.max_vt, 1e-9);
    // O(theta) with a constant of order one: theta = 1.6e-5.
    EXPECT_LT(r.direction_error, 1e-4);
    if (r.direction_error > 1e-9) {
      const double order = r.direction_error / r2.direction_error;
      EXPECT_GT(order, 1.7) << "direction error must fall ~linearly with the step rotation";
      EXPECT_LT(order, 2.3);
    }
  }
}
