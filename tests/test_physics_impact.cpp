// Binary impacts against closed forms: linear spring-dashpot restitution and duration, Hertz
// duration and peak overlap, and oblique frictional impact on a wall (rigid-body impulse theory).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/error.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

struct ImpactResult {
  double restitution;  // separation / approach normal speed
  double duration;     // first touch to separation, interpolated between steps
  double peak_overlap;
  int steps_in_contact;
};

// Two spheres approaching head-on along x with relative speed v. Start and end of the contact
// are found by linear interpolation of the gap between the two steps that bracket the sign
// change: before the contact the gap is exactly linear in t (no force), and at separation the
// gap is linear to O(dt^2).
ImpactResult two_sphere_impact(const SimConfig& config, double r1, double r2, double v, bool fixed_dt,
                               double dt) {
  State s;
  s.box = open_box(Vec3(20, 20, 20));
  s.config = config;
  if (fixed_dt) s.config.time.dt = dt;
  const double gap0 = 0.05;
  add_sphere(s, 1, r1, Vec3(8, 10, 10), Vec3(0.5 * v, 0, 0));
  add_sphere(s, 2, r2, Vec3(8 + r1 + r2 + gap0, 10, 10), Vec3(-0.5 * v, 0, 0));
  Simulation sim(std::move(s));
  const double rs = r1 + r2;
  auto gap = [&] {
    const auto& p = sim.state().particles;
    return (p.position[1] - p.position[0]).norm() - rs;
  };
  double t_touch = -1, t_sep = -1, peak = 0;
  int in_contact = 0;
  double g_prev = gap(), t_prev = sim.state().time;
  const std::int64_t limit = 10000000;
  for (std::int64_t k = 0; k < limit && t_sep < 0; ++k) {
    sim.step();
    const double g = gap(), t = sim.state().time;
    if (g < 0) {
      ++in_contact;
      peak = std::max(peak, -g);
    }
    if (g_prev >= 0 && g < 0 && t_touch < 0) t_touch = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    if (g_prev < 0 && g >= 0 && t_touch >= 0) t_sep = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    g_prev = g;
    t_prev = t;
  }
  EXPECT_GT(t_sep, 0.0) << "spheres never separated";
  const auto& p = sim.state().particles;
  const double v_after = (p.velocity[1] - p.velocity[0]).x();  // > 0: separating
  return {v_after / v, t_sep - t_touch, peak, in_contact};
}

}  // namespace

// 1. Linear spring-dashpot. With k the normal stiffness, m* = m1 m2 / (m1 + m2) and
// c = 2 beta sqrt(k m*), beta = -ln e / sqrt(pi^2 + ln^2 e), the overlap obeys
// m* d'' + c d' + k d = 0 while d > 0, so (e.g. Schwager & Poeschel, Granular Matter 9 (2007)
// 465, or Tsuji et al., Powder Technol. 71 (1992) 239):
//   t_c = pi / omega_d,   omega_d = sqrt(k/m* - (c / 2m*)^2),
//   e   = exp(-(c / 2m*) t_c) = exp(-beta pi / sqrt(1 - beta^2)), exactly the configured e.
// Time step: this test is about the closed form itself, so it runs at dt_fraction = 0.002
// (omega_0 dt ~ 2e-3, ~1000 steps per contact), far inside the tolerances (0.5 % for e, 1 % for
// t_c) for either dashpot scheme; tests/test_contact_damping.cpp checks the restitution at the
// default step and its order in dt.
TEST(PhysicsImpact, LinearRestitutionAndDuration) {
  const double kn = 1e5, r1 = 0.5, r2 = 0.3, v = 1.0;
  const double m1 = sphere_mass(1.0, r1), m2 = sphere_mass(1.0, r2), meff = m1 * m2 / (m1 + m2);
  for (double e : {0.3, 0.7, 1.0}) {
    SimConfig c = linear_config(kn, 0.0, 0.0, e);
    c.time.dt_fraction = 0.002;
    const ImpactResult r = two_sphere_impact(c, r1, r2, v, false, 0.0);
    const double beta = e < 1.0 ? -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e)) : 0.0;
    const double damp = 2.0 * beta * std::sqrt(kn * meff);
    const double omega_d = std::sqrt(kn / meff - std::pow(damp / (2.0 * meff), 2));
    const double tc = M_PI / omega_d;
    const double e_err = std::abs(r.restitution - e) / e, t_err = std::abs(r.duration - tc) / tc;
    std::cout << "[linear impact] e=" << e << " measured e=" << r.restitution << " (rel err " << e_err
              << "), t_c=" << r.duration << " theory " << tc << " (rel err " << t_err << "), "
              << r.steps_in_contact << " steps in contact\n";
    EXPECT_LT(e_err, 0.005) << "e = " << e;
    EXPECT_LT(t_err, 0.01) << "e = " << e;
    RecordProperty("linear_e" + std::to_string(int(e * 10)) + "_rel_err", std::to_string(e_err));
  }
}

// 2. Hertz, elastic. F = 4/3 E* sqrt(R*) d^(3/2) (Johnson 1985, eq. 4.22). Energy conservation
// 1/2 m* v^2 = 8/15 E* sqrt(R*) d_max^(5/2) gives
//   d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
// and t_c = 2 int_0^dmax dd / sqrt(v^2 - (v^2) (d/d_max)^(5/2))
//         = 2 (d_max / v) int_0^1 (1 - x^(5/2))^(-1/2) dx = (4/5) B(2/5, 1/2) d_max / v
//         = 2.94328 d_max / v  (B = Beta function; Timoshenko & Goodier 1970, sec. 141)
//         = 2.94328 (15/16)^(2/5) (m*^2 / (R* E*^2 v))^(1/5) = 2.86827 (...)^(1/5).
// E* = E / (2 (1 - nu^2)) for two spheres of one material. dt = t_c / 4000: the force is
// continuous (no damping), so the duration and peak errors are O(dt^2) and interpolation only.
TEST(PhysicsImpact, HertzDurationAndPeakOverlap) {
  const double E = 1e7, nu = 0.25, r1 = 0.5, r2 = 0.3;
  const double Estar = E / (2.0 * (1.0 - nu * nu));
  const double Rstar = r1 * r2 / (r1 + r2);
  const double m1 = sphere_mass(1.0, r1), m2 = sphere_mass(1.0, r2), meff = m1 * m2 / (m1 + m2);
  // The constant from the Beta function, not a literal: (4/5) B(2/5,1/2).
  const double beta_fn = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double c_tc = 0.8 * beta_fn;
  EXPECT_NEAR(c_tc, 2.9432, 1e-4);
  EXPECT_NEAR(c_tc * std::pow(15.0 / 16.0, 0.4), 2.868, 1e-3);
  for (double v : {0.5, 2.0}) {
    const double dmax = std::pow(15.0 * meff * v * v / (16.0 * Estar * std::sqrt(Rstar)), 0.4);
    const double tc = c_tc * dmax / v;
    const double tc_formula = 2.86827 * std::pow(meff * meff / (Rstar * Estar * Estar * v), 0.2);
    EXPECT_NEAR(tc / tc_formula, 1.0, 1e-5);
    SimConfig c;
    c.contact.model = "hertz";
    c.contact.youngs_modulus = E;
    c.contact.poisson_ratio = nu;
    c.contact.mu_static = c.contact.mu_dynamic = 0.0;
    c.contact.restitution = 1.0;
    const ImpactResult r = two_sphere_impact(c, r1, r2, v, true, tc / 4000.0);
    const double t_err = std::abs(r.duration - tc) / tc, d_err = std::abs(r.peak_overlap - dmax) / dmax;
    std::cout << "[hertz impact] v=" << v << " t_c=" << r.duration << " theory " << tc << " (rel err "
              << t_err << "), d_max=" << r.peak_overlap << " theory " << dmax << " (rel err " << d_err
              << "), e=" << r.restitution << "\n";
    EXPECT_LT(t_err, 0.01);
    EXPECT_LT(d_err, 0.01);
    EXPECT_NEAR(r.restitution, 1.0, 1e-4);  // elastic: energy conservation
  }
}

namespace {

struct WallImpact {
  double vt, vn, spin_z;      // after the impact (vn > 0: leaving the wall)
  double surface_velocity;    // v_t + R w_z: slip velocity of the contact point after impact
  bool ever_slid = false, ever_stuck = false;
  int steps_in_contact = 0;
};

// A sphere of radius R, no spin, hits the fixed wall y = 0 (normal +y) with velocity
// (vt, -vn, 0). It starts exactly touching (gap 0), so the first contact step has overlap
// vn dt and spring vt dt: the ratio of tangential to normal spring force is the continuum one
// from the first step on.
WallImpact wall_impact(double kn, double kt, double mu, double R, double vt, double vn, double dt_fraction) {
  State s;
  s.box = open_box(Vec3(10, 10, 10));
  s.walls.push_back(PlaneWall{"floor", Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::Zero()});
  s.config = linear_config(kn, kt, mu, 1.0);
  s.config.time.dt_fraction = dt_fraction;
  add_sphere(s, 1, R, Vec3(5, R, 5), Vec3(vt, -vn, 0));
  Simulation sim(std::move(s));
  WallImpact out;
  bool touched = false;
  for (int k = 0; k < 10000000; ++k) {
    sim.step();
    bool touching = false;
    sim.for_each_wall_touching([&](const WallContactView& c) {
      touching = true;
      (c.history.sliding ? out.ever_slid : out.ever_stuck) = true;
    });
    if (touching) {
      touched = true;
      ++out.steps_in_contact;
    }
    if (touched && !touching) break;
  }
  const auto& p = sim.state().particles;
  out.vt = p.velocity[0].x();
  out.vn = p.velocity[0].y();
  out.spin_z = p.angular_velocity[0].z();
  out.surface_velocity = out.vt + R * out.spin_z;
  return out;
}

}  // namespace

// 3. Oblique impact of a spinless sphere on a fixed plane wall, rigid-body impulse theory
// (Maw, Barber & Fawcett, Wear 38 (1976) 101; Chung & Ooi, Granular Matter 13 (2011) 643,
// test 6; Thornton, Cummins & Cleary, Powder Technol. 233 (2013) 30).
// Axes: tangential x, wall normal +y; the surface (contact-point) velocity is u = v_x + R w_z
// and friction on the sphere acts at r = -R y, so a tangential impulse J_t (along x) changes
//   v_x by J_t / m,   w_z by R J_t / I = (5/2) J_t / (m R),   u by (7/2) J_t / m.
// Normal: with e = 1 (no damping) J_n = m (1 + e) v_n = 2 m v_n.
//
// Gross sliding (Coulomb force mu F_n all through the contact, which holds when the slip
// does not stop: u0 > (7/2) mu (1 + e) v_n):
//   v_t' = v_t - mu (1 + e) v_n,   w_z' = -(5/2) mu (1 + e) v_n / R  (spin opposes the slip).
// In the engine the cap is mu * F_n at every sliding step, so J_t = mu J_n holds step by step;
// the remaining error is the lever arm R - d instead of R (relative d_max / R ~ 1e-4 here).
//
// Sticking regime: for the linear law the compliant theory has a closed form. With no slip the
// spring displacement s obeys s'' = -(7/2)(kt/m) s, and the overlap d'' = -(kn/m) d. Choosing
// kt = (2/7) kn makes the two frequencies equal, so s(t) = (u0/v_n) d(t) and the force ratio
// F_t / F_n = (kt / kn) u0 / v_n = (2/7) u0 / v_n is constant through the contact. Hence:
//   (2/7) u0 / v_n <= mu : the contact sticks throughout (no micro-slip at all), and after
//       the half period pi/omega the surface velocity is reversed, u' = -u0, i.e.
//       J_t = -(4/7) m u0, v_t' = (3/7) v_t, R w_z' = -(10/7) v_t
//       (surface velocity reversed: tangential coefficient of restitution beta_t = 1 in the
//       convention u' = -beta_t u0 of Walton 1993 / Thornton et al. 2013. The rigid-body
//       "rolling" result u' = 0, v_t' = 5/7 v_t assumes a tangentially inelastic contact; an
//       undamped tangential spring gives its stored energy back, so it does not apply here);
//   (2/7) u0 / v_n >  mu : it slides from the first step on and, if u0 > (7/2) mu (1+e) v_n,
//       throughout (the gross-sliding result above).
TEST(PhysicsImpact, ObliqueWallSlidingAndSticking) {
  const double kn = 1e8, kt = 2.0 / 7.0 * kn, mu = 0.5, R = 0.5, vn = 1.0, e = 1.0;
  // dt_fraction: the critical step is set by 2 kn / m; 0.02 gives ~ 110 steps per contact.
  const double dtf = 0.02;
  // Gross sliding: u0 / vn = 5 and 10, both above (7/2) mu (1 + e) = 3.5.
  for (double ratio : {5.0, 10.0}) {
    const double vt = ratio * vn;
    const WallImpact w = wall_impact(kn, kt, mu, R, vt, vn, dtf);
    const double vt_theory = vt - mu * (1 + e) * vn;
    const double wz_theory = -2.5 * mu * (1 + e) * vn / R;
    const double vt_err = std::abs(w.vt - vt_theory) / vt_theory;
    const double w_err = std::abs(w.spin_z - wz_theory) / std::abs(wz_theory);
    std::cout << "[oblique sliding] vt/vn=" << ratio << " vt'=" << w.vt << " theory " << vt_theory << " (rel err "
              << vt_err << "), wz'=" << w.spin_z << " theory " << wz_theory << " (rel err " << w_err
              << "), vn'=" << w.vn << ", steps in contact " << w.steps_in_contact << "\n";
    EXPECT_TRUE(w.ever_slid);
    EXPECT_FALSE(w.ever_stuck) << "contact must slide at every step";
    EXPECT_LT(vt_err, 1e-3);
    EXPECT_LT(w_err, 1e-3);
    EXPECT_NEAR(w.vn, e * vn, 1e-3 * vn);
  }
  // Sticking: u0 / vn = 0.5 and 1.5, below mu / (2/7) = 1.75. Remaining error sources: the lever
  // arm R - d (in the torque and in 1/m_t = 1/m + (R - d)^2 / I, which detunes omega_t from
  // omega_n by ~d/R) and O((omega dt)^2) of the integration, both ~1e-4 here; tolerance 2e-3.
  for (double ratio : {0.5, 1.5}) {
    const double vt = ratio * vn;
    const WallImpact w = wall_impact(kn, kt, mu, R, vt, vn, dtf);
    const double vt_theory = 3.0 / 7.0 * vt, rw_theory = -10.0 / 7.0 * vt;
    const double vt_err = std::abs(w.vt - vt_theory) / vt;
    const double rw_err = std::abs(R * w.spin_z - rw_theory) / vt;
    const double u_err = std::abs(w.surface_velocity - (-vt)) / vt;
    std::cout << "[oblique sticking] vt/vn=" << ratio << " vt'=" << w.vt << " theory " << vt_theory
              << " (err/vt " << vt_err << "), R wz'=" << R * w.spin_z << " theory " << rw_theory << " (err/vt "
              << rw_err << "), surface velocity u'=" << w.surface_velocity << " theory " << -vt << " (err/vt "
              << u_err << ")\n";
    EXPECT_FALSE(w.ever_slid) << "contact must not slide at any step";
    EXPECT_LT(vt_err, 2e-3);
    EXPECT_LT(rw_err, 2e-3);
    EXPECT_LT(u_err, 2e-3);
  }
}
