// Contact damping against closed forms: the restitution of the linear spring-dashpot at the
// default time step (any touch phase, masses and radii), and the decay of a tangential
// spring-dashpot oscillator.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

// Two spheres approaching head-on at relative speed 1, the first touch at `phase` (0..1) of a
// step after the start, or one sphere against a fixed wall; the separation speed over the
// approach speed once the contact is over.
double restitution_of_impact(const SimConfig& config, double r1, double r2, double phase, bool wall) {
  const double v = 1.0, gap = 0.05;
  auto build = [&](double extra_gap) {
    State s;
    s.box = open_box(Vec3(20, 20, 20));
    s.config = config;
    if (wall) {
      s.walls.push_back(PlaneWall{"wall", Vec3(8, 0, 0), Vec3(1, 0, 0), Vec3::Zero()});
      add_sphere(s, 1, r1, Vec3(8 + r1 + gap + extra_gap, 10, 10), Vec3(-v, 0, 0));
    } else {
      add_sphere(s, 1, r1, Vec3(8, 10, 10), Vec3(0.5 * v, 0, 0));
      add_sphere(s, 2, r2, Vec3(8 + r1 + r2 + gap + extra_gap, 10, 10), Vec3(-0.5 * v, 0, 0));
    }
    return s;
  };
  const double dt = Simulation(build(0.0)).dt();
  Simulation sim(build(phase * v * dt));
  const auto& p = sim.state().particles;
  const Index a = p.id[0] == 1 ? 0 : 1, b = 1 - a;  // the engine may store them in another order
  auto relative_velocity = [&] { return wall ? p.velocity[a].x() : (p.velocity[b] - p.velocity[a]).x(); };
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    const double g = wall ? p.position[a].x() - 8 - r1 : (p.position[b] - p.position[a]).norm() - r1 - r2;
    if (g < 0) touched = true;
    // One step more: the first step apart still carries the dashpot's share of that step
    // (StepDashpot::release), half of it in the kick that ends the step and half in the next.
    if (touched && g >= 0) {
      sim.step();
      return relative_velocity() / v;
    }
  }
  ADD_FAILURE() << "the spheres never separated";
  return 0.0;
}

struct RestitutionError {
  double worst = 0.0, mean = 0.0;
};

// Over 16 touch phases, head-on and against a wall, radius ratios 1, 0.6 and 0.3 (mass ratios
// 1, 0.22 and 0.027), the relative error of the restitution against the configured e.
RestitutionError restitution_error(SimConfig config, double e) {
  config.contact.restitution = e;
  RestitutionError out;
  int n = 0;
  for (const double ratio : {1.0, 0.6, 0.3})
    for (const bool wall : {false, true}) {
      if (wall && ratio != 1.0) continue;
      for (int k = 0; k < 16; ++k) {
        const double err = restitution_of_impact(config, 0.5, 0.5 * ratio, (k + 0.5) / 16, wall) / e - 1.0;
        out.worst = std::max(out.worst, std::abs(err));
        out.mean += err;
        ++n;
      }
    }
  out.mean /= n;
  return out;
}

}  // namespace

// At the default step (time.dt_fraction 0.1) both dashpot schemes (StepDashpot, the default,
// and OverlapDashpot, contact.damping_scheme = overlap, in lib/contact/damping.hpp) keep the
// restitution of every impact within 0.5 % of the closed form for e = 0.3 .. 0.9, whatever the
// touch phase and the masses.
TEST(ContactDamping, RestitutionAtTheDefaultStep) {
  for (const double kt : {1e5, 0.0}) {  // the tangential mode sets the critical step, or the normal one
    SimConfig step = linear_config(1e5, kt, 0.0, 1.0);  // the default scheme
    SimConfig overlap = step;
    overlap.contact.damping_scheme = "overlap";
    for (const double e : {0.3, 0.5, 0.7, 0.9}) {
      const RestitutionError a = restitution_error(step, e), b = restitution_error(overlap, e);
      std::cout << "[restitution] kt " << kt << " e " << e << ": default scheme worst " << 100 * a.worst
                << " %, mean " << 100 * a.mean << " %; overlap scheme worst " << 100 * b.worst << " %, mean "
                << 100 * b.mean << " %\n";
      EXPECT_LT(a.worst, 0.005) << "kt " << kt << ", e " << e;
      EXPECT_LT(b.worst, 0.005) << "kt " << kt << ", e " << e;
    }
  }
}

// The default scheme is second order: halving the step divides the worst restitution error by
// about four (the plain force c v_{n-1/2} is first order, a factor of two). The coarse step
// shows that the impacts resolve the error at all.
TEST(ContactDamping, RestitutionErrorIsSecondOrder) {
  SimConfig config = linear_config(1e5, 1e5, 0.0, 1.0);
  std::vector<double> worst;
  for (const double f : {0.4, 0.2, 0.1}) {
    config.time.dt_fraction = f;
    worst.push_back(restitution_error(config, 0.3).worst);
    std::cout << "[restitution order] dt_fraction " << f << ": worst " << 100 * worst.back() << " %\n";
  }
  EXPECT_GT(worst[0], 0.02) << "the coarse step must err measurably";
  EXPECT_GT(worst[0] / worst[1], 3.0);
  EXPECT_GT(worst[1] / worst[2], 3.0);
}

// Undamped contacts do not see the damping scheme at all.
TEST(ContactDamping, UndampedContactsIgnoreTheScheme) {
  SimConfig a = linear_config(1e5, 1e5, 0.0, 1.0), b = a;
  b.contact.damping_scheme = "overlap";
  for (int k = 0; k < 4; ++k) {
    const double phase = (k + 0.5) / 4;
    EXPECT_EQ(restitution_of_impact(a, 0.5, 0.3, phase, false), restitution_of_impact(b, 0.5, 0.3, phase, false));
  }
}

namespace {

struct TangentialRun {
  std::vector<double> t, x;  // time and tangential displacement of the sphere
  double omega = 0, amplitude = 0;
  bool slid = false;
};

// A sphere that cannot turn rests on a fixed floor under gravity, at its equilibrium overlap,
// and is set moving along x at v0: the tangential spring-dashpot then obeys
// m x'' + c_t x' + k_t x = 0 with c_t = 2 zeta sqrt(k_t m), while the normal force stays m g.
TangentialRun tangential_oscillator(double zeta) {
  const double kn = 1e5, kt = 1e4, g = 10.0, r = 0.5, v0 = 0.01;
  State s;
  s.box = open_box(Vec3(10, 10, 10));
  s.walls.push_back(PlaneWall{"floor", Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::Zero()});
  s.config = linear_config(kn, kt, 0.5, 1.0);
  s.config.contact.tangential_damping = zeta;
  s.config.gravity = Vec3(0, -g, 0);
  s.config.time.dt_fraction = 0.02;
  const Index i = add_sphere(s, 1, r, Vec3(5, 0, 5), Vec3(v0, 0, 0));
  const double m = s.particles.mass[i];
  s.particles.position[i].y() = r - m * g / kn;
  s.particles.flags[i] |= kFixedOrientation;
  Simulation sim(std::move(s));
  TangentialRun out;
  out.omega = std::sqrt(kt / m);
  out.amplitude = v0 / out.omega;
  for (int k = 0; k < 20000 && sim.state().time < 6.0 * 2.0 * M_PI / out.omega; ++k) {
    sim.step();
    out.t.push_back(sim.state().time);
    out.x.push_back(sim.state().particles.position[0].x() - 5.0);
    sim.for_each_wall_touching([&](const WallContactView& c) { out.slid = out.slid || c.history.sliding; });
  }
  return out;
}

// x(t) = v0 / omega_d exp(-zeta omega t) sin(omega_d t), omega_d = omega sqrt(1 - zeta^2).
double damped_oscillator(double t, double zeta, double omega, double v0) {
  const double wd = omega * std::sqrt(1.0 - zeta * zeta);
  return v0 / wd * std::exp(-zeta * omega * t) * std::sin(wd * t);
}

double worst_deviation(const TangentialRun& run, double zeta) {
  double worst = 0.0;
  for (std::size_t k = 0; k < run.t.size(); ++k)
    worst = std::max(worst, std::abs(run.x[k] - damped_oscillator(run.t[k], zeta, run.omega, run.amplitude * run.omega)));
  return worst / run.amplitude;
}

}  // namespace

// The tangential dashpot (contact.tangential_damping) against the closed form of the damped
// oscillator over six periods; without it the same contact rings undamped, as the closed form
// with zeta = 0 says (and the damped curve does not describe it).
TEST(ContactDamping, TangentialDashpotMatchesTheDampedOscillator) {
  for (const double zeta : {0.05, 0.3}) {
    const TangentialRun run = tangential_oscillator(zeta);
    ASSERT_FALSE(run.slid) << "the contact must stick for the closed form to hold";
    ASSERT_GT(run.t.size(), 1000u);
    const double deviation = worst_deviation(run, zeta);
    std::cout << "[tangential dashpot] zeta " << zeta << ": largest deviation from the closed form "
              << deviation << " of the amplitude\n";
    EXPECT_LT(deviation, 0.01) << "zeta " << zeta;
  }
  const TangentialRun undamped = tangential_oscillator(0.0);
  EXPECT_LT(worst_deviation(undamped, 0.0), 0.01);
  EXPECT_GT(worst_deviation(undamped, 0.05), 0.3) << "an undamped contact must not decay";
}
