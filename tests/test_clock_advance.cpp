// Clock-advance arithmetic: the noise floor of a null ensemble, the significance of an advance
// or delay, and the threshold strain, on synthetic outcomes with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/clock_advance.hpp"
#include "analysis/slip_match.hpp"
#include "analysis/vibration_strain.hpp"
#include "protocol/clock_advance_table.hpp"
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

// A run outcome as read back from a series, built by hand: start checkpoint `sha`, amplitude,
// strain, the slip's onset (NaN: none) and the run's end.
RunOutcome run(const std::string& file, const std::string& sha, double amplitude, double strain, double slip_at,
               double end = 20.0, double jitter = 0.0) {
  RunOutcome o;
  o.file = file;
  o.record.start_checkpoint = "events/" + sha + ".h5";
  o.record.start_sha256 = sha;
  StickMetadata m;
  m.stick_start = 0;
  m.slip_onset = 10;
  m.recurrence = 8.0;
  o.record.reference = m;
  o.record.amplitude = amplitude;
  o.record.strain = strain;
  o.record.frequency = 1000;
  o.record.direction = "y";
  o.record.duration = 0.1;
  o.record.envelope = "hann";
  o.record.null_jitter = jitter;
  if (std::isfinite(slip_at)) o.slip = SlipEvent{slip_at, slip_at + 0.1, 0.6, 0.5, 0.1, 0.0, true, 0.0};
  o.end_time = end;
  return o;
}

TEST(ClockAdvanceTable, AdvancesFloorsAndThresholdFromOutcomes) {
  // Reference slips at 10 with T_rec 8; null members at 10.08 and 9.92 (advances -+0.01);
  // perturbed runs at strains 1..4e-6 slipping at 10 (none), 9.9 (0.0125, inside the floor),
  // 8 (0.25) and 7.6 (0.3), and one of 5e-6 with no slip by t = 14 (a delay of at least 0.5).
  const std::vector<RunOutcome> refs = {run("ref.h5", "e1", 0, NAN, 10.0)};
  const std::vector<RunOutcome> perturbed = {
      run("n1.h5", "e1", 0, NAN, 10.08, 20, 1e-12), run("n2.h5", "e1", 0, NAN, 9.92, 20, 1e-12),
      run("a1.h5", "e1", 1e-6, 1e-6, 10.0),         run("a2.h5", "e1", 2e-6, 2e-6, 9.9),
      run("a3.h5", "e1", 3e-6, 3e-6, 8.0),          run("a4.h5", "e1", 4e-6, 4e-6, 7.6)};
  const SignificanceSettings sig;
  const ClockAdvanceResult r = clock_advance(refs, perturbed, sig);
  ASSERT_EQ(r.rows.size(), 4u) << "null members are not rows";
  const NoiseFloor& f = r.references.at("e1").floor;
  EXPECT_EQ(f.members, 2);
  EXPECT_NEAR(f.sd, 0.01, 1e-12);
  EXPECT_EQ(f.floor, 0.05) << "3 sd = 0.03 is below the minimum";
  EXPECT_NEAR(r.rows[0].advance, 0.0, 1e-15);
  EXPECT_NEAR(r.rows[1].advance, 0.0125, 1e-12);
  EXPECT_NEAR(r.rows[2].advance, 0.25, 1e-12);
  EXPECT_NEAR(r.rows[3].advance, 0.3, 1e-12);
  EXPECT_EQ(r.rows[1].significance, Significance::none);
  EXPECT_EQ(r.rows[2].significance, Significance::advance);
  ASSERT_EQ(r.thresholds.size(), 1u);
  const ThresholdStrain& t = r.thresholds.begin()->second;
  ASSERT_TRUE(t.found);
  EXPECT_EQ(t.strain, 3e-6);
  EXPECT_EQ(t.below, 2e-6);

  const Table table = clock_advance_table(r, SlipMatchSettings{}, sig);
  EXPECT_EQ(table.rows(), 4u);
  const std::string csv = table.csv(Provenance{});
  EXPECT_NE(csv.find("clock_advance"), std::string::npos);
  EXPECT_NE(csv.find("noise floor 0.05"), std::string::npos);

  // A run that never slipped: a delay of at least (14 - 10) / 8.
  const ClockAdvanceResult late = clock_advance(refs, {run("late.h5", "e1", 5e-6, 5e-6, NAN, 14.0)}, sig);
  EXPECT_TRUE(std::isnan(late.rows[0].advance));
  EXPECT_NEAR(late.rows[0].delay_at_least, 0.5, 1e-12);
  EXPECT_EQ(late.rows[0].significance, Significance::delay);
  EXPECT_FALSE(late.thresholds.begin()->second.found);
}

TEST(ClockAdvanceTable, AVibratedTwinIsTimedAgainstItsOwnNullMember) {
  // Reference slips at 10 (T_rec 8); null members of seeds 1 and 2 at 10.08 and 9.92. Twins of
  // the same jitter, vibrated: seed 1 slips at 8.08 (0.25 before its member: an advance of 0.25,
  // 0.24 against the reference), seed 2 at 9.92 (its member's time: no advance, 0.01 against the
  // reference). Each twin is its own group.
  auto member = [](const char* file, long seed, double amplitude, double slip) {
    RunOutcome o = run(file, "e1", amplitude, amplitude, slip, 20, 1e-12);
    o.record.null_seed = seed;
    return o;
  };
  const std::vector<RunOutcome> refs = {run("ref.h5", "e1", 0, NAN, 10.0)};
  const std::vector<RunOutcome> perturbed = {member("n1.h5", 1, 0, 10.08), member("n2.h5", 2, 0, 9.92),
                                             member("t1.h5", 1, 3e-6, 8.08), member("t2.h5", 2, 3e-6, 9.92)};
  const SignificanceSettings sig;
  const ClockAdvanceResult r = clock_advance(refs, perturbed, sig);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].twin_reference, "n1.h5");
  EXPECT_EQ(r.rows[0].reference_slip, 10.08);
  EXPECT_NEAR(r.rows[0].advance, 0.25, 1e-12);
  EXPECT_EQ(r.rows[0].significance, Significance::advance);
  EXPECT_EQ(r.rows[1].twin_reference, "n2.h5");
  EXPECT_NEAR(r.rows[1].advance, 0.0, 1e-15);
  EXPECT_EQ(r.rows[1].significance, Significance::none);
  EXPECT_NE(r.rows[0].group, r.rows[1].group);
  EXPECT_EQ(r.thresholds.size(), 2u);
  EXPECT_EQ(r.references.at("e1").floor.members, 2) << "the null members still form the floor";
  // An unjittered run at the same strain is timed against the reference.
  const ClockAdvanceResult plain = clock_advance(refs, {run("a.h5", "e1", 3e-6, 3e-6, 8.0)}, sig);
  EXPECT_TRUE(plain.rows[0].twin_reference.empty());
  EXPECT_NEAR(plain.rows[0].advance, 0.25, 1e-12);
  // A twin without its member, or with two members of its jitter and seed, is refused.
  EXPECT_THROW(clock_advance(refs, {member("n1.h5", 1, 0, 10.08), member("t2.h5", 2, 3e-6, 9.9)}, sig), UsageError);
  EXPECT_THROW(clock_advance(refs, {member("n1.h5", 1, 0, 10.08), member("m1.h5", 1, 0, 10.0),
                                    member("t1.h5", 1, 3e-6, 8.0)}, sig),
               UsageError);
  // Twins of one seed and two jitters are two realizations: each is timed against the member
  // of its own jitter and has its own group, and the table gives the seed and jitter as numbers.
  RunOutcome coarse_member = member("c1.h5", 1, 0, 9.6), coarse_twin = member("u1.h5", 1, 3e-6, 9.6);
  coarse_member.record.null_jitter = coarse_twin.record.null_jitter = 1e-10;
  const ClockAdvanceResult both = clock_advance(refs, {member("n1.h5", 1, 0, 10.08), coarse_member,
                                                       member("t1.h5", 1, 3e-6, 8.08), coarse_twin}, sig);
  ASSERT_EQ(both.rows.size(), 2u);
  EXPECT_EQ(both.rows[1].twin_reference, "c1.h5");
  EXPECT_NEAR(both.rows[1].advance, 0.0, 1e-15);
  EXPECT_NE(both.rows[0].group, both.rows[1].group);
  EXPECT_EQ(both.thresholds.size(), 2u);
  const std::string table = clock_advance_table(both, SlipMatchSettings{}, sig).csv(Provenance{});
  EXPECT_NE(table.find("twin_seed"), std::string::npos);
  EXPECT_NE(table.find("twin_jitter"), std::string::npos);
  EXPECT_NE(table.find(",1,1e-10"), std::string::npos) << table;
  // A member that never slipped cannot time its twin.
  EXPECT_THROW(clock_advance(refs, {member("n1.h5", 1, 0, NAN), member("t1.h5", 1, 3e-6, 8.0)}, sig), Error);
}

TEST(ClockAdvanceTable, RefusesUnmatchedAndDoubledReferences) {
  const SignificanceSettings sig;
  const std::vector<RunOutcome> refs = {run("ref.h5", "e1", 0, NAN, 10.0)};
  EXPECT_THROW(clock_advance(refs, {run("x.h5", "other", 1e-6, 1e-6, 9.0)}, sig), UsageError);
  EXPECT_THROW(clock_advance({refs[0], refs[0]}, {}, sig), UsageError);
  EXPECT_THROW(clock_advance({run("p.h5", "e1", 1e-6, 1e-6, 10.0)}, {}, sig), UsageError) << "a perturbed reference";
  EXPECT_THROW(clock_advance({run("r.h5", "e1", 0, NAN, NAN)}, {}, sig), Error) << "a reference without its slip";
}

}  // namespace
}  // namespace gouge
