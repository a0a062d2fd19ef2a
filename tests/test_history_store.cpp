// The per-contact history store (contact/history_store.hpp) and the law's declared history
// (contact/history.hpp): carried over at rebuilds, renumbered at re-sorts, zeroed on
// separation, and written to and read from the checkpoint under the names the law declares.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <type_traits>
#include <utility>

#include "contact/history_store.hpp"
#include "io/checkpoint.hpp"
#include "io/history_fields.hpp"
#include "neighbor/pair_list.hpp"

#include "scene_builders.hpp"

namespace fs = std::filesystem;
using namespace gouge;
using namespace gouge::test;

namespace {

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// A history that names its pair by the particles' ids: the spring (id_i, id_j, 1) as seen from
// i, sliding when id_i + id_j is odd.
ContactHistory naming(ParticleId a, ParticleId b) {
  ContactHistory h;
  h.spring = Vec3(static_cast<double>(a), static_cast<double>(b), 1.0);
  h.sliding = (a + b) % 2;
  return h;
}

// Marks every second candidate pair of the list as touching with a history naming it.
std::size_t mark(PairList& list, const Particles& p) {
  std::size_t marked = 0;
  for (Index i = 0; i + 1 < static_cast<Index>(list.start.size()); ++i)
    for (Index k = list.first(i); k < list.last(i); ++k)
      if (k % 2 == 0) {
        list.history.set(k, naming(p.id[i], p.id[list.partner[k]]), true);
        ++marked;
      }
  return marked;
}

// Every pair of the list either is fresh or carries, touching, the history that names it: as
// marked from its row (naming(id_i, id_j)), or marked from the other end before a re-sort
// swapped the pair's ends (naming(id_j, id_i) seen from i). Counts both kinds.
struct Named {
  std::size_t carried = 0, swapped = 0;
};
Named expect_named(const PairList& list, const Particles& p, const std::string& what) {
  Named out;
  std::size_t wrong = 0;
  for (Index i = 0; i + 1 < static_cast<Index>(list.start.size()); ++i)
    for (Index k = list.first(i); k < list.last(i); ++k) {
      if (!list.history.carries(k)) continue;
      ++out.carried;
      const ContactHistory& h = list.history[k];
      const ParticleId a = p.id[i], b = p.id[list.partner[k]];
      const auto is = [&](const ContactHistory& want) {
        return same_bits(h.spring, want.spring) && h.sliding == want.sliding;
      };
      const bool swapped = is(naming(b, a).seen_from_other_end());
      out.swapped += swapped;
      if (!list.history.touching(k) || !(is(naming(a, b)) || swapped)) ++wrong;
    }
  EXPECT_EQ(wrong, 0u) << what << ": pairs carrying another pair's history, or not as seen from their row";
  return out;
}

}  // namespace

// The store on its own: a rebuild carries named slots to their new places and starts the
// others afresh; forget() returns a slot to a fresh contact's state.
TEST(HistoryStore, CarriesForgetsAndPermutes) {
  HistoryStore<ContactHistory> store;
  store.begin_rebuild(4);
  for (std::size_t k = 0; k < 4; ++k) store.fresh(k);
  store.end_rebuild();
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_FALSE(store.carries(k));
    store.set(k, naming(10 + k, 20 + k), k != 2);
  }
  EXPECT_TRUE(store.carries(2)) << "a spring without the touching flag is still carried";

  store.begin_rebuild(5);
  const std::size_t from[5] = {3, 99, 0, 2, 99};  // 99: a new contact
  for (std::size_t q = 0; q < 5; ++q)
    if (from[q] == 99)
      store.fresh(q);
    else
      store.carry(q, from[q]);
  store.end_rebuild();
  ASSERT_EQ(store.size(), 5u);
  for (std::size_t q = 0; q < 5; ++q) {
    if (from[q] == 99) {
      EXPECT_FALSE(store.carries(q)) << q;
      continue;
    }
    EXPECT_TRUE(same_bits(store[q].spring, naming(10 + from[q], 20 + from[q]).spring)) << q;
    EXPECT_EQ(store.touching(q), from[q] != 2) << q;
  }

  store.forget(0);
  EXPECT_FALSE(store.touching(0));
  EXPECT_FALSE(store.carries(0)) << "a separated contact is a fresh one";
  EXPECT_TRUE(same_bits(store[0].spring, Vec3(Vec3::Zero())));

  // Slot 2 (old 0) is seen from the other end: the spring negated, the flag kept.
  store.permute({{2, true}, {3, false}});
  ASSERT_EQ(store.size(), 2u);
  EXPECT_TRUE(same_bits(store[0].spring, Vec3(-naming(10, 20).spring)));
  EXPECT_EQ(store[0].sliding, naming(10, 20).sliding);
  EXPECT_TRUE(same_bits(store[1].spring, naming(12, 22).spring));
  EXPECT_FALSE(store.touching(1));
}

// Through the pair list: a rebuild after the spheres moved keeps each surviving pair's own
// history (on 1 and 3 shares of rows), and a re-sort moves every history with its pair, turned
// where the pair's ends swap, so that the build after it finds it again.
TEST(HistoryStore, PairListCarriesAndRenumbers) {
  State s = jammed_packing(5, 0.1, 3);  // 500 spheres
  const Particles& p = s.particles;
  for (int threads : {1, 3}) {
    const std::string what = std::to_string(threads) + " shares";
    PairList list;
    list.build(p, s.box, 0.1, {}, threads);
    const std::size_t marked = mark(list, p);
    ASSERT_GT(marked, 500u);
    State moved = s;
    for (std::size_t i = 0; i < moved.particles.size(); ++i) {
      moved.particles.position[i][1] += 0.04 * std::cos(static_cast<double>(3 * i));
      moved.box.wrap_fully(moved.particles.position[i], moved.particles.image[i]);
    }
    list.build(moved.particles, moved.box, 0.1, {}, threads);
    const Named rebuilt = expect_named(list, moved.particles, what + ", rebuild");
    const std::size_t carried = rebuilt.carried;
    EXPECT_EQ(rebuilt.swapped, 0u) << what;
    EXPECT_GT(carried, marked / 2) << what << ": most marked pairs survive the move";
    EXPECT_LE(carried, marked) << what;

    // A random re-sort (new row new_of_old[i] holds old row i).
    std::vector<Index> order(moved.particles.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Index>(i);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    std::vector<Index> new_of_old(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = static_cast<Index>(k);
    State sorted = moved;
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted.particles.position[k] = moved.particles.position[order[k]];
      sorted.particles.radius[k] = moved.particles.radius[order[k]];
      sorted.particles.id[k] = moved.particles.id[order[k]];
      sorted.particles.flags[k] = moved.particles.flags[order[k]];
    }
    list.renumber(new_of_old);
    list.build(sorted.particles, sorted.box, 0.1, {}, threads);
    const Named resorted = expect_named(list, sorted.particles, what + ", re-sort");
    EXPECT_EQ(resorted.carried, carried) << what << ": none lost";
    EXPECT_GT(resorted.swapped, carried / 4) << what << ": the shuffle must swap the ends of many pairs";
  }
}

// The shipped laws declare the tangential spring alone; parts compose without the stateless ones.
namespace {
struct AgeHistory {  // a test part's history: a double and a vector
  double age = 0.0;
  Vec3 roll = Vec3::Zero();
  template <class H, class Visit>
  static void for_each_field(H& h, Visit&& visit) {
    visit(HistoryField{"age", HistoryField::Quantity::none}, h.age);
    visit(HistoryField{"roll", HistoryField::Quantity::length}, h.roll);
  }
  AgeHistory seen_from_other_end() const { return {age, -roll}; }
  bool at_rest() const { return age == 0.0 && roll.squaredNorm() == 0.0; }
};
using TwoParts = compose_history_t<NoHistory, TangentialHistory, NoHistory, AgeHistory>;
}  // namespace

TEST(HistoryStore, LawsDeclareTheirHistory) {
  static_assert(std::is_same_v<LinearLaw::History, TangentialHistory>);
  static_assert(std::is_same_v<HertzMindlinLaw::History, TangentialHistory>);
  static_assert(std::is_same_v<ContactHistory, TangentialHistory>);
  static_assert(std::is_same_v<compose_history_t<NoHistory, NoHistory>, NoHistory>);
  static_assert(std::is_same_v<TwoParts, CombinedHistory<TangentialHistory, AgeHistory>>);
  TwoParts h;
  h.spring = Vec3(1, 2, 3);
  h.sliding = 1;
  h.roll = Vec3(4, 5, 6);
  EXPECT_FALSE(h.at_rest());
  const TwoParts o = h.seen_from_other_end();
  EXPECT_EQ(o.spring, Vec3(-1, -2, -3));
  EXPECT_EQ(o.roll, Vec3(-4, -5, -6));
  EXPECT_EQ(o.sliding, 1);
  EXPECT_TRUE(TwoParts{}.at_rest());
}

namespace {
std::string temp_file(const std::string& name) {
  return (fs::temp_directory_path() / ("gouge_history_" + std::to_string(::getpid()) + "_" + name)).string();
}
}  // namespace

// The declared fields round-trip through the checkpoint's datasets bit for bit, under the
// declared names, shapes and units: the shipped history as schema version 1 lays it out
// (spring c x 3 in L0, sliding c bytes), and a composed one with every field type.
TEST(HistoryStore, DeclaredFieldsRoundTripThroughTheCheckpoint) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  std::vector<TwoParts> records(37);
  for (std::size_t k = 0; k < records.size(); ++k) {
    records[k].spring = Vec3(u(rng), u(rng), k == 5 ? -0.0 : u(rng));
    records[k].sliding = k % 3 == 0;
    records[k].age = u(rng);
    records[k].roll = Vec3(u(rng), u(rng), u(rng));
  }
  const std::string path = temp_file("fields.h5");
  {
    h5::File f = h5::File::create(path);
    write_history(f, "/gouge/contacts", records);
    std::vector<ContactHistory> shipped(records.begin(), records.end());
    write_history(f, "/gouge/wall_contacts", shipped);
    write_history(f, "/empty", std::vector<ContactHistory>{});
  }
  h5::File f = h5::File::open_read(path);
  const std::vector<TwoParts> back = read_history<TwoParts>(f, "/gouge/contacts", records.size());
  ASSERT_EQ(back.size(), records.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    EXPECT_TRUE(same_bits(back[k].spring, records[k].spring)) << k;
    EXPECT_EQ(back[k].sliding, records[k].sliding) << k;
    EXPECT_TRUE(same_bits(back[k].age, records[k].age)) << k;
    EXPECT_TRUE(same_bits(back[k].roll, records[k].roll)) << k;
  }
  // The version-1 layout: read back as plain datasets.
  const auto spring = h5::read_doubles(f, "/gouge/wall_contacts/spring", {records.size(), 3});
  const auto sliding = h5::read_ints(f, "/gouge/wall_contacts/sliding", {records.size()});
  for (std::size_t k = 0; k < records.size(); ++k) {
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(same_bits(spring[3 * k + a], records[k].spring[a])) << k;
    EXPECT_EQ(sliding[k], records[k].sliding) << k;
  }
  EXPECT_EQ(h5::attr_text(f, "/gouge/wall_contacts/spring", "unit"), "L0");
  EXPECT_EQ(h5::attr_text(f, "/gouge/contacts/roll", "unit"), "L0");
  EXPECT_FALSE(h5::has_attr(f, "/gouge/contacts/age", "unit"));
  EXPECT_FALSE(h5::has_attr(f, "/gouge/contacts/sliding", "unit"));
  EXPECT_TRUE(read_history<ContactHistory>(f, "/empty", 0).empty());
  // A missing field is an error that names it.
  try {
    read_history<TwoParts>(f, "/gouge/wall_contacts", records.size());
    ADD_FAILURE() << "a missing declared field must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("age"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

// A checkpoint written before the law declared its history (schema version 1, the prepared
// quick state) loads with every contact's spring and flag exactly as the file holds them.
TEST(HistoryStore, ReadsAVersionOneCheckpoint) {
  const std::string path =
      (fs::path(__FILE__).parent_path().parent_path() / "data" / "prepared" / "quick-sheared.h5").string();
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not there";
  const LoadedCheckpoint loaded = read_checkpoint(path);
  h5::File f = h5::File::open_read(path);
  EXPECT_EQ(h5::attr_text(f, "/h5md/modules/gouge", "version"), "1");
  const std::size_t c = loaded.state.contacts.size();
  ASSERT_GT(c, 1000u);
  const auto ids = h5::read_ints(f, "/gouge/contacts/ids", {c, 2});
  const auto spring = h5::read_doubles(f, "/gouge/contacts/spring", {c, 3});
  const auto sliding = h5::read_ints(f, "/gouge/contacts/sliding", {c});
  std::size_t slid = 0, loaded_springs = 0;
  for (std::size_t k = 0; k < c; ++k) {
    const ContactRecord& r = loaded.state.contacts[k];
    EXPECT_EQ(r.a, ids[2 * k]);
    EXPECT_EQ(r.b, ids[2 * k + 1]);
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(same_bits(r.history.spring[a], spring[3 * k + a])) << k;
    EXPECT_EQ(r.history.sliding, sliding[k]) << k;
    slid += r.history.sliding;
    loaded_springs += r.history.spring.squaredNorm() > 0.0;
  }
  EXPECT_GT(slid, 0u) << "the state must have sliding contacts";
  EXPECT_GT(loaded_springs, c / 2) << "and loaded springs";
}

// In the engine: a contact that separates forgets its spring, on every kernel, for pairs and
// for wall contacts alike. A sphere drops onto a kinematic sphere (or a wall) with a sideways
// velocity, bounces a little under gravity and lands again, staying within the skin, so the
// pair stays in the list and keeps its slot between the landings. The friction is too high to
// slide, so the spring the first landing ends with is large; the second landing's spring starts
// afresh: at its first step it is one step's tangential displacement (a spring carried over
// would be as large as the first one's last).
namespace {
struct Landing {
  double first = 0.0, last = 0.0;  // the spring's length
  int steps = 0;
};
// The first two landings, from `spring` (the spring's length, or < 0 while apart) after each step.
template <class Spring>
std::vector<Landing> two_landings(Simulation& sim, const Spring& spring) {
  std::vector<Landing> landings;
  bool was = false;
  for (int step = 0; step < 40000; ++step) {
    sim.step();
    const double s = spring();
    const bool touching = s >= 0.0;
    if (touching && !was && landings.size() == 2) break;  // the second has ended
    if (touching && !was) landings.push_back({s, s, 0});
    if (touching) landings.back().last = s, ++landings.back().steps;
    was = touching;
  }
  return landings;
}
void expect_fresh_second_landing(const std::vector<Landing>& landings, const std::string& what) {
  ASSERT_EQ(landings.size(), 2u) << what << ": the sphere must land twice";
  for (const Landing& e : landings) ASSERT_GT(e.steps, 10) << what << ": each landing lasts some steps";
  EXPECT_GT(landings[0].last, 5.0 * landings[0].first) << what << ": the spring must grow in the contact";
  EXPECT_LT(landings[1].first, 0.2 * landings[0].last) << what << ": the second landing starts afresh";
}
State bouncing_scene(const std::string& kernel) {
  State s;
  s.config = linear_config(2e3, 20.0, 1e6);  // a soft shear spring: it grows through the contact
  s.config.kernel = kernel;
  s.config.gravity = Vec3(0.0, -10.0, 0.0);
  s.box = periodic_box(Vec3(4.0, 4.0, 4.0));
  s.box.periodic = {true, false, true};
  return s;
}
}  // namespace

TEST(HistoryStore, SeparatedContactsStartAfresh) {
  for (const std::string kernel : {"scalar", "auto"}) {
    State s = bouncing_scene(kernel);
    const Index floor = add_sphere(s, 1, 0.5, Vec3(2.0, 1.0, 2.0));
    s.particles.flags[floor] |= kKinematic;
    add_sphere(s, 2, 0.5, Vec3(2.0, 2.0, 2.0), Vec3(0.3, -0.5, 0.0));
    Simulation sim(std::move(s));
    expect_fresh_second_landing(two_landings(sim, [&] {
                                  double spring = -1.0;
                                  sim.for_each_touching([&](const ContactView& c) { spring = c.history.spring.norm(); });
                                  return spring;
                                }),
                                "pair, " + kernel);
  }
  State s = bouncing_scene("auto");
  PlaneWall wall;
  wall.name = "floor";
  wall.point = Vec3(0.0, 0.5, 0.0);
  s.walls.push_back(wall);
  add_sphere(s, 1, 0.5, Vec3(2.0, 1.0, 2.0), Vec3(0.3, -0.5, 0.0));
  Simulation sim(std::move(s));
  expect_fresh_second_landing(two_landings(sim, [&] {
                                double spring = -1.0;
                                sim.for_each_wall_touching(
                                    [&](const WallContactView& c) { spring = c.history.spring.norm(); });
                                return spring;
                              }),
                              "wall");
}
