// TeamSplit: the shares of a pass's work move towards the member that waited, a little per
// adaptation, and none falls below a quarter of an even share.
#include <gtest/gtest.h>

#include <numeric>

#include "engine/team_split.hpp"

using gouge::TeamSplit;

namespace {
double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }
}  // namespace

TEST(TeamSplit, StartsEvenAndMovesOnlyEveryFewPasses) {
  TeamSplit split;
  split.reset(2);
  EXPECT_EQ(split.shares(), (std::vector<double>{0.5, 0.5}));
  for (int pass = 1; pass < TeamSplit::kEvery; ++pass) EXPECT_FALSE(split.note({1e-5, 0.0}, 1e-3));
  EXPECT_EQ(split.shares(), (std::vector<double>{0.5, 0.5}));
  EXPECT_TRUE(split.note({1e-5, 0.0}, 1e-3));
  // Member 0 waited 10 us of every 1 ms pass: mean wait 5 us, so its share grows by
  // kGain * 5 / 1000 before the shares are normalised.
  const double grown = 0.5 * (1.0 + TeamSplit::kGain * 5e-3), shrunk = 0.5 * (1.0 - TeamSplit::kGain * 5e-3);
  EXPECT_NEAR(split.shares()[0], grown / (grown + shrunk), 1e-15);
  EXPECT_NEAR(sum(split.shares()), 1.0, 1e-15);
}

TEST(TeamSplit, NoShareFallsBelowAQuarterOfAnEvenOne) {
  TeamSplit split;
  split.reset(3);
  for (int pass = 0; pass < 2000; ++pass) split.note({0.0, 9e-4, 0.0}, 1e-3);
  const std::vector<double>& s = split.shares();
  EXPECT_GT(s[1], s[0]);
  EXPECT_DOUBLE_EQ(s[0], s[2]);
  EXPECT_NEAR(sum(s), 1.0, 1e-12);
  EXPECT_NEAR(s[0], 0.25 / 3.0, 1e-15);
  EXPECT_NEAR(s[1], 1.0 - 0.5 / 3.0, 1e-12);
}

TEST(TeamSplit, EqualWaitsOrNoTimeLeaveTheSharesAlone) {
  TeamSplit split;
  split.reset(2);
  for (int pass = 0; pass < 4 * TeamSplit::kEvery; ++pass) split.note({2e-5, 2e-5}, 1e-3);
  EXPECT_EQ(split.shares(), (std::vector<double>{0.5, 0.5}));
  for (int pass = 0; pass < TeamSplit::kEvery; ++pass) split.note({1e-5, 0.0}, 0.0);
  EXPECT_EQ(split.shares(), (std::vector<double>{0.5, 0.5}));
  // Waits of another team size are not this split's.
  EXPECT_FALSE(split.note({1e-5, 0.0, 0.0}, 1e-3));
}
