// Permutation invariance: the physics must not depend on the order in which particles are
// stored. The same dense frictional packing built with the particles added in a shuffled order
// (same ids) must follow the same trajectory, matched by id, to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

State frictional_packing(const std::vector<SphereSpec>& specs, const std::vector<std::size_t>& order, double L) {
  State s;
  s.box = periodic_box(Vec3(L, L, L));
  s.config = linear_config(1e5, 5e4, 0.5, 0.5);  // friction and damping (e = 0.5)
  s.config.contact.mu_dynamic = 0.4;
  s.config.guard.max_overlap = 0.4;
  add_specs(s, specs, order);
  return s;
}

struct Deviation {
  double position = 0, velocity = 0, spin = 0;              // rms difference / rms value
  double max_position = 0, max_velocity = 0, max_spin = 0;  // largest difference / rms value
  double force = 0;                                         // rms force difference / rms force
  void keep_worst(const Deviation& d) {
    position = std::max(position, d.position);
    velocity = std::max(velocity, d.velocity);
    spin = std::max(spin, d.spin);
    max_position = std::max(max_position, d.max_position);
    max_velocity = std::max(max_velocity, d.max_velocity);
    max_spin = std::max(max_spin, d.max_spin);
  }
};

// The tolerances of ShuffledStorageOrderGivesSameTrajectory (why these, see there).
void expect_round_off(const Deviation& worst) {
  EXPECT_LT(worst.position, 1e-9);
  EXPECT_LT(worst.velocity, 1e-9);
  EXPECT_LT(worst.spin, 1e-9);
  EXPECT_LT(worst.max_position, 1e-8);
  EXPECT_LT(worst.max_velocity, 1e-8);
  EXPECT_LT(worst.max_spin, 1e-8);
}

// Differences between the two runs, matched by id, relative to the rms displacement since the
// start, the rms velocity, the rms spin and the rms force of run a.
Deviation compare(const Simulation& a, const Simulation& b, const std::map<ParticleId, Vec3>& start) {
  const Particles& pa = a.state().particles;
  const Particles& pb = b.state().particles;
  const Vec3 L = a.state().box.edges;
  std::map<ParticleId, Index> in_b;
  for (Index i = 0; i < static_cast<Index>(pb.size()); ++i) in_b[pb.id[i]] = i;
  double disp2 = 0, v2 = 0, w2 = 0, f2 = 0, dx2 = 0, dv2 = 0, dw2 = 0, df2 = 0;
  Deviation d;
  for (Index i = 0; i < static_cast<Index>(pa.size()); ++i) {
    const Index j = in_b.at(pa.id[i]);
    const Vec3 xa = pa.position[i] + pa.image[i].cast<double>().cwiseProduct(L);
    const Vec3 xb = pb.position[j] + pb.image[j].cast<double>().cwiseProduct(L);
    disp2 += (xa - start.at(pa.id[i])).squaredNorm();
    v2 += pa.velocity[i].squaredNorm();
    w2 += pa.angular_velocity[i].squaredNorm();
    f2 += pa.force[i].squaredNorm();
    const double ex = (xa - xb).norm(), ev = (pa.velocity[i] - pb.velocity[j]).norm();
    const double ew = (pa.angular_velocity[i] - pb.angular_velocity[j]).norm();
    dx2 += ex * ex;
    dv2 += ev * ev;
    dw2 += ew * ew;
    df2 += (pa.force[i] - pb.force[j]).squaredNorm();
    d.max_position = std::max(d.max_position, ex);
    d.max_velocity = std::max(d.max_velocity, ev);
    d.max_spin = std::max(d.max_spin, ew);
  }
  const double x_rms = std::sqrt(disp2), v_rms = std::sqrt(v2), w_rms = std::sqrt(w2);
  const double n = std::sqrt(static_cast<double>(pa.size()));
  d.position = std::sqrt(dx2) / x_rms;
  d.velocity = std::sqrt(dv2) / v_rms;
  d.spin = std::sqrt(dw2) / w_rms;
  d.force = f2 > 0 ? std::sqrt(df2 / f2) : 0.0;
  d.max_position *= n / x_rms;
  d.max_velocity *= n / v_rms;
  d.max_spin *= n / w_rms;
  return d;
}

}  // namespace

// 864 spheres (6^3 FCC cells, nearest-neighbour distance 0.92, radii 0.35..0.5, ~15 % of the
// lattice neighbours overlapping), random velocities and spins, mu_s 0.5 / mu_d 0.4, e = 0.5,
// periodic box, 1000 steps at the default dt_fraction 0.1 (~630 touching contacts of which
// ~400 sliding per step, two dozen list rebuilds). The two runs differ only in the order of the
// floating-point sums over a particle's contacts, so the forces of the first step agree to
// ~1e-16, and later differences are that round-off amplified by the dynamics. Measured while
// writing the test, the amplification is exponential, ~x2 per 100 steps (a dense frictional
// packing is chaotic; it is the same with mu_d = mu_s, so it is not the static/dynamic switch):
// from ~1e-13 at step 100 to ~1e-10 (rms) / ~1e-9 (worst particle) at step 1000. A genuine
// order dependence (a history attached to the wrong pair or with the wrong sign, a pair counted
// twice or missed) gives differences of order the contact forces themselves, i.e. >~ 1e-3.
// Tolerances: 1e-9 on the rms deviation, 1e-8 on the worst particle, 1e-13 on the first forces.
TEST(PhysicsPermutation, ShuffledStorageOrderGivesSameTrajectory) {
  const int n = 6;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 99);
  std::vector<std::size_t> shuffled = identity_order(specs.size());
  std::mt19937_64 rng(2024);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  Simulation sa(frictional_packing(specs, identity_order(specs.size()), L));
  Simulation sb(frictional_packing(specs, shuffled, L));
  std::map<ParticleId, Vec3> start;
  for (const auto& sp : specs) start[sp.id] = sp.position;
  Deviation worst;
  std::int64_t sliding = 0, touching = 0;
  for (int k = 1; k <= 1000; ++k) {
    sa.step();
    sb.step();
    if (k == 1) {
      const double df = compare(sa, sb, start).force;
      std::cout << "[permutation] step 1: rms force deviation " << df << " of the rms force\n";
      EXPECT_LT(df, 1e-13);
    }
    if (k % 100 == 0) {
      const Deviation d = compare(sa, sb, start);
      worst.keep_worst(d);
      std::cout << "[permutation] step " << k << ": rel deviation rms (worst particle) position " << d.position
                << " (" << d.max_position << "), velocity " << d.velocity << " (" << d.max_velocity << "), spin "
                << d.spin << " (" << d.max_spin << ")\n";
    }
    sa.for_each_touching([&](const ContactView& c) {
      ++touching;
      sliding += c.history.sliding;
    });
  }
  std::cout << "[permutation] " << specs.size() << " spheres, " << touching / 1000.0 << " touching and "
            << sliding / 1000.0 << " sliding contacts per step on average, "
            << sa.diagnostics().neighbor_builds << " list builds\n";
  EXPECT_GT(sliding, 1000) << "friction must be active";
  expect_round_off(worst);
  RecordProperty("permutation_rms_rel_deviation",
                 std::to_string(std::max({worst.position, worst.velocity, worst.spin})));
}

// Sorting the storage during the run (neighbor.sort_every) moves particles to other rows
// between a drift and the force pass: the same trajectory, by id, to the round-off of the
// shuffled order above (the same tolerances), if every per-particle array, the contact
// history (springs of pairs whose ends swap rows change sign) and the bonds go with them.
TEST(PhysicsPermutation, SortingDuringTheRunGivesSameTrajectory) {
  const int n = 6;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 99);
  State plain = frictional_packing(specs, identity_order(specs.size()), L);
  plain.config.neighbor.sort_every = 0;
  State sorting = plain;
  sorting.config.neighbor.sort_every = 100;
  Simulation sa(std::move(plain)), sb(std::move(sorting));
  std::map<ParticleId, Vec3> start;
  for (const auto& sp : specs) start[sp.id] = sp.position;
  Deviation worst;
  for (int k = 1; k <= 1000; ++k) {
    sa.step();
    sb.step();
    if (k % 100 == 0) {
      const Deviation d = compare(sa, sb, start);
      worst.keep_worst(d);
    }
  }
  const StepDiagnostics& sorted = sb.diagnostics();
  std::cout << "[sorting] " << sorted.sorts << " sorts, " << sorted.rows_moved
            << " row changes; worst rel deviation rms (particle) position " << worst.position << " ("
            << worst.max_position << "), velocity " << worst.velocity << " (" << worst.max_velocity << "), spin "
            << worst.spin << " (" << worst.max_spin << ")\n";
  EXPECT_EQ(sa.diagnostics().sorts, 0);
  EXPECT_EQ(sorted.sorts, 10);
  EXPECT_GT(sorted.rows_moved, 0);
  EXPECT_NE(sa.state().particles.id, sb.state().particles.id) << "the sorts must have changed the storage order";
  expect_round_off(worst);
}

// The OpenMP split must not matter either: every pair is evaluated by one thread and every
// particle gathers its pair forces in a fixed order, so one, two and three threads give
// bit-identical trajectories. Only 50 steps: on a machine whose cores are busy with other
// work, libgomp's default spinning barriers make each 2-thread step cost milliseconds
// (OMP_WAIT_POLICY=passive avoids that), and bit-identity does not need a long run.
namespace {

// What the packing of the thread tests may do besides: sort every sort_every steps; drift
// through the box (a velocity added to every sphere, the lattice shifted so that half its sites
// sit just below a cell edge: the packing barely moves otherwise, and would keep its rows
// through any sort); carry bonds, joining the first two spheres of every other lattice cell (on
// a team of more than one thread each sphere gathers its bond loads through lists of its rows).
struct PackingExtras {
  long sort_every = 0;
  bool drifting = false, bonded = false;
};

Particles run_packing(long threads, int steps, const PackingExtras& extras = {}, std::int64_t* rows_moved = nullptr) {
  const int n = 4;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  const Vec3 origin = extras.drifting ? Vec3(0.3, 0.3, 0.3) : Vec3::Zero();
  const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 5, origin);
  State s = frictional_packing(specs, identity_order(specs.size()), L);
  s.config.threads = threads;
  s.config.neighbor.sort_every = extras.sort_every;
  if (extras.drifting)
    for (Vec3& v : s.particles.velocity) v += Vec3(100.0, 60.0, 30.0);
  const Particles& p = s.particles;
  for (std::size_t k = 0; extras.bonded && k + 1 < p.size(); k += 8)
    s.bonds.add(static_cast<Index>(k), static_cast<Index>(k + 1), p.position[k + 1] - p.position[k], 1e5, 5e4);
  Simulation sim(std::move(s));
  sim.run(steps);
  if (rows_moved) *rows_moved = sim.diagnostics().rows_moved;
  return sim.state().particles;
}

std::size_t count_differing(const Particles& one, const Particles& other) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < one.size(); ++i)
    if (one.position[i] != other.position[i] || one.velocity[i] != other.velocity[i] ||
        one.angular_velocity[i] != other.angular_velocity[i] || one.force[i] != other.force[i] ||
        one.torque[i] != other.torque[i])
      ++differing;
  return differing;
}

}  // namespace

TEST(PhysicsPermutation, ThreadCountGivesBitIdenticalTrajectory) {
  const Particles one = run_packing(1, 50), two = run_packing(2, 50), three = run_packing(3, 50);
  const std::size_t differing = count_differing(one, two), differing3 = count_differing(one, three);
  std::cout << "[threads] " << one.size() << " spheres, 50 steps: " << differing << " (2 threads) and "
            << differing3 << " (3 threads) particles differ from 1 thread\n";
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(differing3, 0u);
}

// And with the storage sorted every 10 steps, which the team does serially between a drift and
// a force pass: the rows, their blocks, the list and the bonds' lists change under the team,
// not the bits. The packing drifts through the box, so that the sorts give its spheres other
// rows; the first 16 steps run on the whole team (TeamChooser), the sort at step 10 among them.
TEST(PhysicsPermutation, ThreadCountGivesBitIdenticalTrajectoryAcrossSorts) {
  const PackingExtras sorting{10, true, true};
  std::int64_t moved = 0;
  const Particles one = run_packing(1, 50, sorting, &moved), two = run_packing(2, 50, sorting),
                  three = run_packing(3, 50, sorting);
  EXPECT_GT(moved, 0) << "the sorts must put particles in other rows";
  EXPECT_NE(one.id, run_packing(1, 50, {0, true, true}).id) << "the sorts must change the storage order";
  EXPECT_EQ(one.id, two.id);
  EXPECT_EQ(one.id, three.id);
  EXPECT_EQ(count_differing(one, two), 0u);
  EXPECT_EQ(count_differing(one, three), 0u);
}

// The sums a run samples between steps (energy budget, touching pairs) add their terms in
// storage order whatever the team that computes them: the bits of one thread.
TEST(PhysicsPermutation, ThreadCountGivesBitIdenticalSums) {
  const auto sums = [](long threads) {
    const int n = 4;
    const double a = 0.92, L = n * a * std::sqrt(2.0);
    const auto specs = fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 5);
    State s = frictional_packing(specs, identity_order(specs.size()), L);
    s.config.threads = threads;
    Simulation sim(std::move(s));
    sim.run(10);  // within the team chooser's first window, where the whole team runs
    const EnergyBudget e = sim.energy();
    std::vector<double> out = {e.kinetic_translational, e.kinetic_rotational, e.contact_elastic, e.bond_elastic,
                               e.gravitational, static_cast<double>(sim.touching_count())};
    return out;
  };
  const std::vector<double> one = sums(1);
  ASSERT_GT(one[5], 100.0) << "the packing must have many contacts";
  ASSERT_GT(one[2], 0.0);
  EXPECT_EQ(sums(2), one);
  EXPECT_EQ(sums(3), one);
}

// A simulation asked for 2 threads may get fewer: inside an enclosing parallel region (nested
// parallelism off) or under OMP_THREAD_LIMIT the runtime starts a team of one. Every row block
// must still receive its forces, with the same bits as a 1-thread run; and the simulation must
// not change the caller's process-wide thread count.
TEST(PhysicsPermutation, SmallerTeamThanRequestedGivesSameForces) {
  const Particles one = run_packing(1, 20);
#ifdef _OPENMP
  const int levels = omp_get_max_active_levels(), default_threads = omp_get_max_threads();
  omp_set_max_active_levels(1);
  Particles inner_two, inner_three;
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      team = omp_get_num_threads();
      inner_two = run_packing(2, 20);
      inner_three = run_packing(3, 20);
    }
  }
  omp_set_max_active_levels(levels);
  EXPECT_EQ(omp_get_max_threads(), default_threads) << "run.threads must stay local to the simulation";
  std::cout << "[threads] inside an outer team of " << team << ": " << count_differing(one, inner_two)
            << " (2 requested) and " << count_differing(one, inner_three)
            << " (3 requested) particles differ from 1 thread\n";
  EXPECT_EQ(count_differing(one, inner_two), 0u);
  EXPECT_EQ(count_differing(one, inner_three), 0u);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}
