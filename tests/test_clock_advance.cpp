// Clock-advance arithmetic: the noise floor of a null ensemble, the significance of an advance
// or delay, and the threshold strain, on synthetic outcomes with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/clock_advance.hpp"
#include "analysis/slip_match.hpp"
#include "analysis/vibration_strain.hpp"
#include "core/error.hpp"

namespace gouge {
namespace {

TEST(NoiseFloor, StandardDeviationWithTheReferenceAtZero) {
  SignificanceSettings s;  // 3 sd, at least 0.05
  // Advances +-0.04 and the reference's 0: mean 0, sample sd = sqrt(2 * 0.04^2 / 2) = 0.04.
  const NoiseFloor f = noise_floor({0.04, -0.04}, 0, s);
  EXPECT_NEAR(f.sd, 0.04, 1e-15);
  EXPECT_NEAR(f.floor, 0.12, 1e-15);
  EXPECT_NEAR(f.max_abs, 0.04, 1e-15);
  EXPECT_EQ(f.members, 2);
  // A quiet ensemble: the floor never falls below min_advance.
  EXPECT_EQ(noise_floor({1e-6, -1e-6}, 0, s).floor, 0.05);
  EXPECT_EQ(noise_floor({}, 3, s).floor, 0.05);
}

TEST(Classify, AdvanceDelayAndCensoredRuns) {
  NoiseFloor f;
  f.floor = 0.1;
  EXPECT_EQ(classify(0.3, NAN, f), Significance::advance);
  EXPECT_EQ(classify(-0.3, NAN, f), Significance::delay);
  EXPECT_EQ(classify(0.05, NAN, f), Significance::none);
  EXPECT_EQ(classify(0.1, NAN, f), Significance::none) << "at the floor is not beyond it";
  // No slip by the end of the run: a delay of at least that much.
  EXPECT_EQ(classify(NAN, 0.5, f), Significance::delay);
  EXPECT_EQ(classify(NAN, 0.02, f), Significance::none);
}

TEST(ThresholdStrain, AbruptTransition) {
  const ThresholdStrain t = threshold_strain({{5e-6, true}, {1e-7, false}, {1e-6, false}, {2e-6, false},
                                              {3e-6, true}, {4e-6, true}});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.strain, 3e-6);
  EXPECT_EQ(t.below, 2e-6);
}

TEST(ThresholdStrain, AnIsolatedTriggerBelowAGapDoesNotCount) {
  // 1e-6 triggers but 2e-6 does not: the threshold is where every larger strain triggers.
  const ThresholdStrain t = threshold_strain({{1e-6, true}, {2e-6, false}, {3e-6, true}, {4e-6, true}});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.strain, 3e-6);
  EXPECT_EQ(t.below, 2e-6);
}

TEST(ThresholdStrain, NoneInRangeIsSaid) {
  const ThresholdStrain t = threshold_strain({{1e-6, false}, {2e-6, true}, {3e-6, false}});
  EXPECT_FALSE(t.found);
  EXPECT_NE(t.note.find("no threshold in range"), std::string::npos) << t.note;
}

TEST(ThresholdStrain, EveryStrainTriggers) {
  const ThresholdStrain t = threshold_strain({{2e-6, true}, {1e-6, true}});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.strain, 1e-6);
  EXPECT_EQ(t.below, 0.0);
  EXPECT_NE(t.note.find("at or below"), std::string::npos);
}

TEST(ThresholdStrain, TiesAtTheTransitionStrain) {
  // Two runs at 2e-6, one triggered and one not: 2e-6 is not yet above the transition.
  const ThresholdStrain t = threshold_strain({{1e-6, false}, {2e-6, true}, {2e-6, false}, {3e-6, true}});
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.strain, 3e-6);
}

TEST(VibrationStrain, PaperDefinition) {
  // The paper's example: c = 0.2 m/s, 1000 Hz: lambda = 2e-4 m; A = 6e-6 L0 = 9e-10 m: eps = 4.5e-6.
  LayerElasticity e;
  const double c = 0.2 / 150e-6;  // L0/t0
  e.density = 0.62;
  e.bulk_modulus = c * c * e.density;
  EXPECT_NEAR(e.sound_speed(), c, 1e-9);
  EXPECT_NEAR(e.wavelength(1000) * 150e-6, 2e-4, 1e-15);
  EXPECT_NEAR(e.strain(6e-6, 1000), 6e-6 * 150e-6 / 2e-4, 1e-18);
}

TEST(SlipMatch, FirstSlipThatReleasesTheShare) {
  StickMetadata ref;
  ref.mu_peak = 0.37;
  ref.mu_drop = 0.09;
  ref.has_mu_levels = true;
  SlipMatchSettings s;  // release 0.3: a drop of 0.027 or more, down to mu 0.343 or below
  const SlipMatch m = match_for(ref, s, 10.0, "test");
  EXPECT_NEAR(m.mu_level, 0.343, 1e-15);
  EXPECT_NEAR(m.min_drop, 0.027, 1e-15);
  const std::vector<SlipEvent> events = {
      {9.5, 9.6, 0.36, 0.20, 0.16, 0, true, 0},    // before the vibration: not it
      {10.2, 10.3, 0.36, 0.35, 0.01, 0, false, 0},  // a microslip that stays above the level
      {10.5, 10.6, 0.355, 0.340, 0.015, 0, false, 0},  // below the level, but a small drop
      {11.0, 11.1, 0.37, 0.33, 0.04, 0, true, 0},   // this one: the first step of the event
      {12.0, 12.1, 0.37, 0.28, 0.09, 0, true, 0}};
  const auto e = m.first(events);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->t_start, 11.0);
  EXPECT_THROW(match_for(std::nullopt, s, 0.0, "test"), UsageError);
  s.mu_level = 0.31;
  EXPECT_EQ(match_for(std::nullopt, s, 0.0, "test").mu_level, 0.31);
}

}  // namespace
}  // namespace gouge
