// Drives hold their particles from step to step while the engine sorts its storage
// (neighbor.sort_every): across the sorts they must keep moving the same particles, by id.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "drive/boundary_vibration.hpp"
#include "drive/shear_drive.hpp"
#include "scene_builders.hpp"

namespace gouge {
namespace {

// 256 spheres of a gas (random velocities, periodic box) on an FCC lattice; every eighth is a
// kinematic sphere at rest in group "base", every eighth of the others (ids 4 mod 8) one in
// group "top". The gas moves past them, so the sorts give them other rows.
State gas_with_kinematic_groups(long sort_every) {
  const int n = 4;
  const double a = 0.92, L = n * a * std::sqrt(2.0);
  State s;
  s.box = test::periodic_box(Vec3(L, L, L));
  s.config = test::linear_config(1e5, 5e4, 0.5, 0.5);
  s.config.neighbor.sort_every = sort_every;
  const auto specs = test::fcc_specs(n, a, 0.3, 0.4, 1.0, 1.0, 7);
  test::add_specs(s, specs, test::identity_order(specs.size()));
  Particles& p = s.particles;
  const int base = p.group_index("base"), top = p.group_index("top");
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] % 4) continue;
    p.group[i] = p.id[i] % 8 ? top : base;
    p.flags[i] = kKinematic;
    p.velocity[i] = p.angular_velocity[i] = Vec3::Zero();
  }
  return s;
}

Vec3 unwrapped(const State& s, Index i) {
  return s.particles.position[i] + s.particles.image[i].cast<double>().cwiseProduct(s.box.edges);
}

// Where each member of `group` is, by id.
std::map<ParticleId, Vec3> positions_of(const State& s, const std::string& group) {
  std::map<ParticleId, Vec3> out;
  const int g = s.particles.find_group(group);
  for (Index i = 0; i < static_cast<Index>(s.particles.size()); ++i)
    if (s.particles.group[i] == g) out[s.particles.id[i]] = unwrapped(s, i);
  return out;
}

struct DriveRun {
  std::int64_t sorts = 0, rows_moved = 0;
  bool members_changed_rows = false;
  double worst_base = 0.0, worst_top = 0.0, worst_stress = 0.0;
};

// The base row vibrated along Y and the top group driven in X at 0.3 (no servo), 300 steps:
// after every step each base sphere sits at its rest position plus u(t), each top sphere at
// its start plus 0.3 t along X, and the drive's shear stress is minus the X force on the top
// group / area, all found by id.
DriveRun run_drives(long sort_every) {
  Simulation sim(gas_with_kinematic_groups(sort_every));
  VibrationSettings v;
  v.amplitude = 1e-3;
  v.frequency = 50;
  v.duration = 1.0;
  v.direction = "y";
  v.group = "base";
  BoundaryVibration shaker(v, sim.state(), sim.state().time);
  DriveSettings d;
  d.mode = "kinematic";
  d.velocity = 0.3;
  d.servo = false;
  d.group = "top";
  ShearDrive drive(d, sim.state());
  const std::map<ParticleId, Vec3> base0 = positions_of(sim.state(), "base"), top0 = positions_of(sim.state(), "top");
  const std::vector<Index> base_rows0 = shaker.members(sim.state().particles);
  const double t0 = sim.state().time, area = sim.state().box.edges[0] * sim.state().box.edges[2];
  DriveRun r;
  for (int k = 0; k < 300; ++k) {
    shaker.before_step(sim);
    drive.before_step(sim);
    sim.step();
    const State& s = sim.state();
    const double u = shaker.displacement_at(s.time);
    for (const auto& [id, x] : positions_of(s, "base"))
      r.worst_base = std::max(r.worst_base, (x - (base0.at(id) + Vec3(0.0, u, 0.0))).norm());
    for (const auto& [id, x] : positions_of(s, "top"))
      r.worst_top = std::max(r.worst_top, (x - (top0.at(id) + Vec3(0.3 * (s.time - t0), 0.0, 0.0))).norm());
    // The drive measures the forces of the step before the next one (before_step).
    drive.before_step(sim);
    double fx = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      if (s.particles.group[i] == s.particles.find_group("top")) fx += s.particles.force[i][0];
    r.worst_stress = std::max(r.worst_stress, std::abs(drive.shear_stress() + fx / area));
  }
  r.sorts = sim.diagnostics().sorts;
  r.rows_moved = sim.diagnostics().rows_moved;
  r.members_changed_rows = shaker.members(sim.state().particles) != base_rows0;
  return r;
}

TEST(DrivesAcrossSorts, VibrationAndShearDriveKeepTheirParticles) {
  const DriveRun r = run_drives(10);
  std::cout << "[drives] " << r.sorts << " sorts, " << r.rows_moved << " row changes; worst deviation base "
            << r.worst_base << ", top " << r.worst_top << ", shear stress " << r.worst_stress << "\n";
  EXPECT_EQ(r.sorts, 30) << "every 10 steps";
  EXPECT_TRUE(r.members_changed_rows) << "the sorts must move the vibrated row to other rows";
  EXPECT_LT(r.worst_base, 1e-13);
  EXPECT_LT(r.worst_top, 1e-13);
  EXPECT_LT(r.worst_stress, 1e-9);
}

// The control: the same checks pass without sorts, and the sorts are what moved the rows.
TEST(DrivesAcrossSorts, WithoutSortsTheRowsStay) {
  const DriveRun r = run_drives(0);
  EXPECT_EQ(r.sorts, 0);
  EXPECT_FALSE(r.members_changed_rows);
  EXPECT_LT(r.worst_base, 1e-13);
  EXPECT_LT(r.worst_top, 1e-13);
}

}  // namespace
}  // namespace gouge
