// run.orientations = bonded integrates orientations only where bonds read them: every other
// number of the run (positions, velocities, spins, forces, torques, springs, the bonded
// spheres' orientations) is the same bit for bit as with "all", and the unbonded spheres keep
// the orientation they started with.
#include <gtest/gtest.h>

#include <cstring>

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

// A frictional FCC packing with random motion, where every fourth sphere is bonded to the next.
State bonded_packing() {
  const int n = 3;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  State s;
  s.box = periodic_box(Vec3(L, L, L));
  s.config = linear_config(1e5, 5e4, 0.5, 0.5);
  s.config.guard.max_overlap = 0.4;
  add_specs(s, fcc_specs(n, a, 0.35, 0.5, 0.5, 1.0, 7), identity_order(4 * n * n * n));
  const Particles& p = s.particles;
  for (Index i = 0; i + 1 < static_cast<Index>(p.size()); i += 4)
    s.bonds.add(i, i + 1, s.box.min_image(p.position[i + 1] - p.position[i]), 1e5, 5e4);
  return s;
}

State run(State s, const std::string& orientations) {
  s.config.orientations = orientations;
  Simulation sim(std::move(s));
  sim.run(300);
  return sim.snapshot();
}

bool same(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }
bool same(const Quat& a, const Quat& b) { return std::memcmp(a.coeffs().data(), b.coeffs().data(), 4 * sizeof(double)) == 0; }

}  // namespace

TEST(Orientations, BondedOnlyChangesNothingButUnbondedOrientations) {
  const State start = bonded_packing();
  const State all = run(start, "all"), bonded = run(start, "bonded");
  const Particles &p = all.particles, &q = bonded.particles, &p0 = start.particles;
  ASSERT_EQ(p.size(), q.size());
  std::size_t bonded_spheres = 0, turned_in_all = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_TRUE(same(p.position[i], q.position[i]) && same(p.velocity[i], q.velocity[i]) &&
                same(p.angular_velocity[i], q.angular_velocity[i]) && same(p.force[i], q.force[i]) &&
                same(p.torque[i], q.torque[i]))
        << "sphere " << i;
    const bool has_bond = i % 4 < 2;  // bonded_packing: rows 4k and 4k + 1
    bonded_spheres += has_bond;
    if (has_bond) {
      EXPECT_TRUE(same(p.orientation[i], q.orientation[i])) << "bonded sphere " << i;
    } else {
      EXPECT_TRUE(same(q.orientation[i], p0.orientation[i])) << "unbonded sphere " << i << " turned";
      turned_in_all += !same(p.orientation[i], p0.orientation[i]);
    }
  }
  EXPECT_EQ(bonded_spheres, p.size() / 2);
  EXPECT_GT(turned_in_all, p.size() / 4) << "with 'all' the unbonded spheres must turn";
  ASSERT_EQ(all.contacts.size(), bonded.contacts.size());
  for (std::size_t c = 0; c < all.contacts.size(); ++c)
    EXPECT_TRUE(same(all.contacts[c].history.spring, bonded.contacts[c].history.spring)) << "contact " << c;
}
