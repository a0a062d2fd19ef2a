// The team chooser (engine/team_chooser.hpp) on made-up step times: on a quiet machine the
// full team runs nearly every step; when the load makes the team slower than one thread,
// nearly every step runs on one, and the full team's probes are cut short.
#include <gtest/gtest.h>

#include <iostream>

#include "engine/team_chooser.hpp"

using namespace gouge;

namespace {

// The made-up machine: a step takes team_time on the full team (loaded_time from step load_from
// on, if load_from >= 0) and one_time on one thread; every hiccup_every-th step takes hiccup
// more (the VM took a core away), and the first spell_steps of every spell_every steps take
// spell_factor times as long, whichever team runs (the whole VM slowed).
struct Machine {
  double team_time = 0.55, one_time = 1.0;
  int load_from = -1;
  double loaded_time = 0.0;
  int hiccup_every = 0;
  double hiccup = 0.0;
  int spell_every = 0, spell_steps = 0;
  double spell_factor = 1.0;
};

Machine team_and_one(double team_time, double one_time) {
  Machine m;
  m.team_time = team_time, m.one_time = one_time;
  return m;
}

// Runs `steps` steps on machine m; returns the fraction of steps that ran on the full team and
// the total time.
std::pair<double, double> run(int steps, const Machine& m) {
  TeamChooser chooser(2);
  int on_team = 0;
  double total = 0.0;
  for (int k = 0; k < steps; ++k) {
    const int team = chooser.size();
    EXPECT_TRUE(team == 1 || team == 2);
    on_team += team == 2;
    double t = team == 1 ? m.one_time : m.load_from >= 0 && k >= m.load_from ? m.loaded_time : m.team_time;
    if (m.hiccup_every > 0 && k % m.hiccup_every == 0) t += m.hiccup;
    if (m.spell_every > 0 && k % m.spell_every < m.spell_steps) t *= m.spell_factor;
    total += t;
    chooser.record(t);
  }
  return {static_cast<double>(on_team) / steps, total};
}

}  // namespace

TEST(TeamChooser, OneThreadNeverChooses) {
  TeamChooser chooser(1);
  for (int k = 0; k < 1000; ++k) {
    EXPECT_EQ(chooser.size(), 1);
    chooser.record(1.0);
  }
}

TEST(TeamChooser, ShortRunsUseTheWholeTeam) {
  EXPECT_EQ(run(16, team_and_one(1.0, 0.1)).first, 1.0) << "the first window is the full team's (tests rely on it)";
}

TEST(TeamChooser, QuietMachineRunsTheTeam) {
  const auto [share, total] = run(200000, team_and_one(0.55, 1.0));
  std::cout << "[team] quiet: " << share << " of the steps on 2 threads, " << total / (200000 * 0.55)
            << "x the all-team time\n";
  EXPECT_GT(share, 0.98);
  EXPECT_LT(total, 1.02 * 200000 * 0.55);
}

TEST(TeamChooser, LoadedMachineFallsBackToOneThread) {
  // Under load a team step took 10x a single-thread one (docs/performance.md).
  const auto [share, total] = run(200000, team_and_one(10.0, 1.0));
  std::cout << "[team] loaded: " << share << " of the steps on 2 threads, " << total / 200000.0
            << "x the one-thread time\n";
  EXPECT_LT(share, 0.01);
  EXPECT_LT(total, 1.15 * 200000);
}

TEST(TeamChooser, LoadArrivingDuringALongHoldEndsIt) {
  // Quiet for 50,000 steps (the hold on the team has grown to its longest), then loaded.
  Machine m;
  m.load_from = 50000, m.loaded_time = 10.0;
  const auto [share, total] = run(100000, m);
  const double best = 50000 * 0.55 + 50000 * 1.0;
  std::cout << "[team] load arriving: " << total / best << "x the best time\n";
  EXPECT_LT(total, 1.1 * best);
}

TEST(TeamChooser, AnOccasionalSlowStepDoesNotDecide) {
  // Quiet, but every 97th step loses 40 single-thread steps' time (a core taken away by the VM
  // for a few milliseconds, on whichever team runs): the team must keep winning its windows.
  const int steps = 200000;
  Machine m;
  m.hiccup_every = 97, m.hiccup = 40.0;
  const auto [share, total] = run(steps, m);
  const double best = steps * 0.55 + (steps / 97 + 1) * 40.0;
  std::cout << "[team] hiccups: " << share << " of the steps on 2 threads, " << total / best
            << "x the all-team time\n";
  EXPECT_GT(share, 0.98);
  EXPECT_LT(total, 1.02 * best);
}

TEST(TeamChooser, ASlowSpellDuringAProbeCostsLittle) {
  // Quiet, but every 3,000 steps the whole VM runs 3x slower for 80 steps, whichever team runs
  // (a VM's speed flips so, docs/performance.md): a spell that falls on the team's probe window
  // and ends before the single thread's must not hand the steps to one thread for long.
  const int steps = 200000, every = 3000, spell = 80;
  const double factor = 3.0;
  Machine m;
  m.spell_every = every, m.spell_steps = spell, m.spell_factor = factor;
  const auto [share, total] = run(steps, m);
  const double best = 0.55 * (steps + (steps / every + 1) * spell * (factor - 1.0));
  std::cout << "[team] slow spells: " << share << " of the steps on 2 threads, " << total / best
            << "x the all-team time\n";
  EXPECT_GT(share, 0.97);
  EXPECT_LT(total, 1.03 * best);
}
