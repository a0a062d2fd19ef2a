// Neighbour search: the touching pairs the engine finds through its cell grid and Verlet list
// must be exactly those of a brute-force O(N^2) search with the minimum-image convention, at
// every step of a run with many list rebuilds, for polydisperse radii and mixed periodicity.
#include <gtest/gtest.h>

#include <cstring>
#include <iostream>
#include <limits>
#include <string>

#include "engine/team.hpp"

#include "scene_builders.hpp"

using namespace gouge;
using namespace gouge::test;

namespace {

struct NeighborCase {
  std::string name;
  double rmin, rmax;
  Vec3i cells;                    // FCC cubic cells per axis
  std::array<bool, 3> periodic;
  double skin;
  double inner_skin = SimConfig{}.inner_skin;  // run.inner_skin: the active list's share of the skin
  long inner_min_steps = 0;  // run.inner_min_steps: 0 keeps the inner level however often it is refreshed
};

// Spheres on an FCC lattice with nearest-neighbour distance 2 rmax + 0.02 (no initial overlap),
// radii uniform in [rmin, rmax], all of mass 1 (the search does not care about mass; equal
// masses keep the time step large compared with the motion, so the list is rebuilt often),
// random velocities plus a drift of 1 along periodic axes. Periodic axes span whole lattice cells; a non-periodic axis is closed by
// two plane walls rmax + 0.02 beyond the outermost centres.
void run_case(const NeighborCase& c, int steps) {
  const double a = 2 * c.rmax + 0.02, cube = a * std::sqrt(2.0);
  const double margin = c.rmax + 0.02;
  State s;
  Vec3 origin, edges;
  for (int ax = 0; ax < 3; ++ax) {
    if (c.periodic[ax]) {
      origin[ax] = 0.0;
      edges[ax] = c.cells[ax] * cube;
    } else {
      origin[ax] = margin - 0.25 * cube;
      edges[ax] = (c.cells[ax] - 0.5) * cube + 2 * margin;
    }
  }
  s.box.edges = edges;
  s.box.periodic = c.periodic;
  for (int ax = 0; ax < 3; ++ax) {
    if (c.periodic[ax]) continue;
    Vec3 nrm = Vec3::Zero();
    nrm[ax] = 1.0;
    s.walls.push_back(PlaneWall{"low" + std::to_string(ax), Vec3::Zero(), nrm, Vec3::Zero()});
    Vec3 top = Vec3::Zero();
    top[ax] = edges[ax];
    s.walls.push_back(PlaneWall{"high" + std::to_string(ax), top, -nrm, Vec3::Zero()});
  }
  // Friction and damping on, so that the history carry-over is exercised too (it does not
  // change which pairs touch, but a mistake there would show up as a crash or a guard).
  s.config = linear_config(1e5, 5e4, 0.5, 0.8);
  s.config.neighbor.skin = c.skin;
  s.config.inner_skin = c.inner_skin;
  s.config.inner_min_steps = c.inner_min_steps;
  s.config.guard.max_overlap = 0.5;
  s.config.time.dt_fraction = 0.2;
  auto specs = fcc_specs(c.cells, a, c.rmin, c.rmax, 2.0, 1.0, 1234, origin);
  for (auto& sp : specs) {
    sp.mass = 1.0;
    for (int ax = 0; ax < 3; ++ax)
      if (c.periodic[ax]) sp.velocity[ax] += 1.0;  // a net drift, so that many spheres wrap
  }
  add_specs(s, specs, identity_order(specs.size()));
  Simulation sim(std::move(s));

  std::int64_t touching_seen = 0, wall_touching_seen = 0, mismatches = 0, crossings = 0, duplicates = 0, wall_mismatches = 0,
               count_mismatches = 0;
  std::set<std::pair<ParticleId, ParticleId>> distinct;
  std::vector<Vec3i> last_image;
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) sim.step();
    const auto& p = sim.state().particles;
    const auto brute = brute_touching(p, sim.state().box);
    const auto engine = engine_touching(sim);
    const std::set<std::pair<ParticleId, ParticleId>> engine_set(engine.begin(), engine.end());
    if (sim.touching_count() != static_cast<std::int64_t>(brute.size()) && ++count_mismatches <= 3)
      ADD_FAILURE() << c.name << " step " << k << ": touching_count() " << sim.touching_count() << ", brute "
                    << brute.size();
    if (engine.size() != engine_set.size() && ++duplicates <= 3)
      ADD_FAILURE() << c.name << " step " << k << ": a touching pair is listed twice";
    if (brute != engine_set) {
      ++mismatches;
      if (mismatches <= 3) {
        for (const auto& pr : brute)
          if (!engine_set.count(pr)) ADD_FAILURE() << c.name << " step " << k << ": missed pair " << pr.first << "-" << pr.second;
        for (const auto& pr : engine_set)
          if (!brute.count(pr)) ADD_FAILURE() << c.name << " step " << k << ": spurious pair " << pr.first << "-" << pr.second;
      }
    }
    touching_seen += brute.size();
    distinct.insert(brute.begin(), brute.end());
    // Wall contacts: a particle touches a wall when its centre is closer than its radius.
    std::set<std::pair<int, ParticleId>> wall_engine, wall_brute;
    sim.for_each_wall_touching([&](const WallContactView& c) { wall_engine.insert({c.wall, p.id[c.particle]}); });
    for (int w = 0; w < static_cast<int>(sim.state().walls.size()); ++w) {
      const PlaneWall& pw = sim.state().walls[w];
      for (std::size_t i = 0; i < p.size(); ++i)
        if ((p.position[i] - pw.point).dot(pw.normal) < p.radius[i]) wall_brute.insert({w, p.id[i]});
    }
    if (wall_engine != wall_brute && ++wall_mismatches <= 3) ADD_FAILURE() << c.name << " step " << k << ": wall contacts differ";
    wall_touching_seen += wall_brute.size();
    if (k > 0)
      for (std::size_t i = 0; i < p.size(); ++i) crossings += (p.image[i] - last_image[i]).cwiseAbs().sum();
    last_image = p.image;
  }
  const auto& dims_edges = sim.state().box.edges;
  std::cout << "[neighbor] " << c.name << ": " << sim.state().particles.size() << " spheres, box "
            << dims_edges.transpose() << ", " << sim.diagnostics().neighbor_builds << " list builds and "
            << sim.diagnostics().neighbor_refreshes << " refreshes of the active list in " << steps
            << " steps, " << touching_seen << " touching pair-steps (" << distinct.size() << " distinct pairs), "
            << wall_touching_seen << " wall contact-steps, " << crossings << " periodic crossings, "
            << mismatches << " mismatching steps\n";
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(duplicates, 0);
  EXPECT_EQ(wall_mismatches, 0);
  EXPECT_GT(sim.diagnostics().neighbor_builds, 30) << "the test needs many rebuilds";
  const StepDiagnostics& d = sim.diagnostics();
  if (c.inner_skin < 1.0 && c.inner_min_steps == 0) {
    EXPECT_GT(d.neighbor_refreshes, 30) << "the test needs many refreshes";
  }
  if (c.inner_min_steps > 0) {
    // Verlet lists that live a few steps: refreshes would come more often than they pay.
    EXPECT_LT(d.neighbor_refreshes, d.neighbor_builds / 4) << "a fast scene should drop the inner level";
  }
  EXPECT_GT(distinct.size(), 50u) << "the test needs many contacts";
  bool any_periodic = c.periodic[0] || c.periodic[1] || c.periodic[2];
  if (any_periodic) {
    EXPECT_GT(crossings, 10) << "the test needs particles crossing periodic boundaries";
  }
}

}  // namespace

// Box edges are chosen so that the cell grid (cell edge >= 2 rmax + skin) has 2 cells on some
// periodic axis (the -1 and +1 neighbour cells coincide and must be visited once), 3..5 on
// others, and that the cut-off (2 rmax + skin) is close to half a periodic edge.
TEST(NeighborList, TouchingPairsMatchBruteForce) {
  const NeighborCase cases[] = {
      {"radii 0.1..1.0, periodic xyz", 0.1, 1.0, Vec3i(2, 3, 4), {true, true, true}, 0.05},
      {"radii 0.1..1.0, walls on all faces", 0.1, 1.0, Vec3i(3, 3, 3), {false, false, false}, 0.05},
      {"radii 0.1..1.0, periodic x z, walls y", 0.1, 1.0, Vec3i(3, 2, 2), {true, false, true}, 0.1},
      {"radii 0.35..0.5, periodic xyz", 0.35, 0.5, Vec3i(2, 4, 5), {true, true, true}, 0.05},
      {"radii 0.35..0.5, periodic x, walls y z", 0.35, 0.5, Vec3i(5, 3, 3), {true, false, false}, 0.05},
      // The active list a twentieth of the skin (refreshed every few steps), and one level.
      {"radii 0.1..1.0, periodic x z, walls y, inner skin 0.05", 0.1, 1.0, Vec3i(3, 2, 2), {true, false, true}, 0.1, 0.05},
      {"radii 0.35..0.5, periodic xyz, one level", 0.35, 0.5, Vec3i(2, 4, 5), {true, true, true}, 0.05, 1.0},
      {"radii 0.1..1.0, periodic xyz, inner level judged", 0.1, 1.0, Vec3i(2, 3, 4), {true, true, true}, 0.05, 0.25,
       SimConfig{}.inner_min_steps},
  };
  for (const auto& c : cases) run_case(c, 3000);
}

// Cell indices of coordinates a damaged input can carry (NaN, huge, negative) stay inside the
// grid instead of going through an out-of-range double-to-int cast.
TEST(NeighborList, CellIndexClampsUnrepresentableCoordinates) {
  EXPECT_EQ(cell_index(2.7, 5), 2);
  EXPECT_EQ(cell_index(0.0, 5), 0);
  EXPECT_EQ(cell_index(4.999, 5), 4);
  EXPECT_EQ(cell_index(5.0, 5), 4);
  EXPECT_EQ(cell_index(-0.5, 5), 0);
  EXPECT_EQ(cell_index(1e300, 5), 4);
  EXPECT_EQ(cell_index(-1e300, 5), 0);
  EXPECT_EQ(cell_index(std::nan(""), 5), 0);
  EXPECT_EQ(cell_index(std::numeric_limits<double>::infinity(), 5), 4);
}

// The rows of the list are found on several threads and joined in row order: the same list,
// exclusions included, for any thread count (more threads than rows too), whether the shares
// run one after the other or at once on a team; and a rebuild after the spheres have moved
// carries the same histories and touching flags.
TEST(NeighborList, ThreadedBuildGivesTheSameList) {
  State s = jammed_packing(5, 0.1, 3);  // 500 spheres
  const auto excluded = [](Index i, Index j) { return (i + j) % 7 == 0; };
  // Marks every third pair as touching with a history that names the pair.
  const auto mark = [](PairList& list) {
    for (Index i = 0; i + 1 < static_cast<Index>(list.start.size()); ++i)
      for (Index k = list.first(i); k < list.last(i); ++k)
        if (k % 3 == 0) {
          list.history.mark_touching(k);
          list.history[k].spring = Vec3(i, list.partner[k], 1.0);
        }
  };
  const auto move = [](State& t) {
    for (std::size_t i = 0; i < t.particles.size(); ++i) {
      t.particles.position[i][0] += 0.03 * std::sin(static_cast<double>(i));
      t.box.wrap_fully(t.particles.position[i], t.particles.image[i]);
    }
  };
  PairList one;
  one.build(s.particles, s.box, 0.1, excluded, 1);
  ASSERT_GT(one.pair_count(), 1000u) << "the packing must have many candidate pairs";
  mark(one);
  State moved = s;
  move(moved);
  PairList one_again = one;
  one_again.build(moved.particles, moved.box, 0.1, excluded, 1);
  std::size_t carried = 0;
  for (auto t : one_again.history.touching_flags()) carried += t;
  ASSERT_GT(carried, 100u) << "the rebuild must carry histories";
  ASSERT_LT(carried, one_again.pair_count() / 3 + 1) << "and not more than were marked";
  Team team(3);
  const PairList::TeamRun on_team = [&](const std::function<void(int, int)>& pass) { team.run(pass); };
  for (int threads : {2, 3, 1000}) {
    for (bool at_once : {false, true}) {
      if (at_once && threads != team.size()) continue;
      const std::string what = std::to_string(threads) + (at_once ? " threads at once" : " shares");
      PairList many;
      many.build(s.particles, s.box, 0.1, excluded, threads, at_once ? on_team : PairList::TeamRun{});
      EXPECT_EQ(many.start, one.start) << what;
      EXPECT_EQ(many.partner, one.partner) << what;
      mark(many);
      many.build(moved.particles, moved.box, 0.1, excluded, threads, at_once ? on_team : PairList::TeamRun{});
      EXPECT_EQ(many.partner, one_again.partner) << what;
      EXPECT_EQ(many.history.touching_flags(), one_again.history.touching_flags()) << what;
      bool same_history = many.history.size() == one_again.history.size();
      for (std::size_t k = 0; same_history && k < many.history.size(); ++k)
        same_history = many.history[k].spring == one_again.history[k].spring;
      EXPECT_TRUE(same_history) << what;
    }
  }
}

// A state that says its forces are valid but lists none of its touching pairs (a file written
// by hand or by another tool): the walks outside the force pass must still see every touching
// pair before the first step, as they do after it.
TEST(NeighborList, UnlistedContactsAreTouchingFromTheStart) {
  State s = jammed_packing(3, 0.0, 5, 1e5, 0.5);
  s = Simulation(std::move(s)).snapshot();
  ASSERT_FALSE(s.contacts.empty());
  s.contacts.clear();  // the forces stay, flagged valid
  ASSERT_TRUE(s.forces_valid);
  const Simulation sim(std::move(s));
  const auto brute = brute_touching(sim.state().particles, sim.state().box);
  const auto engine = engine_touching(sim);
  const std::set<std::pair<ParticleId, ParticleId>> engine_set(engine.begin(), engine.end());
  EXPECT_EQ(engine_set, brute);
  EXPECT_EQ(sim.touching_count(), static_cast<std::int64_t>(brute.size()));
  EXPECT_GT(brute.size(), 50u);
}

// The same for a wall: a sphere pressed into a floor, its state written with valid forces and
// then its wall contact dropped from the list, must count as touching (and its overlap's
// energy, 1/2 kn d^2, be in energy()) before the first step.
TEST(NeighborList, UnlistedWallContactsAreTouchingFromTheStart) {
  const double kn = 1e5, r = 0.5, d = 0.01;
  State s;
  s.box = open_box(Vec3(4, 4, 4));
  s.walls.push_back(PlaneWall{"floor", Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::Zero()});
  s.config = linear_config(kn, 0.3 * kn, 0.5, 1.0);
  add_sphere(s, 1, r, Vec3(2, r - d, 2));
  add_sphere(s, 2, r, Vec3(2, 2, 2));  // apart from the floor and the other sphere
  s = Simulation(std::move(s)).snapshot();
  ASSERT_EQ(s.wall_contacts.size(), 1u);
  s.wall_contacts.clear();  // the forces stay, flagged valid
  ASSERT_TRUE(s.forces_valid);
  const Simulation sim(std::move(s));
  int touching = 0;
  sim.for_each_wall_touching([&](const WallContactView&) { ++touching; });
  EXPECT_EQ(touching, 1);
  EXPECT_NEAR(sim.energy().contact_elastic, 0.5 * kn * d * d, 1e-12 * kn * d * d);
}

namespace {

struct RunRecord {
  State end;
  std::vector<std::array<double, 6>> contacts;  // ids, spring, sliding of every touching pair
  std::int64_t refreshes = 0;
};

RunRecord run_with_inner_skin(const State& start, double inner_skin, int threads, int steps) {
  State s = start;
  s.config.inner_skin = inner_skin;
  s.config.inner_min_steps = 0;  // the level kept however often it is refreshed
  s.config.threads = threads;
  Simulation sim(std::move(s));
  sim.run(steps);
  RunRecord r;
  r.end = sim.snapshot();
  const auto& p = sim.state().particles;
  sim.for_each_touching([&](const ContactView& v) {
    r.contacts.push_back({double(p.id[v.i]), double(p.id[v.j]), v.history.spring[0], v.history.spring[1],
                          v.history.spring[2], v.history.sliding ? 1.0 : 0.0});
  });
  r.refreshes = sim.diagnostics().neighbor_refreshes;
  return r;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

// The active list decides which Verlet pairs the force pass tests every step, never a result:
// a frictional, damped packing stirred hard enough that contacts form, slide and release
// (with their dashpot force) runs to the same bits with one level and with inner skins of a
// quarter and a twentieth of the skin, on one thread and on three.
TEST(NeighborList, InnerSkinGivesTheSameBits) {
  State start = jammed_packing(4, 4.0, 11, 4e4, 0.4);  // 256 spheres
  start.config.contact.restitution = 0.6;
  const int steps = 1500;
  const RunRecord reference = run_with_inner_skin(start, 1.0, 1, steps);
  EXPECT_EQ(reference.refreshes, 0);
  ASSERT_GT(reference.contacts.size(), 200u);
  std::size_t sliding = 0;
  for (const auto& c : reference.contacts) sliding += c[5] != 0.0;
  EXPECT_GT(sliding, 0u) << "the test needs sliding contacts";
  for (int threads : {1, 3})
    for (double inner : {1.0, 0.25, 0.05}) {
      const RunRecord r = run_with_inner_skin(start, inner, threads, steps);
      const std::string what = "inner skin " + std::to_string(inner) + ", " + std::to_string(threads) + " threads";
      const Particles &a = r.end.particles, &b = reference.end.particles;
      EXPECT_TRUE(same_bits(a.position, b.position)) << what;
      EXPECT_TRUE(same_bits(a.velocity, b.velocity)) << what;
      EXPECT_TRUE(same_bits(a.angular_velocity, b.angular_velocity)) << what;
      EXPECT_TRUE(same_bits(a.force, b.force)) << what;
      EXPECT_TRUE(same_bits(a.torque, b.torque)) << what;
      EXPECT_TRUE(r.contacts == reference.contacts) << what;
      if (inner < 1.0) {
        EXPECT_GT(r.refreshes, inner < 0.1 ? 100 : 10) << what;
      }
    }
}

// The Verlet list itself against an O(N^2) search: for each row i, the later rows j whose
// surfaces are closer than the skin (minimum image on periodic axes), ascending, without the
// excluded pairs and the spheres left out of the grid (bond-only). Random positions and radii
// 0.1..1.0, on grids of 2, 3 and many cells per periodic axis (the scan takes the three x cells
// of a line as one run except where it wraps) and in a closed box.
TEST(NeighborList, VerletListMatchesBruteForce) {
  struct Shape {
    std::string name;
    Vec3 edges;
    std::array<bool, 3> periodic;
  };
  const double skin = 0.1;  // cell edge 2 rmax + skin = 2.1
  const Shape shapes[] = {
      {"periodic xyz, 2 x 3 x 7 cells", Vec3(4.5, 6.5, 15.0), {true, true, true}},
      {"closed, 4 x 5 x 6 cells", Vec3(8.6, 10.6, 12.7), {false, false, false}},
      {"periodic x z, closed y, 9 x 1 x 3 cells", Vec3(19.0, 2.0, 6.4), {true, false, true}},
  };
  const auto excluded = [](Index i, Index j) { return (i + j) % 5 == 0; };
  for (const Shape& shape : shapes) {
    State s;
    s.box.edges = shape.edges;
    s.box.periodic = shape.periodic;
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int n = static_cast<int>(1.2 * shape.edges.prod());
    for (int k = 0; k < n; ++k) {
      const Vec3 x(unit(rng) * shape.edges[0], unit(rng) * shape.edges[1], unit(rng) * shape.edges[2]);
      const Index i = add_sphere(s, k + 1, 0.1 + 0.9 * unit(rng), x);
      if (k % 11 == 4) s.particles.flags[i] |= kBondOnly;
    }
    PairList list;
    list.build(s.particles, s.box, skin, excluded, 1);
    const Particles& p = s.particles;
    std::size_t pairs = 0, wrong_rows = 0, across_edges = 0;
    for (Index i = 0; i < n; ++i) {
      std::vector<Index> expected;
      if (!(p.flags[i] & kBondOnly))
        for (Index j = i + 1; j < n; ++j) {
          if ((p.flags[j] & kBondOnly) || excluded(i, j)) continue;
          const Vec3 d = p.position[j] - p.position[i];
          const double cut = p.radius[i] + p.radius[j] + skin;
          if (brute_min_image(s.box, d).squaredNorm() >= cut * cut) continue;
          expected.push_back(j);
          across_edges += brute_min_image(s.box, d) != d;
        }
      const std::vector<Index> listed(list.partner.begin() + list.first(i), list.partner.begin() + list.last(i));
      if (listed != expected && ++wrong_rows <= 3)
        ADD_FAILURE() << shape.name << ": row " << i << " lists " << listed.size() << " partners, brute force "
                      << expected.size();
      pairs += expected.size();
    }
    std::cout << "[neighbor] Verlet list, " << shape.name << ": " << n << " spheres, " << pairs << " pairs ("
              << across_edges << " across a periodic edge)\n";
    EXPECT_EQ(wrong_rows, 0u) << shape.name;
    EXPECT_GT(pairs, static_cast<std::size_t>(n)) << "the test needs many pairs";
    if (shape.periodic[0]) {
      EXPECT_GT(across_edges, 20u) << "the test needs pairs across periodic edges";
    }
  }
}
