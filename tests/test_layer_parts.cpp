// The parts of the layer that had no tests: RowMotion (prescribed velocity of a kinematic
// group), LayerProbe (series observables) and the gouge scene builder. The coordination
// number is checked against the count of a lattice whose contacts are known, and the three
// users of the one contact definition (series CN, network export, contact statistics) are
// checked to count the same contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "analysis/contact_network.hpp"
#include "analysis/contact_statistics.hpp"
#include "analysis/layer_observables.hpp"
#include "core/error.hpp"
#include "drive/row_motion.hpp"
#include "drive/shear_drive.hpp"
#include "scene/gouge_scene.hpp"
#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {
constexpr int kLayers = 4, kCells = 4;
constexpr double kR = 0.5, kDelta = 1e-3;
constexpr double kA = 2 * kR - kDelta;
State lattice() { return cubic_gouge_layer(kLayers, kCells, kR, kDelta, 1e5, 6e4); }
}  // namespace

TEST(RowMotion, PrescribesVelocityAndAccumulatesDisplacement) {
  Simulation sim(lattice());
  const std::vector<Index> top = group_members(sim.state().particles, groups::kDriverTop);
  std::vector<Vec3> start;
  for (Index i : top) start.push_back(sim.state().particles.position[i]);
  // v(t) = (c t, 0, 0): after n steps of dt the row moved by c dt^2 (0 + 1 + ... + n-1).
  const double c = 0.3;
  RowMotion row(sim.state(), groups::kDriverTop, [c](double t) { return Vec3(c * t, 0.0, 0.0); });
  const int n = 50;
  for (int k = 0; k < n; ++k) {
    row.before_step(sim);
    EXPECT_NEAR(sim.state().particles.velocity[top[0]][0], c * k * sim.dt(), 1e-12);
    sim.step();
  }
  const double dt = sim.dt(), moved = c * dt * dt * n * (n - 1) / 2.0;
  EXPECT_GT(moved, 1e-6) << "the row must move measurably";
  EXPECT_NEAR(row.displacement()[0], moved, 1e-9 * moved);
  for (std::size_t k = 0; k < top.size(); ++k) {
    const Vec3 d = sim.state().box.min_image(sim.state().particles.position[top[k]] - start[k]);
    EXPECT_NEAR(d[0], moved, 1e-9 * moved);
    EXPECT_EQ(d[1], 0.0);
  }
  // A new profile counts its time from the given start.
  row.set_profile([](double t) { return Vec3(0.0, t, 0.0); }, sim.state().time);
  row.before_step(sim);
  EXPECT_EQ(sim.state().particles.velocity[top[0]][1], 0.0);
  // total_force is the sum over the group of the last force pass.
  Vec3 sum = Vec3::Zero();
  for (Index i : top) sum += sim.state().particles.force[i];
  EXPECT_EQ(row.total_force(sim.state()), sum);
  EXPECT_GT(sum.norm(), 0.0) << "the top row is loaded by the lattice";
  EXPECT_THROW(RowMotion(sim.state(), groups::kGouge, [](double) { return Vec3::Zero(); }), Error)
      << "a group of dynamic particles cannot be prescribed";
}

// Every gouge sphere of the cubic lattice touches 6 neighbours (4 in its layer across the
// periodic X-Z plane, one above, one below), whatever they are.
TEST(LayerProbe, CoordinationOfALatticeAndOneContactDefinition) {
  const Simulation sim(lattice());
  const State& s = sim.state();  // the engine sorts a new scene: its rows, not the lattice's
  const GougeSceneSettings scene = cubic_gouge_scene(kR);
  const LayerProbe probe(s, scene);
  EXPECT_DOUBLE_EQ(probe.coordination(sim), 6.0);
  const long n = kLayers * kCells * kCells;
  const GougeTotals totals = probe.totals(s);
  EXPECT_NEAR(totals.mass, n * sphere_mass(1.0, kR), 1e-12);
  EXPECT_NEAR(totals.volume, n * 4.0 / 3.0 * M_PI * kR * kR * kR, 1e-12);
  EXPECT_DOUBLE_EQ(totals.mean_diameter, 2 * kR);
  EXPECT_NEAR(totals.particle_density(), 1.0, 1e-12);

  // The same contacts through the network export and the statistics: gouge-gouge contacts
  // (3 per sphere, minus the top layer's upward ones) plus one to a face row per sphere of
  // the two outer gouge layers.
  const std::vector<std::uint8_t> gouge = group_mask(s.particles, {groups::kGouge});
  const auto contacts = gouge_contacts(sim, gouge, ContactDetail::forces);
  const long expected = 3 * n - kCells * kCells + 2 * kCells * kCells;
  EXPECT_EQ(static_cast<long>(contacts.size()), expected);
  EXPECT_EQ(static_cast<long>(contact_network(sim, {groups::kGouge}).contacts.size()), expected);
  const ContactStatistics st = contact_statistics(contacts, gouge);
  EXPECT_DOUBLE_EQ(st.coordination, probe.coordination(sim));
  EXPECT_EQ(st.rattlers, 0);
  EXPECT_EQ(gouge_contacts(sim, gouge, ContactDetail::topology).size(), contacts.size());
  for (const ContactSample& c : contacts) EXPECT_NEAR(c.fn, 1e5 * kDelta, 1e-6) << "pre-load kn delta";

  // Series sample: thickness from the kinematic rows (blocks 2 rows, so one spacing each).
  DriveSettings drive_settings;
  drive_settings.servo = false;  // no target: any positive normal stress is a load
  const ShearDrive drive(drive_settings, sim.state());
  const LayerSample ls = probe.sample(sim, drive, 0.004);
  const double thickness = (kLayers + 3) * kA - 2 * 2 * kR - 2 * kR;
  EXPECT_NEAR(ls.thickness, thickness, 1e-12);
  EXPECT_NEAR(ls.packing_fraction, totals.volume / (kCells * kA * kCells * kA * thickness), 1e-12);
  EXPECT_DOUBLE_EQ(ls.coordination, 6.0);
  EXPECT_NEAR(ls.normal_stress, drive.normal_stress(), 0.0);
  EXPECT_GT(ls.normal_stress, 0.0) << "the pre-loaded lattice pushes on the top row";
  EXPECT_DOUBLE_EQ(ls.mu, ls.shear_stress / ls.normal_stress);
  EXPECT_FALSE(ls.load_lost);
  EXPECT_TRUE(std::isfinite(ls.inertia_number));

  // The layer has lost its load when the servo's target is more than twice what it carries:
  // then mu and the inertia number are undefined, and the flag says so.
  for (const double target_over_load : {1.9, 2.1}) {
    DriveSettings servo_settings;
    servo_settings.normal_stress = target_over_load * ls.normal_stress;
    const ShearDrive servo(servo_settings, sim.state());
    const LayerSample held = probe.sample(sim, servo, 0.004);
    const bool lost = target_over_load > 2.0;
    EXPECT_EQ(held.load_lost, lost) << "target " << target_over_load << " x the load";
    EXPECT_EQ(std::isnan(held.mu), lost);
    EXPECT_EQ(std::isnan(held.inertia_number), lost);
    EXPECT_EQ(held.values().back(), lost ? 1.0 : 0.0) << "load_lost is the last column";
  }
}

// A series column is declared once: one name, unit and accessor per column, in file order.
TEST(LayerSample, ColumnsAreDeclaredOnce) {
  const auto& columns = LayerSample::columns();
  std::set<std::string> names;
  for (const auto& c : columns) {
    EXPECT_TRUE(names.insert(c.declared.name).second) << "column " << c.declared.name << " declared twice";
    EXPECT_FALSE(c.declared.meaning.empty()) << c.declared.name;
  }
  for (const char* name : {"displacement", "shear_stress", "normal_stress", "mu", "thickness", "packing_fraction",
                           "core_packing_fraction", "gouge_kinetic_energy", "coordination_number", "inertia_number",
                           "total_energy", "load_lost"})
    EXPECT_EQ(names.count(name), 1u) << "the series must keep its column " << name;
  LayerSample s;
  s.normal_stress = 6000;
  s.mu = 0.4;
  s.load_lost = true;
  const std::vector<double> v = s.values();
  ASSERT_EQ(v.size(), columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].declared.name == "normal_stress") {
      EXPECT_EQ(v[c], 6000);
    }
    if (columns[c].declared.name == "mu") {
      EXPECT_EQ(v[c], 0.4);
    }
    if (columns[c].declared.name == "load_lost") {
      EXPECT_EQ(v[c], 1.0);
    }
  }
  const TimeSeries series(LayerSample::declared_columns());
  EXPECT_EQ(series.units[1], "M0/(L0 t0^2)") << "shear_stress carries the stress unit";
}

TEST(GougeScene, BuildsTheThreeLayersDeterministically) {
  GougeSceneSettings g;
  g.lx = g.lz = 6.0;
  g.gouge_particles = 60;
  const BuiltScene a = build_gouge_scene(g, 7), b = build_gouge_scene(g, 7), c = build_gouge_scene(g, 8);
  const Particles& p = a.state.particles;
  EXPECT_EQ(p.position, b.state.particles.position) << "same seed, same scene";
  EXPECT_NE(p.position, c.state.particles.position) << "another seed, another scene";

  const int nx = 6, nz = 6;  // lx / (2 block_radius)
  EXPECT_DOUBLE_EQ(a.state.box.edges[0], nx * 2 * g.block_radius);
  long gouge = 0, base = 0, top = 0, substrate = 0, driver = 0, bumps = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string& name = p.group_names[p.group[i]];
    const bool kin = p.is_kinematic(i);
    if (name == groups::kGouge) {
      ++gouge;
      EXPECT_GE(p.radius[i], g.radius_min);
      EXPECT_LE(p.radius[i], g.radius_max);
      EXPECT_FALSE(kin);
      EXPECT_FALSE(p.flags[i] & kFixedOrientation) << "gouge spheres rotate";
    } else {
      EXPECT_TRUE(p.flags[i] & kFixedOrientation) << "block spheres keep their orientation";
    }
    if (name == groups::kSubstrateBase) {
      ++base;
      EXPECT_TRUE(kin);
    }
    if (name == groups::kDriverTop) {
      ++top;
      EXPECT_TRUE(kin);
    }
    if (name == groups::kSubstrate) {
      ++substrate;
      EXPECT_FALSE(kin);
    }
    if (name == groups::kDriver) {
      ++driver;
      EXPECT_FALSE(kin);
    }
    if ((name == groups::kSubstrate || name == groups::kDriver) && p.radius[i] != g.block_radius) ++bumps;
    EXPECT_GT(p.position[i][1], 0.0);
    EXPECT_LT(p.position[i][1], a.state.box.edges[1]);
  }
  EXPECT_EQ(gouge, 60);
  EXPECT_EQ(base, nx * nz);
  EXPECT_EQ(top, nx * nz);
  // Interior and face rows (block_layers - 1 of them) plus the bumps of each block.
  EXPECT_EQ(substrate + driver, 2 * (g.block_layers - 1) * nx * nz + bumps);
  EXPECT_GT(bumps, 0) << "bump_fraction 0.5 gives roughness";
  // Bonds: in each block, X and Z neighbours in every row, Y neighbours between rows, and
  // four per bump.
  EXPECT_EQ(static_cast<long>(a.state.bonds.size()),
            2 * (2 * g.block_layers * nx * nz + (g.block_layers - 1) * nx * nz) + 4 * bumps);
  // The loose gouge does not overlap itself.
  double closest = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.group_names[p.group[i]] != groups::kGouge || p.group_names[p.group[j]] != groups::kGouge) continue;
      const double d = a.state.box.min_image(p.position[j] - p.position[i]).norm();
      closest = std::min(closest, d - p.radius[i] - p.radius[j]);
    }
  EXPECT_GT(closest, 0.0);
  // The measured gap between the face rows is the builder's initial gap less one lattice
  // sphere diameter (the gap is measured between the rows' surfaces).
  const LayerGeometry faces = measure_faces(a.state, g), outer = measure_layer(a.state, g);
  EXPECT_NEAR(faces.driver_face_y - faces.substrate_face_y, a.initial_gap, 1e-12);
  EXPECT_NEAR(faces.thickness, a.initial_gap - 2 * g.block_radius, 1e-12);
  EXPECT_NEAR(outer.thickness, faces.thickness, 1e-12) << "unstrained blocks: both measures agree";

  GougeSceneSettings bad = g;
  bad.radius_min = 0.6;
  EXPECT_THROW(build_gouge_scene(bad, 1), UsageError);
  bad = g;
  bad.radius_min = bad.radius_max = 0.1;
  EXPECT_THROW(build_gouge_scene(bad, 1), UsageError) << "spheres would fall through the block hollows";
}
