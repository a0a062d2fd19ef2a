// Checkpoint restart: a run continued from a checkpoint must be bit-for-bit the run that was
// never interrupted, and checkpoints must be reproducible byte for byte.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "config/schema.hpp"
#include "core/error.hpp"
#include "core/storage_order.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"

namespace fs = std::filesystem;
using namespace gouge;

namespace {

// A fresh directory per test, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("gouge_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Linear law with friction (mu_dynamic < mu_static, so the sliding flag changes the force),
// damping, and gravity along -y.
SimConfig packing_config() {
  SimConfig c;
  c.contact.model = "linear";
  c.contact.scale_by_radius = false;
  c.contact.kn = 2e5;
  c.contact.kt = 1e5;
  c.contact.mu_static = 0.5;
  c.contact.mu_dynamic = 0.35;
  c.contact.restitution = 0.5;
  c.gravity = Vec3(0.0, -50.0, 0.0);
  c.neighbor.skin = 0.1;
  // The rebuild schedules are the subject of the first test: no sorts, which force rebuilds at
  // the same steps in both runs (StraightRunEqualsRestartAcrossSorts has them).
  c.neighbor.sort_every = 0;
  return c;
}

constexpr double kBlockRadius = 0.45;

// 6 x 7 x 6 spheres on a jittered lattice in a box periodic in x and z, falling under gravity
// onto a base wall that slides along +x; a 2 x 2 x 2 block of them is held together by the
// 12 bonds along the cube edges. Ids run downwards and are not storage indices.
State packing_scene() {
  State s;
  s.box.edges = Vec3(6.0, 10.0, 6.0);
  s.box.periodic = {true, false, true};
  s.config = packing_config();
  Particles& p = s.particles;
  const int grains = p.group_index("grains"), block = p.group_index("block");
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> radius(0.40, 0.48), jitter(-0.03, 0.03), speed(-0.5, 0.5);
  std::vector<Index> block_index;
  std::vector<Vec3> block_cell;
  ParticleId id = 100000;
  for (int ly = 0; ly < 7; ++ly)
    for (int lx = 0; lx < 6; ++lx)
      for (int lz = 0; lz < 6; ++lz) {
        const bool in_block = (lx == 2 || lx == 3) && (lz == 2 || lz == 3) && (ly == 3 || ly == 4);
        const double r = in_block ? kBlockRadius : radius(rng);
        Vec3 x(0.5 + lx, 0.6 + ly, 0.5 + lz);
        if (!in_block) x += Vec3(jitter(rng), jitter(rng), jitter(rng));
        const Index i = p.add(id, in_block ? block : grains, r, sphere_mass(1.0, r), x);
        id -= 7;
        if (in_block) {
          block_index.push_back(i);
          block_cell.push_back(Vec3(lx, ly, lz));
        } else {
          p.velocity[i] = Vec3(speed(rng), speed(rng), speed(rng));
          p.angular_velocity[i] = Vec3(speed(rng), speed(rng), speed(rng));
        }
      }
  for (std::size_t a = 0; a < block_index.size(); ++a)
    for (std::size_t b = a + 1; b < block_index.size(); ++b)
      if ((block_cell[a] - block_cell[b]).norm() == 1.0) {
        const Index i = block_index[a], j = block_index[b];
        s.bonds.add(i, j, p.position[j] - p.position[i], 1e5, 5e4);
      }
  PlaneWall lid;
  lid.name = "lid";
  lid.point = Vec3(0.0, 9.5, 0.0);
  lid.normal = Vec3(0.0, -1.0, 0.0);
  PlaneWall base;
  base.name = "base";
  base.point = Vec3::Zero();
  base.normal = Vec3::UnitY();
  base.velocity = Vec3(0.5, 0.0, 0.0);
  s.walls = {lid, base};
  return s;
}

std::map<std::string, std::string> parameters_of(SimConfig config) {
  ConfigSchema schema;
  config.register_keys(schema);
  return schema.persistent_values();
}

Provenance test_provenance() {
  Provenance p;
  p.tool = "test_checkpoint_restart";
  p.version = "test";
  p.command_line = "unit_tests";
  return p;
}

// Steps sim and returns the steps at which the neighbour list was rebuilt.
std::vector<std::int64_t> run_recording_builds(Simulation& sim, int steps) {
  std::vector<std::int64_t> built_at;
  for (int k = 0; k < steps; ++k) {
    const auto before = sim.diagnostics().neighbor_builds;
    sim.step();
    if (sim.diagnostics().neighbor_builds != before) built_at.push_back(sim.state().step);
  }
  return built_at;
}

template <class T>
void expect_same_bits(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  std::size_t mismatches = 0, first = a.size();
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_bits(a[k], b[k])) {
      if (!mismatches) first = k;
      ++mismatches;
    }
  EXPECT_EQ(mismatches, 0u) << what << " differs in " << mismatches << " of " << a.size()
                            << " particles, first at storage index " << first;
}

std::vector<ContactRecord> sorted_contacts(std::vector<ContactRecord> c) {
  std::sort(c.begin(), c.end(), [](const ContactRecord& x, const ContactRecord& y) {
    return std::make_pair(x.a, x.b) < std::make_pair(y.a, y.b);
  });
  return c;
}

std::vector<WallContactRecord> sorted_wall_contacts(std::vector<WallContactRecord> c) {
  std::sort(c.begin(), c.end(), [](const WallContactRecord& x, const WallContactRecord& y) {
    return std::make_pair(x.wall, x.particle) < std::make_pair(y.wall, y.particle);
  });
  return c;
}

// Exact comparison of two snapshots: every per-particle array, walls, clock and history.
void expect_identical(const State& a, const State& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time, b.time)) << a.time << " vs " << b.time;
  const Particles &p = a.particles, &q = b.particles;
  ASSERT_EQ(p.size(), q.size());
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.group, q.group);
  EXPECT_EQ(p.flags, q.flags);
  expect_same_bits(p.position, q.position, "position");
  expect_same_bits(p.velocity, q.velocity, "velocity");
  expect_same_bits(p.angular_velocity, q.angular_velocity, "angular velocity");
  expect_same_bits(p.orientation, q.orientation, "orientation");
  expect_same_bits(p.force, q.force, "force");
  expect_same_bits(p.torque, q.torque, "torque");
  expect_same_bits(p.image, q.image, "periodic image");
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t w = 0; w < a.walls.size(); ++w) {
    EXPECT_TRUE(same_bits(a.walls[w].point, b.walls[w].point)) << "wall " << w;
    EXPECT_TRUE(same_bits(a.walls[w].force, b.walls[w].force)) << "wall " << w;
  }

  const auto ca = sorted_contacts(a.contacts), cb = sorted_contacts(b.contacts);
  ASSERT_EQ(ca.size(), cb.size()) << "number of touching pairs";
  std::size_t bad = 0;
  for (std::size_t k = 0; k < ca.size(); ++k) {
    ASSERT_EQ(ca[k].a, cb[k].a);
    ASSERT_EQ(ca[k].b, cb[k].b);
    if (!same_bits(ca[k].history.spring, cb[k].history.spring) || ca[k].history.sliding != cb[k].history.sliding)
      ++bad;
  }
  EXPECT_EQ(bad, 0u) << "contact histories differ";
  const auto wa = sorted_wall_contacts(a.wall_contacts), wb = sorted_wall_contacts(b.wall_contacts);
  ASSERT_EQ(wa.size(), wb.size()) << "number of wall contacts";
  for (std::size_t k = 0; k < wa.size(); ++k) {
    ASSERT_EQ(wa[k].wall, wb[k].wall);
    ASSERT_EQ(wa[k].particle, wb[k].particle);
    EXPECT_TRUE(same_bits(wa[k].history.spring, wb[k].history.spring)) << "wall contact " << k;
    EXPECT_EQ(wa[k].history.sliding, wb[k].history.sliding) << "wall contact " << k;
  }
}

struct HistoryCount {
  std::size_t contacts = 0, sliding = 0, loaded_springs = 0, wall_sliding = 0;
};
HistoryCount count_history(const State& s) {
  HistoryCount c;
  c.contacts = s.contacts.size();
  for (const auto& r : s.contacts) {
    c.sliding += r.history.sliding;
    c.loaded_springs += r.history.spring.squaredNorm() > 0.0;
  }
  for (const auto& r : s.wall_contacts) c.wall_sliding += r.history.sliding;
  return c;
}

// The packing after it has fallen onto the base and is being sheared: contacts with history,
// some of them sliding. Both runs of the restart test start from this state.
const State& settled_packing() {
  static const State settled = [] {
    Simulation sim(packing_scene());
    sim.run(4000);
    return sim.snapshot();
  }();
  return settled;
}

constexpr int kHalf = 1000;  // N: steps before and after the checkpoint

TEST(CheckpointRestart, StraightRunEqualsRestartBitForBit) {
  TempDir dir;
  const State& start = settled_packing();
  const HistoryCount at_start = count_history(start);
  ASSERT_GT(at_start.contacts, 100u) << "the packing should be dense";
  ASSERT_GT(at_start.sliding, 0u) << "some contacts should slide";
  ASSERT_GT(at_start.loaded_springs, at_start.sliding) << "sticking contacts should carry tangential springs";
  ASSERT_EQ(start.bonds.size(), 12u);

  // Straight: 2N steps.
  Simulation straight(start);
  std::vector<std::int64_t> straight_builds = run_recording_builds(straight, kHalf);
  const std::int64_t n_step = straight.state().step;
  const State straight_mid = straight.snapshot();
  {
    auto second_half = run_recording_builds(straight, kHalf);
    straight_builds.insert(straight_builds.end(), second_half.begin(), second_half.end());
  }
  const State straight_end = straight.snapshot();

  // Interrupted: N steps, checkpoint, a new Simulation from the file, N more steps.
  const std::string path = dir / "mid.h5";
  {
    Simulation first(start);
    first.run(kHalf);
    ASSERT_EQ(first.state().step, n_step);
    const State mid = first.snapshot();
    expect_identical(mid, straight_mid);  // the first halves agree before any file is involved
    write_checkpoint(path, mid, parameters_of(start.config), test_provenance());
  }
  LoadedCheckpoint loaded = read_checkpoint(path);
  loaded.state.config = start.config;
  Simulation restarted(std::move(loaded.state));
  EXPECT_EQ(restarted.state().step, n_step);
  EXPECT_EQ(restarted.diagnostics().neighbor_builds, 1) << "the restarted run builds its list at load";
  std::vector<std::int64_t> restart_builds{n_step};
  {
    auto more = run_recording_builds(restarted, kHalf);
    restart_builds.insert(restart_builds.end(), more.begin(), more.end());
  }
  const State restart_end = restarted.snapshot();

  // The neighbour lists were rebuilt on different schedules.
  auto in_second_half = [&](const std::vector<std::int64_t>& v) {
    std::vector<std::int64_t> out;
    for (auto s : v)
      if (s >= n_step) out.push_back(s);
    return out;
  };
  const auto straight_late = in_second_half(straight_builds), restart_late = in_second_half(restart_builds);
  auto describe = [](const std::vector<std::int64_t>& v) {
    std::string s;
    for (auto x : v) s += " " + std::to_string(x);
    return s;
  };
  SCOPED_TRACE("rebuilds at steps: straight" + describe(straight_builds) + "; restarted" + describe(restart_builds));
  EXPECT_EQ(std::count(straight_builds.begin(), straight_builds.end(), n_step), 0)
      << "choose N so that the straight run does not rebuild at the checkpoint step";
  auto strictly_after_n = [&](const std::vector<std::int64_t>& v) {
    return std::count_if(v.begin(), v.end(), [&](std::int64_t s) { return s > n_step; });
  };
  EXPECT_GE(strictly_after_n(straight_late), 1) << "straight run: no rebuild between N and 2N";
  EXPECT_GE(strictly_after_n(restart_late), 1) << "restarted run: no rebuild between N and 2N after the load";
  EXPECT_NE(straight_late, restart_late);

  expect_identical(restart_end, straight_end);
  const EnergyBudget es = straight.energy(), er = restarted.energy();
  EXPECT_TRUE(same_bits(es.total(), er.total()));

  // The history was still non-trivial at the end, and so was the motion of the base.
  const HistoryCount at_end = count_history(straight_end);
  EXPECT_GT(at_end.sliding + at_end.wall_sliding, 0u);
  EXPECT_GT(at_end.loaded_springs, 0u);

  // Both end states give the same file, byte for byte.
  write_checkpoint(dir / "straight.h5", straight_end, parameters_of(start.config), test_provenance());
  write_checkpoint(dir / "restarted.h5", restart_end, parameters_of(start.config), test_provenance());
  EXPECT_TRUE(file_bytes(dir / "straight.h5") == file_bytes(dir / "restarted.h5"));
}

// Steps sim, recording the steps at which it sorted its storage and rebuilt its list, and
// whether any sort put a particle in another row.
struct SortLog {
  std::vector<std::int64_t> at, built_at;
  std::int64_t moved = 0;
};
void run_recording_sorts(Simulation& sim, int steps, SortLog& log) {
  for (int k = 0; k < steps; ++k) {
    const StepDiagnostics before = sim.diagnostics();
    sim.step();
    if (sim.diagnostics().sorts != before.sorts) log.at.push_back(sim.state().step);
    if (sim.diagnostics().neighbor_builds != before.neighbor_builds) log.built_at.push_back(sim.state().step);
    log.moved += sim.diagnostics().rows_moved - before.rows_moved;
  }
}

// The settled packing sorted every 300 steps (4200, 4500, ...), with per-particle settings that
// differ from row to row: orientations integrated only for the bonded block, every fifth grain
// held without spin, background damping on the grains alone. A sort that left one of the
// engine's per-particle arrays behind would hand some sphere another's.
State sorting_packing() {
  State s = settled_packing();
  s.config.neighbor.sort_every = 300;
  s.config.orientations = "bonded";
  s.config.damping.viscous = 0.5;
  s.config.damping.groups = "grains";
  const int grains = s.particles.find_group("grains");
  int k = 0;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    if (s.particles.group[i] == grains && k++ % 5 == 0) {
      s.particles.flags[i] |= kFixedOrientation;
      s.particles.angular_velocity[i] = Vec3::Zero();
    }
  return s;
}

// The checkpoint at 5000 lies between sorts: the restarted run must sort at the straight run's
// steps, by a key that does not depend on how it stored its particles, with the contact
// history, the bonds and the velocities at the step carried along, whatever its list
// rebuilds did. (The restarted run derives its per-particle arrays afresh at the load, the
// straight run carries them through the sorts.)
TEST(CheckpointRestart, StraightRunEqualsRestartAcrossSorts) {
  TempDir dir;
  const State start = sorting_packing();
  ASSERT_EQ(start.step, 4000);

  Simulation straight(start);
  SortLog straight_sorts;
  run_recording_sorts(straight, 2 * kHalf, straight_sorts);
  const State straight_end = straight.snapshot();
  EXPECT_EQ(straight_sorts.at, (std::vector<std::int64_t>{4200, 4500, 4800, 5100, 5400, 5700, 6000}));
  EXPECT_GT(straight_sorts.moved, 0) << "the sorts must have put particles in other rows";
  EXPECT_NE(straight_end.particles.id, start.particles.id) << "the storage order must have changed";

  const std::string path = dir / "mid.h5";
  std::vector<ParticleId> stored_order;
  {
    Simulation first(start);
    SortLog first_sorts;
    run_recording_sorts(first, kHalf, first_sorts);
    ASSERT_EQ(first_sorts.at.size(), 3u);
    stored_order = first.state().particles.id;
    EXPECT_NE(stored_order, start.particles.id) << "the checkpoint must hold a sorted order";
    write_checkpoint(path, first.snapshot(), parameters_of(start.config), test_provenance());
  }
  LoadedCheckpoint loaded = read_checkpoint(path);
  loaded.state.config = start.config;
  Simulation restarted(std::move(loaded.state));
  EXPECT_EQ(restarted.state().particles.id, stored_order) << "a run restarted past step 0 keeps the order of its file";
  SortLog restart_sorts;
  run_recording_sorts(restarted, kHalf, restart_sorts);
  EXPECT_EQ(restart_sorts.at, (std::vector<std::int64_t>{5100, 5400, 5700, 6000}));
  EXPECT_GT(restart_sorts.moved, 0);
  // Between the load and the first sort the two runs rebuilt their lists at other steps.
  const auto before_sort = [](const std::vector<std::int64_t>& v) {
    std::vector<std::int64_t> out;
    for (auto s : v)
      if (s > 5000 && s < 5100) out.push_back(s);
    return out;
  };
  EXPECT_NE(before_sort(straight_sorts.built_at), before_sort(restart_sorts.built_at));
  EXPECT_GT(straight_sorts.built_at.size(), 2 * straight_sorts.at.size()) << "the list is also rebuilt between sorts";

  expect_identical(restarted.snapshot(), straight_end);
  EXPECT_TRUE(same_bits(straight.energy().total(), restarted.energy().total()));
  write_checkpoint(dir / "straight.h5", straight_end, parameters_of(start.config), test_provenance());
  write_checkpoint(dir / "restarted.h5", restarted.snapshot(), parameters_of(start.config), test_provenance());
  EXPECT_TRUE(file_bytes(dir / "straight.h5") == file_bytes(dir / "restarted.h5"));
}

// The sort key is the cell and then the id, never the row: a state stored in another order (as
// any file may be, docs/checkpoint-format.md) and continued one step before a sort is sorted
// into the same order, and from then on the two runs agree bit for bit (the step before the
// sort is a drift, particle by particle, from the forces stored with the state).
TEST(CheckpointRestart, SortsDoNotDependOnTheStoredOrder) {
  Simulation lead(sorting_packing());
  lead.run(199);  // to step 4199: the next step sorts
  const State before = lead.snapshot();
  State shuffled = before;
  std::vector<Index> order(shuffled.particles.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<Index>(k);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(5));
  shuffled.particles.permute(order);
  shuffled.bonds.remap(inverse_order(order));
  Simulation a(before), b(std::move(shuffled));
  ASSERT_NE(a.state().particles.id, b.state().particles.id);
  a.run(301);
  b.run(301);
  EXPECT_EQ(a.diagnostics().sorts, 2);  // at 4200 and 4500
  EXPECT_EQ(b.diagnostics().sorts, 2);
  expect_identical(b.snapshot(), a.snapshot());
}

// Dropping the sliding flags at the checkpoint must change the continued run: the test above
// would notice a reader or writer that lost them (mu_dynamic < mu_static here).
TEST(CheckpointRestart, SlidingFlagsMatterForTheContinuation) {
  const State& start = settled_packing();
  Simulation reference(start);
  reference.run(200);
  State without_flags = start;
  std::size_t cleared = 0;
  for (auto& c : without_flags.contacts) cleared += std::exchange(c.history.sliding, std::uint8_t{0});
  for (auto& c : without_flags.wall_contacts) cleared += std::exchange(c.history.sliding, std::uint8_t{0});
  ASSERT_GT(cleared, 0u);
  Simulation altered(std::move(without_flags));
  altered.run(200);
  const auto& a = reference.state().particles.position;
  const auto& b = altered.state().particles.position;
  std::size_t differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k) differ += !same_bits(a[k], b[k]);
  EXPECT_GT(differ, 0u);
}

// A contact record may name its pair in either order; the spring is the displacement of the
// second particle relative to the first, so swapping the ids negates it.
TEST(CheckpointRestart, ContactRecordsMayListThePairInEitherOrder) {
  const State& start = settled_packing();
  State swapped = start;
  for (auto& c : swapped.contacts) {
    std::swap(c.a, c.b);
    c.history.spring = -c.history.spring;
  }
  Simulation reference(start), other(std::move(swapped));
  reference.run(300);
  other.run(300);
  expect_identical(other.snapshot(), reference.snapshot());
}

TEST(CheckpointRestart, SameStateWrittenTwiceGivesIdenticalFiles) {
  TempDir dir;
  const State& s = settled_packing();
  write_checkpoint(dir / "first.h5", s, parameters_of(s.config), test_provenance());
  // HDF5 object timestamps have one-second resolution: make sure a second has passed.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_checkpoint(dir / "second.h5", s, parameters_of(s.config), test_provenance());
  const std::string a = file_bytes(dir / "first.h5"), b = file_bytes(dir / "second.h5");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "checkpoint files of the same state differ";
}

TEST(CheckpointRestart, ReadThenWriteReproducesTheFile) {
  TempDir dir;
  const State& s = settled_packing();
  Provenance prov = test_provenance();
  prov.seed = "7";
  prov.config_ini = "[contact]\nkn = 2e5\n";
  write_checkpoint(dir / "a.h5", s, parameters_of(s.config), prov);
  LoadedCheckpoint loaded = read_checkpoint(dir / "a.h5");
  EXPECT_EQ(loaded.parameters, parameters_of(s.config));
  EXPECT_EQ(loaded.provenance.text(), prov.text());
  EXPECT_EQ(loaded.provenance.config_ini, prov.config_ini);
  write_checkpoint(dir / "b.h5", loaded.state, loaded.parameters, loaded.provenance);
  EXPECT_TRUE(file_bytes(dir / "a.h5") == file_bytes(dir / "b.h5"))
      << "something written to a checkpoint is not read back";
}

// Motion flags, groups, orientations and periodic images survive a write and a read.
TEST(CheckpointRestart, FlagsGroupsAndImagesRoundTrip) {
  TempDir dir;
  State s = settled_packing();
  Particles& p = s.particles;
  p.flags[0] = kKinematic;
  p.flags[1] = kFixedOrientation;
  p.flags[2] = kBondOnly;
  p.flags[3] = kKinematic | kFixedOrientation;
  p.image[4] = Vec3i(-3, 0, 7);
  p.orientation[5] = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  p.group[6] = p.group_index("tracer");
  write_checkpoint(dir / "a.h5", s, parameters_of(s.config), test_provenance());
  const LoadedCheckpoint loaded = read_checkpoint(dir / "a.h5");
  const Particles& q = loaded.state.particles;
  EXPECT_EQ(q.flags, p.flags);
  EXPECT_EQ(q.group, p.group);
  EXPECT_EQ(q.group_names, p.group_names);
  EXPECT_EQ(q.id, p.id);
  expect_same_bits(q.image, p.image, "periodic image");
  expect_same_bits(q.orientation, p.orientation, "orientation");
  expect_same_bits(q.radius, p.radius, "radius");
  expect_same_bits(q.mass, p.mass, "mass");
  expect_same_bits(q.inertia, p.inertia, "inertia");
  EXPECT_EQ(loaded.state.bonds.i, s.bonds.i);
  EXPECT_EQ(loaded.state.bonds.j, s.bonds.j);
  expect_same_bits(loaded.state.bonds.rest, s.bonds.rest, "bond rest vector");
  EXPECT_EQ(loaded.state.bonds.kn, s.bonds.kn);
  EXPECT_EQ(loaded.state.bonds.ks, s.bonds.ks);
  ASSERT_EQ(loaded.state.walls.size(), s.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    EXPECT_EQ(loaded.state.walls[w].name, s.walls[w].name);
    EXPECT_TRUE(same_bits(loaded.state.walls[w].point, s.walls[w].point));
    EXPECT_TRUE(same_bits(loaded.state.walls[w].normal, s.walls[w].normal));
    EXPECT_TRUE(same_bits(loaded.state.walls[w].velocity, s.walls[w].velocity));
  }
  EXPECT_EQ(loaded.state.box.periodic, s.box.periodic);
  EXPECT_TRUE(same_bits(loaded.state.box.edges, s.box.edges));
  EXPECT_EQ(loaded.state.step, s.step);
  EXPECT_TRUE(same_bits(loaded.state.time, s.time));
  EXPECT_TRUE(loaded.state.forces_valid);
}

// The /parameters written from a SimConfig give back the same SimConfig through the schema.
TEST(CheckpointRestart, ParametersReconstructTheConfiguration) {
  TempDir dir;
  const State& s = settled_packing();
  SimConfig original = s.config;
  original.time.dt_fraction = 0.1 / 3.0;  // needs all 17 digits
  original.damping.groups = "grains,block";
  write_checkpoint(dir / "a.h5", s, parameters_of(original), test_provenance());
  const LoadedCheckpoint loaded = read_checkpoint(dir / "a.h5");
  SimConfig rebuilt;
  ConfigSchema schema;
  rebuilt.register_keys(schema);
  schema.apply(loaded.parameters, "test");
  EXPECT_EQ(parameters_of(rebuilt), parameters_of(original));
  EXPECT_TRUE(same_bits(rebuilt.time.dt_fraction, original.time.dt_fraction));
  EXPECT_TRUE(same_bits(rebuilt.gravity, original.gravity));
  EXPECT_EQ(rebuilt.contact.mu_dynamic, original.contact.mu_dynamic);
  EXPECT_EQ(rebuilt.damping.groups, original.damping.groups);
}

// A failed write leaves an existing file as it was and no temporary file behind.
TEST(CheckpointRestart, FailedWriteLeavesTheTargetUntouched) {
  TempDir dir;
  const std::string target = dir / "out.h5";
  { std::ofstream(target) << "precious\n"; }
  EXPECT_THROW(write_atomically(target, [](const h5::File&) { throw Error("disk full (simulated)"); }), Error);
  EXPECT_EQ(file_bytes(target), "precious\n");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.h5");
  }
  EXPECT_EQ(entries, 1u);
  EXPECT_THROW(write_checkpoint(dir / "no_such_dir/out.h5", settled_packing(), {}, test_provenance()), Error);
  EXPECT_FALSE(fs::exists(dir.path / "no_such_dir"));
}

}  // namespace
