// The SIMD paths (AVX-512, AVX2: contact law, orientation update) against the scalar reference
// (the contact law's own code), and 1 against 2 and 3 threads: the same trajectory, forces,
// orientations and contact history bit for bit, on dense frictional packings where many
// contacts slide, for the linear law (absolute and radius-scaled stiffness) and for
// Hertz-Mindlin. The bonds' lanes are compared on the prepared quick state by
// tests/cli/test_determinism.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <set>

#include "core/error.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

// The normal dashpot (the lanes run the velocity scheme; the overlap scheme and the tangential
// dashpot run the scalar law).
struct Dampings {
  double restitution = 1.0;
  std::string scheme = "velocity";
  double tangential = 0.0;
};

State packing(const std::string& model, bool scaled, double spin, const Dampings& d = {}) {
  const int n = 4;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  State s;
  s.box = periodic_box(Vec3(L, L, L));
  s.config = linear_config(1e5, 5e4, 0.5, 0.5);
  s.config.contact.mu_dynamic = 0.4;
  s.config.contact.model = model;
  s.config.contact.scale_by_radius = scaled;
  if (scaled) s.config.contact.kn = s.config.contact.kt = 4e5;  // k = E (r_i + r_j) / 4 ~ 1e5
  s.config.contact.youngs_modulus = 2.2e6;                      // Hertz: similar overlaps
  s.config.guard.max_overlap = 0.4;
  s.config.contact.restitution = d.restitution;
  s.config.contact.damping_scheme = d.scheme;
  s.config.contact.tangential_damping = d.tangential;
  add_specs(s, fcc_specs(n, a, 0.35, 0.5, 0.5, spin, 5), identity_order(4 * n * n * n));
  return s;
}

struct Outcome {
  State end;
  std::size_t sliding = 0;
  std::size_t ended = 0;  // contacts that ended during the run (each takes a dashpot release step)
  std::vector<double> largest_overlap;  // the overlap guard's fraction after each step
};

std::set<std::pair<ParticleId, ParticleId>> contact_pairs(const State& s) {
  std::set<std::pair<ParticleId, ParticleId>> out;
  for (const auto& c : s.contacts) out.insert({c.a, c.b});
  return out;
}

Outcome run(State s, const std::string& kernel, long threads, int steps) {
  s.config.kernel = kernel;
  s.config.threads = threads;
  Simulation sim(std::move(s));
  Outcome out;
  auto before = contact_pairs(sim.snapshot());
  for (int k = 0; k < steps; ++k) {
    sim.step();
    out.largest_overlap.push_back(sim.diagnostics().max_overlap_fraction);
    const auto now = contact_pairs(sim.snapshot());
    for (const auto& c : before) out.ended += !now.count(c);
    before = now;
  }
  out.end = sim.snapshot();
  for (const auto& c : out.end.contacts) out.sliding += c.history.sliding;
  return out;
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }
bool same_bits(const Quat& a, const Quat& b) {
  return std::memcmp(a.coeffs().data(), b.coeffs().data(), sizeof(double) * 4) == 0;
}

// Particles and contacts that differ in any bit.
std::size_t differences(const State& a, const State& b) {
  std::size_t n = 0;
  const Particles &p = a.particles, &q = b.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    n += !same_bits(p.position[i], q.position[i]) || !same_bits(p.velocity[i], q.velocity[i]) ||
         !same_bits(p.angular_velocity[i], q.angular_velocity[i]) || !same_bits(p.force[i], q.force[i]) ||
         !same_bits(p.torque[i], q.torque[i]) || !same_bits(p.orientation[i], q.orientation[i]) ||
         p.image[i] != q.image[i];
  if (a.walls.size() != b.walls.size() || a.wall_contacts.size() != b.wall_contacts.size()) return n + 1000000;
  for (std::size_t w = 0; w < a.walls.size(); ++w) n += !same_bits(a.walls[w].force, b.walls[w].force);
  for (std::size_t c = 0; c < a.wall_contacts.size(); ++c) {
    const WallContactRecord &x = a.wall_contacts[c], &y = b.wall_contacts[c];
    n += x.wall != y.wall || x.particle != y.particle || !same_bits(x.history.spring, y.history.spring) ||
         x.history.sliding != y.history.sliding;
  }
  if (a.contacts.size() != b.contacts.size()) return n + 1000000;
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const ContactRecord &x = a.contacts[c], &y = b.contacts[c];
    n += x.a != y.a || x.b != y.b || !same_bits(x.history.spring, y.history.spring) ||
         x.history.sliding != y.history.sliding;
  }
  return n;
}

bool available(const std::string& kernel) {
  try {
    run(packing("linear", false, 0.0), kernel, 1, 0);
    return true;
  } catch (const UsageError&) {
    return false;
  }
}

// The packing between two plane walls across y (periodic x and z): the lowest and highest
// layers press on them, and the top wall slides along x and moves in, so that wall contacts
// load, slide and end.
State walled(State s) {
  Particles& p = s.particles;
  double low = 1e300, high = -1e300;
  for (auto& x : p.position) {
    x[1] += 1.0;
    low = std::min(low, x[1]);
    high = std::max(high, x[1]);
  }
  s.box.edges[1] += 2.0;
  s.box.periodic[1] = false;
  s.walls.push_back(PlaneWall{"bottom", Vec3(0.0, low - 0.42, 0.0), Vec3::UnitY(), Vec3::Zero()});
  s.walls.push_back(PlaneWall{"top", Vec3(0.0, high + 0.42, 0.0), -Vec3::UnitY(), Vec3(3.0, -0.4, 0.0)});
  return s;
}

std::size_t sliding_wall_contacts(const State& s) {
  std::size_t n = 0;
  for (const auto& c : s.wall_contacts) n += c.history.sliding;
  return n;
}

void expect_all_paths_identical(const std::string& model, bool scaled, double spin, const Dampings& d = {},
                                bool walls = false) {
  const int steps = 200;
  const auto start = [&] { return walls ? walled(packing(model, scaled, spin, d)) : packing(model, scaled, spin, d); };
  const Outcome reference = run(start(), "scalar", 1, steps);
  std::cout << "[kernel] " << model << (scaled ? " scaled" : "") << " spin " << spin << ": "
            << reference.end.contacts.size() << " contacts, " << reference.sliding << " sliding after " << steps
            << " steps, " << reference.ended << " ended\n";
  if (walls) {
    std::cout << "[kernel] walls: " << reference.end.wall_contacts.size() << " wall contacts, "
              << sliding_wall_contacts(reference.end) << " sliding\n";
    EXPECT_GT(reference.end.wall_contacts.size(), 10u) << "the layers must touch the walls";
    EXPECT_GT(sliding_wall_contacts(reference.end), 5u) << "wall contacts must slide";
  }
  EXPECT_GT(reference.sliding, 50u) << "friction must be active";
  EXPECT_GT(reference.ended, 20u) << "contacts must end (the dashpot's release step)";
  for (const std::string kernel : {"scalar", "avx2", "avx512"}) {
    if (!available(kernel)) {
      std::cout << "[kernel] " << kernel << ": not in this build or CPU, skipped\n";
      continue;
    }
    for (long threads : {1L, 2L, 3L}) {
      if (kernel == "scalar" && threads == 1) continue;
      const Outcome other = run(start(), kernel, threads, steps);
      EXPECT_EQ(differences(reference.end, other.end), 0u)
          << kernel << " on " << threads << " threads differs from the scalar reference";
      EXPECT_EQ(std::memcmp(reference.largest_overlap.data(), other.largest_overlap.data(), sizeof(double) * steps), 0)
          << kernel << " on " << threads << " threads: another largest overlap than the scalar reference";
    }
  }
}

}  // namespace

TEST(ContactKernel, LinearLawAllPathsBitIdentical) { expect_all_paths_identical("linear", false, 1.0); }
TEST(ContactKernel, ScaledLinearLawAllPathsBitIdentical) { expect_all_paths_identical("linear", true, 1.0); }
TEST(ContactKernel, HertzMindlinAllPathsBitIdentical) { expect_all_paths_identical("hertz", false, 1.0); }
// Spins fast enough that a contact turns by more than 1e-2 rad in a step: the lanes that take
// libm's sin and cos instead of the series.
TEST(ContactKernel, FastSpinsAllPathsBitIdentical) { expect_all_paths_identical("linear", false, 80.0); }
// The default dashpot in the lanes, with the release step of contacts that end.
TEST(ContactKernel, VelocityDashpotAllPathsBitIdentical) {
  expect_all_paths_identical("linear", false, 1.0, Dampings{0.5});
  expect_all_paths_identical("linear", true, 1.0, Dampings{0.3});
  expect_all_paths_identical("hertz", false, 1.0, Dampings{0.7});
}
// Plane walls: the wall contacts' law in lanes (wall_lanes) against the scalar wall_block, for
// each shipped law, with and without the dashpot (whose release step is scalar on every path).
TEST(ContactKernel, WallContactsAllPathsBitIdentical) {
  expect_all_paths_identical("linear", false, 1.0, Dampings{}, true);
  expect_all_paths_identical("linear", true, 1.0, Dampings{0.5}, true);
  expect_all_paths_identical("hertz", false, 1.0, Dampings{0.7}, true);
}
TEST(ContactKernel, OverlapDashpotAndTangentialDampingAllPathsBitIdentical) {
  expect_all_paths_identical("linear", false, 1.0, Dampings{0.5, "overlap", 0.3});
  expect_all_paths_identical("hertz", false, 1.0, Dampings{0.7, "velocity", 0.2});
}

// The drift in lanes (kicks, step velocities, drift, periodic wrap with its image count, the
// records of the filter, the displacement that triggers a rebuild) against the scalar drift:
// the packing streams through the periodic box in +x and -z, so that hundreds of crossings
// happen both ways, and every seventh sphere is kinematic (its velocity prescribed, no kick).
namespace {
State streaming_packing() {
  State s = packing("linear", false, 1.0, Dampings{0.5});
  Particles& p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] += Vec3(120.0, 0.0, -100.0);
    if (i % 7 == 3) p.flags[i] |= kKinematic;
  }
  return s;
}
}  // namespace

TEST(ContactKernel, DriftAllPathsBitIdentical) {
  const int steps = 300;
  const Outcome reference = run(streaming_packing(), "scalar", 1, steps);
  std::size_t crossed_up = 0, crossed_down = 0, kinematic = 0;
  const Particles& p = reference.end.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    crossed_up += p.image[i][0] > 0;
    crossed_down += p.image[i][2] < 0;
    kinematic += p.is_kinematic(static_cast<Index>(i));
  }
  std::cout << "[kernel] streaming: " << crossed_up << " spheres crossed +x, " << crossed_down << " crossed -z, "
            << kinematic << " kinematic, " << reference.end.contacts.size() << " contacts\n";
  EXPECT_GT(crossed_up, p.size() / 2) << "the spheres must cross the periodic edges";
  EXPECT_GT(crossed_down, p.size() / 2);
  EXPECT_GT(reference.end.contacts.size(), 50u) << "the packing must stay in contact";
  for (const std::string kernel : {"avx2", "avx512"}) {
    if (!available(kernel)) continue;
    for (long threads : {1L, 2L})
      EXPECT_EQ(differences(reference.end, run(streaming_packing(), kernel, threads, steps).end), 0u)
          << kernel << " on " << threads << " threads differs from the scalar reference";
  }
}

// Spheres that leave through a closed side are named the same way by every drift: the last
// row (in storage order) of those that left at the first such step. Sixteen apart, side by
// side, leave through the top at one speed: two groups of eight rows leave together.
TEST(ContactKernel, EscapeNamedAlikeOnAllPaths) {
  const auto message = [](const std::string& kernel) {
    State s;
    s.box = open_box(Vec3(17.0, 4.0, 3.0));
    s.config = linear_config(1e5);
    for (int k = 0; k < 16; ++k) add_sphere(s, 100 + k, 0.4, Vec3(0.5 + k, 2.0, 1.5), Vec3(0.0, 30.0, 0.0));
    s.config.kernel = kernel;
    Simulation sim(std::move(s));
    try {
      sim.run(100000);
    } catch (const SimulationError& e) {
      return std::string(e.what());
    }
    return std::string("no escape");
  };
  const std::string reference = message("scalar");
  std::cout << "[kernel] escape: " << reference << "\n";
  EXPECT_NE(reference.find("particle id 115 left the box"), std::string::npos) << reference;
  for (const std::string kernel : {"avx2", "avx512"}) {
    if (!available(kernel)) continue;
    EXPECT_EQ(message(kernel), reference) << kernel;
  }
}
