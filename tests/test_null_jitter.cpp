// The null ensemble's jitter (perturb --null.jitter): the same seed moves the same sphere by the
// same vector whatever order the rows are stored in, and a jittered state's forces are those of
// its new positions, not the stored ones of the positions before.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "engine/simulation.hpp"
#include "protocol/perturbation.hpp"
#include "scene_builders.hpp"

namespace gouge {
namespace {
using namespace test;

std::map<ParticleId, Vec3> positions_by_id(const Particles& p) {
  std::map<ParticleId, Vec3> out;
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = p.position[i];
  return out;
}

TEST(NullJitter, SameMovesWhateverTheRowOrder) {
  const auto specs = fcc_specs(3, 1.0, 0.4, 0.45, 0.0, 0.0, 7);
  std::vector<std::size_t> reversed = identity_order(specs.size());
  std::reverse(reversed.begin(), reversed.end());
  State a, b;
  a.box = b.box = periodic_box(Vec3(3 * std::sqrt(2.0), 3 * std::sqrt(2.0), 3 * std::sqrt(2.0)));
  add_specs(a, specs, identity_order(specs.size()));
  add_specs(b, specs, reversed);
  const auto before = positions_by_id(a.particles);
  jitter_group(a, "all", 1e-3, 42);
  jitter_group(b, "all", 1e-3, 42);
  const auto moved_a = positions_by_id(a.particles), moved_b = positions_by_id(b.particles);
  int moved = 0;
  for (const auto& [id, x] : moved_a) {
    EXPECT_EQ(x, moved_b.at(id)) << "sphere id " << id;
    moved += x != before.at(id);
  }
  EXPECT_EQ(moved, static_cast<int>(specs.size()));
}

TEST(NullJitter, ForcesFollowTheJitteredPositions) {
  // A jammed frictional packing whose stored forces are valid for its positions.
  const State jammed = Simulation(jammed_packing(3, 0.0, 11, 1e5, 0.5)).snapshot();
  ASSERT_TRUE(jammed.forces_valid);
  State jittered = jammed;
  jitter_group(jittered, "all", 1e-6, 3);
  // The reference: the same positions and springs, its forces recomputed by request.
  State reference_state = jittered;
  reference_state.forces_valid = false;
  const Simulation taken(std::move(jittered)), reference(std::move(reference_state));
  const Particles &p = taken.state().particles, &q = reference.state().particles;
  ASSERT_EQ(p.size(), q.size());
  int changed = 0;  // the jitter must move the forces, or the comparison below proves nothing
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.force[i], q.force[i]) << "row " << i;
    EXPECT_EQ(p.torque[i], q.torque[i]) << "row " << i;
    changed += q.force[i] != jammed.particles.force[i];
  }
  EXPECT_GT(changed, static_cast<int>(p.size()) / 2);
}

}  // namespace
}  // namespace gouge
