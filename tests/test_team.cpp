// The engine's thread team (engine/team.hpp): every member runs every pass once, the barrier
// holds everyone until all have arrived, a team whose workers have fallen asleep still wakes,
// and two teams in one process do not share anything.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "engine/team.hpp"

using namespace gouge;

TEST(Team, EveryMemberRunsEachPassOnce) {
  for (int threads : {1, 2, 3, 5}) {
    Team team(threads);
    std::vector<int> calls(threads, 0);
    std::atomic<int> wrong_size{0};
    for (int run = 0; run < 1000; ++run)
      team.run([&](int member, int size) {
        calls[member] += 1;
        if (size != threads) wrong_size += 1;
      });
    for (int m = 0; m < threads; ++m) EXPECT_EQ(calls[m], 1000) << "member " << m << " of " << threads;
    EXPECT_EQ(wrong_size.load(), 0);
  }
}

// Each member writes its slot, meets the others, then reads all slots: a barrier that let a
// member through early would show it a slot of the previous round.
TEST(Team, BarrierHoldsUntilAllArrive) {
  const int threads = 3, rounds = 20000;
  Team team(threads);
  std::vector<int> slot(threads, -1);
  std::atomic<int> stale{0};
  team.run([&](int member, int size) {
    for (int r = 0; r < rounds; ++r) {
      slot[member] = r;
      team.meet();
      for (int m = 0; m < size; ++m)
        if (slot[m] != r) stale += 1;
      team.meet();  // nobody writes round r + 1 while another still reads round r
    }
  });
  EXPECT_EQ(stale.load(), 0);
}

// The workers sleep once the spin budget is spent; the next run (and a barrier that one member
// reaches late) must wake them.
TEST(Team, WakesSleepingMembers) {
  Team team(2);
  std::vector<int> seen(2, 0);
  for (int run = 0; run < 5; ++run) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    team.run([&](int member, int) {
      if (member == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      team.meet();
      seen[member] += 1;
    });
  }
  EXPECT_EQ(seen[0], 5);
  EXPECT_EQ(seen[1], 5);
}

// Two teams driven from two threads at once: each sees only its own members.
TEST(Team, TeamsAreIndependent) {
  std::vector<long> sums(2, 0);
  std::vector<std::thread> drivers;
  for (int t = 0; t < 2; ++t)
    drivers.emplace_back([&sums, t] {
      Team team(2);
      std::vector<long> part(2, 0);
      for (int run = 0; run < 2000; ++run)
        team.run([&](int member, int) {
          part[member] += member + 1;
          team.meet();
        });
      sums[t] = part[0] + part[1];
    });
  for (auto& d : drivers) d.join();
  EXPECT_EQ(sums[0], 2000 * 3);
  EXPECT_EQ(sums[1], 2000 * 3);
}

// run_shares() on a team that is already running (called from one of its passes) does the
// members' shares one after the other on the calling thread instead of waiting for itself;
// from two threads at once, one of them gets the team and the other runs the shares alone.
TEST(Team, SharesRunWhileTheTeamIsHeld) {
  Team team(2);
  std::vector<int> nested(4, 0);
  team.run([&](int member, int) {
    if (member != 0) return;
    team.run_shares([&](int m, int size) { nested[2 * m + (size == 2)] += 1; });
  });
  EXPECT_EQ(nested, (std::vector<int>{0, 1, 0, 1}));
  std::atomic<long> total{0};
  std::vector<std::thread> callers;
  for (int t = 0; t < 2; ++t)
    callers.emplace_back([&] {
      for (int r = 0; r < 2000; ++r) team.run_shares([&](int m, int) { total += m + 1; });
    });
  for (auto& c : callers) c.join();
  EXPECT_EQ(total.load(), 2L * 2000 * 3);
}
