// The slip detector finds the large drops of a synthetic stick-slip series, measures their
// onset, drop and recurrence, and ignores noise below its hysteresis band.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "analysis/slip_events.hpp"

using namespace gouge;

namespace {
// Sawtooth: mu rises linearly from 0.25 to 0.35 over `stick`, then falls back within 1 % of it.
struct Synthetic {
  std::vector<double> t, mu, ke;
};
Synthetic sawtooth(double period, int cycles, double noise_amplitude, unsigned seed) {
  Synthetic s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-noise_amplitude, noise_amplitude);
  const double dt = period / 1000.0, fall = 0.01 * period;
  for (double t = 0; t < cycles * period; t += dt) {
    const double phase = std::fmod(t, period);
    double mu, ke;
    if (phase < period - fall) {
      mu = 0.25 + 0.10 * phase / (period - fall);
      ke = 0.1;
    } else {
      mu = 0.35 - 0.10 * (phase - (period - fall)) / fall;
      ke = 10.0;
    }
    s.t.push_back(t);
    s.mu.push_back(mu + noise(rng));
    s.ke.push_back(ke);
  }
  return s;
}
}  // namespace

TEST(SlipEvents, FindsEveryLargeDropOfANoisySawtooth) {
  const double period = 1.3;
  const Synthetic s = sawtooth(period, 6, 0.003, 42);
  SlipSettings settings;
  settings.noise = 0.01;     // above the +-0.003 noise
  settings.large_drop = 0.04;
  const auto events = detect_slips(s.t, s.mu, s.ke, settings);
  std::vector<SlipEvent> large;
  for (const auto& e : events)
    if (e.large) large.push_back(e);
  // The last fall has no confirmed trough (the series ends during it), so 5 complete events.
  ASSERT_EQ(large.size(), 5u);
  // Noise of amplitude a on a rise of slope m can move the observed peak earlier by up to
  // 2 a / m; the fall itself lasts 0.01 period.
  const double slope = 0.10 / (0.99 * period), onset_tolerance = 2 * 0.003 / slope + 0.01 * period;
  for (std::size_t k = 0; k < large.size(); ++k) {
    const double onset = (k + 1) * period - 0.01 * period;
    EXPECT_NEAR(large[k].t_start, onset, onset_tolerance) << "event " << k;
    EXPECT_NEAR(large[k].drop, 0.10, 0.01) << "event " << k;
    EXPECT_DOUBLE_EQ(large[k].ke_peak, 10.0);
    if (k > 0) {
      EXPECT_NEAR(large[k].recurrence, period, 2 * onset_tolerance);
    }
  }
  EXPECT_EQ(events.size(), large.size()) << "noise below the band must not produce microslips";
  EXPECT_TRUE(std::isnan(large[0].recurrence)) << "the first large slip has no previous onset: undefined, not 0";
}

// The report prints an undefined recurrence as "-", never as 0.0000, and the regularity line
// comes from the onsets alone.
TEST(SlipEvents, ReportShowsTheFirstRecurrenceAsUndefined) {
  const double nan = std::nan("");
  std::vector<SlipEvent> events{{1.0, 1.1, 0.3, 0.2, 0.1, 1.0, true, nan},
                                {1.5, 1.6, 0.3, 0.29, 0.01, 1.0, false, nan},
                                {3.0, 3.1, 0.3, 0.2, 0.1, 1.0, true, 2.0}};
  char* text = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&text, &size);
  ASSERT_NE(out, nullptr);
  print_slip_report(out, events);
  std::fclose(out);
  const std::string report(text, size);
  std::free(text);
  EXPECT_NE(report.find(" -\n"), std::string::npos) << report;
  EXPECT_NE(report.find(" 2.0000\n"), std::string::npos) << report;
  EXPECT_EQ(report.find("0.0000\n"), std::string::npos) << report;
  EXPECT_NE(report.find("recurrence 2.000 t0 (one interval)"), std::string::npos) << report;
}

TEST(SlipEvents, SmallDropsAreMicroslipsNotLargeEvents) {
  std::vector<double> t, mu, ke;
  // Rises with small 0.02 setbacks every 0.1 t0, one large 0.08 drop at t = 1.
  for (int k = 0; k <= 2000; ++k) {
    const double time = k * 0.001;
    double m = 0.2 + 0.1 * time - 0.02 * (std::fmod(time, 0.1) > 0.095 ? 1 : 0);
    if (time > 1.0 && time < 1.01) m -= 8.0 * (time - 1.0);
    if (time >= 1.01) m -= 0.08;
    t.push_back(time);
    mu.push_back(m);
    ke.push_back(0);
  }
  SlipSettings settings;
  settings.noise = 0.01;
  settings.large_drop = 0.04;
  const auto events = detect_slips(t, mu, ke, settings);
  int large = 0, micro = 0;
  for (const auto& e : events) (e.large ? large : micro)++;
  EXPECT_EQ(large, 1);
  EXPECT_GE(micro, 15);
}

TEST(SlipEvents, FallsInQuickSuccessionFormOneEvent) {
  // A 0.05 fall, a 0.02 rebound, then a second 0.05 fall 0.02 t0 later: one slip of 0.08.
  std::vector<double> t, mu;
  auto ramp = [&](double t0, double t1, double m0, double m1) {
    for (double x = t0; x < t1; x += 0.001) {
      t.push_back(x);
      mu.push_back(m0 + (m1 - m0) * (x - t0) / (t1 - t0));
    }
  };
  ramp(0.0, 1.0, 0.20, 0.30);
  ramp(1.0, 1.01, 0.30, 0.25);
  ramp(1.01, 1.02, 0.25, 0.27);
  ramp(1.02, 1.03, 0.27, 0.22);
  ramp(1.03, 2.0, 0.22, 0.30);
  SlipSettings settings;
  settings.noise = 0.01;
  settings.large_drop = 0.04;
  settings.merge_time = 0.05;
  auto events = detect_slips(t, mu, {}, settings);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].t_start, 1.0, 0.002);
  EXPECT_NEAR(events[0].t_end, 1.03, 0.002);
  EXPECT_NEAR(events[0].drop, 0.08, 0.002);
  settings.merge_time = 0.0;
  events = detect_slips(t, mu, {}, settings);
  EXPECT_EQ(events.size(), 2u) << "without merging the two falls are separate events";
}

// Regularity statistics of hand-made events: intervals 2 and 4 between the three large onsets
// (mean 3, population sd 1), drops 0.04, 0.06, 0.08; the microslip counts but enters neither.
TEST(SlipEvents, StatisticsOfLargeSlipsOnly) {
  auto ev = [](double t, double drop, bool large) {
    return SlipEvent{t, t + 0.1, 0.3, 0.3 - drop, drop, 1.0, large, 0.0};
  };
  const std::vector<SlipEvent> events{ev(1.0, 0.04, true), ev(2.0, 0.01, false), ev(3.0, 0.06, true),
                                      ev(7.0, 0.08, true)};
  const SlipStatistics st = summarize_slips(events);
  EXPECT_EQ(st.large, 3);
  EXPECT_EQ(st.micro, 1);
  EXPECT_NEAR(st.drop_mean, 0.06, 1e-12);
  EXPECT_NEAR(st.drop_sd, std::sqrt(8.0 / 3.0) * 0.01, 1e-12);
  EXPECT_NEAR(st.recurrence_mean, 3.0, 1e-12);
  EXPECT_NEAR(st.recurrence_sd, 1.0, 1e-12);
  EXPECT_NEAR(st.recurrence_cv, 1.0 / 3.0, 1e-12);
  const SlipStatistics one = summarize_slips({ev(1.0, 0.05, true)});
  EXPECT_EQ(one.large, 1);
  EXPECT_TRUE(std::isnan(one.recurrence_mean)) << "no interval from a single slip";
}

// Samples without a defined mu (the layer had lost its load: NaN) build no event. A sawtooth
// whose third fall runs into such a gap, and whose load is lost for a while: the falls before
// and after the gap are found as without it, the fall cut by the gap is dropped, and no event
// spans the gap (the defect: one "large slip" from the first loss to the end of the run).
TEST(SlipEvents, NoEventFromSamplesWithoutLoad) {
  const double period = 1.3;
  Synthetic s = sawtooth(period, 6, 0.0, 1);
  SlipSettings settings;
  settings.noise = 0.01;
  settings.large_drop = 0.04;
  const auto clean = detect_slips(s.t, s.mu, s.ke, settings);
  // The load is lost from the middle of the third fall to a third into the next stick phase.
  const double lost_from = 3 * period - 0.005 * period, lost_to = 3 * period + 0.3 * period;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= lost_from && s.t[k] < lost_to) s.mu[k] = std::nan("");
  const auto events = detect_slips(s.t, s.mu, s.ke, settings);
  std::vector<double> clean_onsets, onsets;
  for (const auto& e : clean)
    if (e.large) clean_onsets.push_back(e.t_start);
  for (const auto& e : events) {
    EXPECT_FALSE(e.t_start < lost_to && e.t_end >= lost_from) << "an event across the gap: " << e.t_start << ".."
                                                              << e.t_end;
    EXPECT_TRUE(std::isfinite(e.drop));
    if (e.large) onsets.push_back(e.t_start);
  }
  ASSERT_EQ(clean_onsets.size(), 5u);
  ASSERT_EQ(onsets.size(), 4u) << "the fall cut by the gap is no event";
  EXPECT_EQ(onsets[0], clean_onsets[0]);
  EXPECT_EQ(onsets[1], clean_onsets[1]);
  EXPECT_EQ(onsets[2], clean_onsets[3]);
  EXPECT_EQ(onsets[3], clean_onsets[4]);
}
