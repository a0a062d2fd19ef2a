// The contact network against closed forms: fn = k delta of the linear law, friction from a
// stored spring and its Coulomb cap, a chain's strong contacts, the short branch across a
// periodic boundary; and agreement with the engine's own force pass on a packing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "analysis/contact_network.hpp"
#include "core/error.hpp"
#include "io/h5.hpp"
#include "io/network_file.hpp"
#include "io/xdmf.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

const double kTight = 1e-12;

// Spheres of the given radii on the x axis at y = z = 5, each touching the next with the given
// overlap (so sphere k+1 sits at x_k + r_k + r_{k+1} - overlap_k).
State chain(const SimConfig& config, const std::vector<double>& radii, const std::vector<double>& overlaps,
            double x0 = 2.0) {
  State s;
  s.box = open_box(Vec3(20, 10, 10));
  s.config = config;
  double x = x0;
  for (std::size_t k = 0; k < radii.size(); ++k) {
    if (k > 0) x += radii[k - 1] + radii[k] - overlaps[k - 1];
    add_sphere(s, static_cast<ParticleId>(10 + k), radii[k], Vec3(x, 5, 5));
  }
  return s;
}

}  // namespace

// Two spheres overlapping by delta, linear law with absolute stiffness: fn = kn delta, no
// friction without a spring, branch = x_j - x_i, force applied at the middle of the overlap.
TEST(ContactNetwork, TwoSpheresLinearLaw) {
  const double kn = 1e5, delta = 0.01, r = 0.5;
  const State s = chain(linear_config(kn, kn, 0.5), {r, r}, {delta});
  const ContactNetwork net = contact_network(s, {});
  ASSERT_EQ(net.contacts.size(), 1u);
  const NetworkContact& c = net.contacts[0];
  EXPECT_EQ(c.i, 0);
  EXPECT_EQ(c.j, 1);
  EXPECT_EQ(c.id_i, 10);
  EXPECT_EQ(c.id_j, 11);
  EXPECT_NEAR(c.fn, kn * delta, kTight * kn * delta);
  EXPECT_EQ(c.ft, 0.0);
  EXPECT_NEAR(c.branch.x(), 2 * r - delta, kTight);
  EXPECT_EQ(c.branch.y(), 0.0);
  EXPECT_NEAR(c.contact_point.x(), 2.0 + r - 0.5 * delta, kTight);
  EXPECT_EQ(c.x_i, Vec3(2, 5, 5));
  EXPECT_NEAR(net.mean_fn, kn * delta, kTight * kn * delta);
  EXPECT_EQ(net.strong_count(), 1u);  // fn equals the mean: strong is at or above it (the paper)
}

// With scale_by_radius the configured kn is a modulus and k = kn (r_i + r_j) / 4.
TEST(ContactNetwork, RadiusScaledStiffness) {
  SimConfig config = linear_config(6e7);
  config.contact.scale_by_radius = true;
  const double ri = 0.4, rj = 0.6, delta = 0.004;
  const ContactNetwork net = contact_network(chain(config, {ri, rj}, {delta}), {});
  ASSERT_EQ(net.contacts.size(), 1u);
  const double k = 6e7 * (ri + rj) / 4;
  EXPECT_NEAR(net.contacts[0].fn, k * delta, kTight * k * delta);
}

// Three spheres in a line, A-B overlapping by d1, B-C by d2 > d1, A and C apart: two contacts,
// fn = k d1 and k d2, mean k (d1 + d2) / 2, so only B-C is strong.
TEST(ContactNetwork, ThreeSphereChain) {
  const double kn = 2e5, d1 = 0.01, d2 = 0.03;
  const ContactNetwork net = contact_network(chain(linear_config(kn), {0.5, 0.45, 0.5}, {d1, d2}), {});
  ASSERT_EQ(net.contacts.size(), 2u);
  EXPECT_EQ(net.contacts[0].j, 1);
  EXPECT_EQ(net.contacts[1].i, 1);
  EXPECT_NEAR(net.contacts[0].fn, kn * d1, kTight * kn);
  EXPECT_NEAR(net.contacts[1].fn, kn * d2, kTight * kn);
  EXPECT_NEAR(net.mean_fn, kn * (d1 + d2) / 2, kTight * kn);
  EXPECT_FALSE(net.strong(0));
  EXPECT_TRUE(net.strong(1));
  EXPECT_DOUBLE_EQ(net.strong_fraction(), 0.5);
}

// A stored tangential spring s gives friction kt |s| below the cap mu_static fn; above it the
// force is mu_dynamic fn. Nothing is advanced: the same state gives the same forces twice.
TEST(ContactNetwork, FrictionFromStoredSpringAndCoulombCap) {
  const double kn = 1e5, kt = 1e5, delta = 0.01, fn = kn * delta;
  SimConfig config = linear_config(kn, kt, 0.5);
  config.contact.mu_dynamic = 0.4;
  for (double spring : {0.002, 0.01}) {
    State s = chain(config, {0.5, 0.5}, {delta});
    s.contacts.push_back({10, 11, {Vec3(0, spring, 0), 0}});
    const ContactNetwork a = contact_network(s, {}), b = contact_network(s, {});
    ASSERT_EQ(a.contacts.size(), 1u);
    const double expected = kt * spring < 0.5 * fn ? kt * spring : 0.4 * fn;
    EXPECT_NEAR(a.contacts[0].ft, expected, kTight * fn) << "spring " << spring;
    EXPECT_NEAR(a.contacts[0].fn, fn, kTight * fn);
    EXPECT_EQ(a.contacts[0].ft, b.contacts[0].ft);
  }
}

// Two spheres touching across the periodic x boundary: the branch is the short vector
// (-0.96, 0, 0), not the 9.04 across the box, and x_i + branch lies outside the box.
TEST(ContactNetwork, PeriodicPairHasTheShortBranch) {
  const double kn = 1e5;
  State s;
  s.box = periodic_box(Vec3(10, 10, 10));
  s.config = linear_config(kn);
  add_sphere(s, 1, 0.5, Vec3(0.49, 5, 5));
  add_sphere(s, 2, 0.5, Vec3(9.53, 5, 5));
  const ContactNetwork net = contact_network(s, {});
  ASSERT_EQ(net.contacts.size(), 1u);
  const NetworkContact& c = net.contacts[0];
  ASSERT_EQ(c.i, 0);
  EXPECT_NEAR(c.branch.x(), -0.96, kTight);
  EXPECT_NEAR(c.fn, kn * 0.04, 1e-9 * kn);
  EXPECT_NEAR((c.x_i + c.branch).x(), -0.47, kTight);
  EXPECT_NEAR(c.contact_point.x(), 0.49 - 0.48, kTight);
}

// A contact is listed when either sphere is in a selected group; unknown groups are errors.
TEST(ContactNetwork, GroupSelection) {
  State s = chain(linear_config(1e5), {0.5, 0.5, 0.5}, {0.01, 0.02});
  const int gouge = s.particles.group_index("gouge"), block = s.particles.group_index("block");
  s.particles.group = {gouge, block, block};
  const ContactNetwork net = contact_network(s, {"gouge"});
  ASSERT_EQ(net.contacts.size(), 1u);
  EXPECT_EQ(net.contacts[0].id_j, 11);
  EXPECT_EQ(contact_network(s, {"block"}).contacts.size(), 2u);
  EXPECT_THROW(contact_network(s, {"grains"}), Error);
  EXPECT_EQ(split_groups("gouge,,driver"), (std::vector<std::string>{"gouge", "driver"}));
  EXPECT_TRUE(split_groups("").empty());
}

// A step-0 state stored out of cell order keeps its rows (the engine would sort it).
TEST(ContactNetwork, KeepsTheStorageOrderOfTheState) {
  State s = chain(linear_config(1e5), {0.5, 0.5, 0.5, 0.5}, {0.01, 0.01, 0.01});
  std::reverse(s.particles.id.begin(), s.particles.id.end());
  std::reverse(s.particles.position.begin(), s.particles.position.end());
  ASSERT_TRUE(s.config.neighbor.sort);
  const ContactNetwork net = contact_network(s, {});
  ASSERT_EQ(net.contacts.size(), 3u);
  for (const auto& c : net.contacts) {
    EXPECT_EQ(c.id_i, s.particles.id[c.i]);
    EXPECT_EQ(c.x_i, s.particles.position[c.i]);
  }
}

// On a frictional packing after some steps, the network lists exactly the engine's touching
// pairs, in its walk order, and its forces are the linear law's closed forms of each contact's
// overlap and stored spring (no damping): fn = kn overlap, |ft| = kt |s| while sticking and
// mu fn while sliding.
TEST(ContactNetwork, AgreesWithTheEngineContacts) {
  State s;
  s.box = periodic_box(Vec3(4 * 0.97 * std::sqrt(2.0), 4 * 0.97 * std::sqrt(2.0), 4 * 0.97 * std::sqrt(2.0)));
  const double kn = 1e5, kt = 5e4, mu = 0.3;
  s.config = linear_config(kn, kt, mu);
  add_specs(s, fcc_specs(4, 0.97, 0.45, 0.5, 0.05, 0.5, 7), identity_order(256));
  Simulation sim(std::move(s));
  sim.run(300);
  const ContactNetwork net = contact_network(sim, {});
  std::size_t touching = 0, sliding = 0;
  double fn_max = 0;
  sim.for_each_touching([&](const ContactView& v) {
    ASSERT_LT(touching, net.contacts.size());
    const NetworkContact& c = net.contacts[touching++];
    ASSERT_EQ(c.i, v.i);
    ASSERT_EQ(c.j, v.j);
    EXPECT_EQ(c.fn, kn * v.overlap);
    const double ft = v.history.sliding ? mu * c.fn : kt * v.history.spring.norm();
    EXPECT_NEAR(c.ft, ft, 1e-9 * c.fn);
    EXPECT_LE(c.ft, mu * c.fn * (1 + 1e-12)) << "the Coulomb cap";
    sliding += v.history.sliding;
    fn_max = std::max(fn_max, c.fn);
  });
  EXPECT_EQ(net.contacts.size(), touching);
  EXPECT_GT(touching, 200u);
  EXPECT_GT(sliding, 0u) << "the packing should have sliding contacts, so the cap is exercised";
  EXPECT_GT(fn_max, 0.0);
}

// The file: two points per segment, the second at x_i + branch (outside the box for the
// periodic pair), with the forces and the strong flag; and its XDMF sidecar.
TEST(ContactNetwork, FileHoldsSegmentsForcesAndSidecar) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("gouge_network_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  State s;
  s.box = periodic_box(Vec3(10, 10, 10));
  s.config = linear_config(1e5);
  add_sphere(s, 1, 0.5, Vec3(0.49, 5, 5));
  add_sphere(s, 2, 0.5, Vec3(9.53, 5, 5));
  add_sphere(s, 3, 0.5, Vec3(0.49, 5.955, 5));
  const ContactNetwork net = contact_network(s, {});
  ASSERT_EQ(net.contacts.size(), 2u);
  Provenance prov;
  prov.tool = "test";
  const std::string path = (dir / "net.h5").string();
  write_contact_network(path, net, prov);
  h5::File f = h5::File::open_read(path);
  const auto points = h5::read_doubles(f, "/contact_network/points", {4, 3});
  const auto segments = h5::read_ints(f, "/contact_network/segments", {2, 2});
  const auto fn = h5::read_doubles(f, "/contact_network/fn", {2});
  const auto strong = h5::read_ints(f, "/contact_network/strong", {2});
  EXPECT_EQ(segments, (std::vector<std::int64_t>{0, 1, 2, 3}));
  for (std::size_t k = 0; k < 2; ++k) {
    const NetworkContact& c = net.contacts[k];
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(points[6 * k + a], c.x_i[a]);
      EXPECT_EQ(points[6 * k + 3 + a], (c.x_i + c.branch)[a]);
    }
    EXPECT_EQ(fn[k], c.fn);
    EXPECT_EQ(strong[k], net.strong(k) ? 1 : 0);
  }
  EXPECT_EQ(strong[0] + strong[1], 1);  // overlaps 0.04 and 0.045: one above the mean
  EXPECT_TRUE(fs::exists(xdmf_path_for(path)));
  fs::remove_all(dir);
}
