// Conservation laws: energy of an undamped frictionless packing (velocity Verlet is symplectic,
// so the energy error is bounded and O(dt^2), with no secular drift), and linear and angular
// momentum of a free frictional system (contact forces are equal and opposite and act at a
// common contact point, so both are conserved by the scheme to round-off).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

// One relaxed packing shared by the energy tests (deterministic): 256 spheres (n = 4), the
// rather than 500 or more, since 1e5 steps of it already take ~5 s.
const State& energy_scene() {
  static const State scene = jammed_packing(4, 0.1, 7);
  return scene;
}

struct EnergySeries {
  std::vector<double> t, e;
  double mean_kinetic = 0, mean_touching = 0;
};

EnergySeries energy_series(State s, std::int64_t steps, int sample_every) {
  Simulation sim(std::move(s));
  EnergySeries out;
  int samples = 0;
  for (std::int64_t k = 0; k <= steps; ++k) {
    if (k % sample_every == 0) {
      const EnergyBudget e = sim.energy();
      out.t.push_back(sim.state().time);
      out.e.push_back(e.total());
      out.mean_kinetic += e.kinetic_translational + e.kinetic_rotational;
      std::int64_t c = 0;
      sim.for_each_touching([&](const ContactView&) { ++c; });
      out.mean_touching += c;
      ++samples;
    }
    if (k < steps) sim.step();
  }
  out.mean_kinetic /= samples;
  out.mean_touching /= samples;
  return out;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// 5a. Secular drift of the total energy over 1e5 steps at the default time.dt_fraction (0.1).
// Frictionless (mu = 0, kt = 0) and undamped (e = 1): the system is Hamiltonian with
// H = sum m v^2 / 2 + sum_contacts k d^2 / 2. Velocity Verlet is symplectic and conserves a
// shadow Hamiltonian H~ = H + O(dt^2) (Hairer, Lubich & Wanner, Geometric Numerical
// Integration, 2006, ch. IX), so H fluctuates by O(dt^2) about a constant with no secular
// drift. The drift is the slope of a least-squares line through E(t) times the run length.
// Caveat, measured while writing this test: the linear force is only C0 at d = 0, and every
// contact that opens or closes leaves an energy error of relative size O((omega dt)^2) of its
// own kinetic energy (the same effect makes the elastic two-sphere restitution 1 - 1e-4 at
// dt_fraction 0.02). In this packing ~0.5 contact events per step happen even at these small
// velocities (near-zero overlaps open and close), and the drift is ~3e-3 of the kinetic energy
// over 1e5 steps; relative to the total (dominated by the stored elastic energy, KE / E ~ 1e-4)
// that is ~3e-7. So the bound below holds for a jammed packing at small thermal speed
// (vscale 0.1), not for an agitated one: with vscale 0.3 the drift is 3e-6 of the total, and
// with kinetic energy ~1 % of the total (vscale 1) it is ~1.4e-4 of the total.
TEST(PhysicsConservation, EnergyDriftOver1e5Steps) {
  const auto t0 = std::chrono::steady_clock::now();
  const State& scene = energy_scene();
  const std::int64_t steps = 100000;
  const EnergySeries a = energy_series(scene, steps, 20);
  const LineFit f = fit_line(a.t, a.e);
  const double e0 = a.e.front();
  const double drift = std::abs(f.slope * (a.t.back() - a.t.front())) / e0;
  std::cout << "[energy] " << scene.particles.size() << " spheres, " << a.mean_touching
            << " touching pairs on average, E=" << e0 << ", mean KE=" << a.mean_kinetic << "; drift over "
            << steps << " steps = " << drift << " of E (" << drift * e0 / a.mean_kinetic
            << " of KE), fluctuation " << f.rms_residual / e0 << " of E; " << seconds_since(t0) << " s\n";
  EXPECT_GT(a.mean_touching, 2.0 * scene.particles.size()) << "packing must be dense (coordination > 4)";
  EXPECT_LT(drift, 1e-6);
  RecordProperty("energy_drift_rel_total", std::to_string(drift));
}

// 5b. Second order: at dt / 2 the fluctuation of E about its fitted line (over the same
// physical time) falls by 2^2 = 4 (accept 3..5 for the median of three packings), the O(dt^2)
// of the shadow Hamiltonian. 2e4 steps at dt_fraction 0.1 against 4e4 at 0.05 (a fifth of the
// drift run: the fluctuation is a stationary statistic). One packing's ratio scatters with the
// contacts that open and close in it (measured 3.9, 4.1, 5.4 for seeds 8, 9, 7; seeds 10 and
// 11 gave 4.3 and 4.2), hence the median of three.
TEST(PhysicsConservation, EnergyFluctuationIsSecondOrder) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t steps = 20000;
  std::vector<double> ratios;
  for (unsigned seed : {7u, 8u, 9u}) {
    const State scene = seed == 7u ? energy_scene() : jammed_packing(4, 0.1, seed);
    State s1 = scene;
    s1.config.time.dt_fraction = 0.1;
    const EnergySeries a = energy_series(s1, steps, 10);
    State s2 = scene;
    s2.config.time.dt_fraction = 0.05;
    const EnergySeries b = energy_series(s2, 2 * steps, 20);  // same sample times
    const double fa = fit_line(a.t, a.e).rms_residual, fb = fit_line(b.t, b.e).rms_residual;
    ratios.push_back(fa / fb);
    std::cout << "[energy] seed " << seed << " fluctuation at dt " << fa / a.e.front() << ", at dt/2 " << fb / b.e.front()
              << " of E; ratio " << fa / fb << "\n";
  }
  std::vector<double> sorted = ratios;
  std::sort(sorted.begin(), sorted.end());
  const double ratio = sorted[sorted.size() / 2];
  std::cout << "[energy] median ratio " << ratio << " (theory 4); " << seconds_since(t0) << " s\n";
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
  RecordProperty("energy_fluctuation_ratio", std::to_string(ratio));
}

namespace {

struct Momenta {
  Vec3 linear, angular;
  double linear_scale, angular_scale;  // sums of magnitudes, for relative errors
};

Momenta momenta(const Simulation& sim) {
  const Particles& p = sim.state().particles;
  const Box& box = sim.state().box;
  Momenta m{Vec3::Zero(), Vec3::Zero(), 0, 0};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.position[i] + p.image[i].cast<double>().cwiseProduct(box.edges);
    const Vec3 pl = p.mass[i] * p.velocity[i];
    const Vec3 l = x.cross(pl) + p.inertia[i] * p.angular_velocity[i];
    m.linear += pl;
    m.angular += l;
    m.linear_scale += pl.norm();
    m.angular_scale += x.cross(pl).norm() + p.inertia[i] * p.angular_velocity[i].norm();
  }
  return m;
}

}  // namespace

// 5c. Free system with friction and damping: total linear momentum is conserved (periodic box),
// and total angular momentum sum (m x cross v + I w) about the origin is conserved in an open
// box with no walls. Each contact applies F on i and -F on j, and torques a_i n x F and
// a_j n x F with a_i + a_j = |x_j - x_i|, so sum (x cross F) + sum T = 0 per contact; the
// velocity-Verlet kicks and drifts then preserve both sums exactly (up to round-off).
TEST(PhysicsConservation, LinearAndAngularMomentumOfFreeFrictionalSystem) {
  for (bool periodic : {true, false}) {
    State s;
    const int n = 4;
    const double a = 0.92;
    const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 11, periodic ? Vec3::Zero() : Vec3(20, 20, 20));
    if (periodic) {
      const double L = n * a * std::sqrt(2.0);
      s.box = periodic_box(Vec3(L, L, L));
    } else {
      s.box = open_box(Vec3(45, 45, 45));  // the cluster expands freely; it stays inside
    }
    s.config = linear_config(1e5, 5e4, 0.5, 0.6);  // friction, and damping (e = 0.6)
    s.config.contact.mu_dynamic = 0.4;
    s.config.guard.max_overlap = 0.4;
    add_specs(s, specs, identity_order(specs.size()));
    // Give the whole cluster a net drift and a net rotation as well, so the conserved values
    // are not trivially zero.
    Vec3 centre = Vec3::Zero();
    for (const Vec3& x : s.particles.position) centre += x / static_cast<double>(s.particles.size());
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      s.particles.velocity[i] += Vec3(0.3, -0.2, 0.1) + Vec3(0.1, 0.2, 0.4).cross(s.particles.position[i] - centre);
    Simulation sim(std::move(s));
    const Momenta m0 = momenta(sim);
    double worst_lin = 0, worst_ang = 0;
    int sliding_steps = 0;
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      const Momenta m = momenta(sim);
      worst_lin = std::max(worst_lin, (m.linear - m0.linear).norm() / m0.linear_scale);
      if (!periodic) worst_ang = std::max(worst_ang, (m.angular - m0.angular).norm() / m0.angular_scale);
      bool sliding = false;
      sim.for_each_touching([&](const ContactView& c) { sliding = sliding || c.history.sliding; });
      sliding_steps += sliding;
    }
    std::cout << "[momentum] " << (periodic ? "periodic" : "open") << " box: max |dP|/sum|p| = " << worst_lin;
    if (!periodic) std::cout << ", max |dL|/sum|l| = " << worst_ang;
    std::cout << ", steps with a sliding contact: " << sliding_steps << " of 2000\n";
    EXPECT_GT(sliding_steps, 100) << "friction must be active for the test to mean anything";
    EXPECT_LT(worst_lin, 1e-13);
    if (!periodic) {
      EXPECT_LT(worst_ang, 1e-13);
    }
  }
}
