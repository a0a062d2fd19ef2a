// The least-squares line and the initial-unloading fit of the shear-modulus probe, on
// synthetic data whose slope is known: exact lines are recovered to round-off, noisy ones
// within their standard error, and a loop whose loading branch is softer than its unloading
// branch (a yielding network) gives the unloading slope, not a blend.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/line_fit.hpp"
#include "core/error.hpp"

using namespace gouge;

TEST(LineFit, ExactLineAtMicroStrainsKeepsItsDigits) {
  // Strains of 1e-6 around an offset of 1: raw moments would cancel catastrophically here.
  std::vector<double> x, y;
  for (int k = 0; k < 50; ++k) {
    x.push_back(1.0 + 1e-6 * k);
    y.push_back(3.0 + 2.5e6 * (x.back() - 1.0));
  }
  const LineFit f = fit_line(x, y);
  EXPECT_NEAR(f.slope, 2.5e6, 2.5e6 * 1e-7);
  EXPECT_LT(f.rms_residual, 1e-8);
  EXPECT_EQ(f.points, 50);
}

TEST(LineFit, NoisySlopeWithinItsStandardError) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5);
  const double slope = 2.0e6, sigma = 0.5;
  std::vector<double> x, y;
  for (int k = 0; k < 400; ++k) {
    x.push_back(1e-8 * k);
    y.push_back(100.0 + slope * x.back() + noise(rng));
  }
  const LineFit f = fit_line(x, y);
  // The standard error is sigma / sqrt(Sxx); the estimate is its own check of that formula.
  double mx = 0, sxx = 0;
  for (double v : x) mx += v / x.size();
  for (double v : x) sxx += (v - mx) * (v - mx);
  EXPECT_NEAR(f.slope_stderr, sigma / std::sqrt(sxx), 0.1 * sigma / std::sqrt(sxx));
  EXPECT_NEAR(f.slope, slope, 4.0 * f.slope_stderr);
  EXPECT_NEAR(f.rms_residual, sigma, 0.1 * sigma);
  EXPECT_GT(f.slope_stderr, 0.0);
}

TEST(LineFit, RefusesWhatCannotBeFitted) {
  EXPECT_THROW(fit_line({1.0}, {2.0}), Error);
  EXPECT_THROW(fit_line({1.0, 1.0, 1.0}, {1.0, 2.0, 3.0}), Error);
  EXPECT_THROW(fit_line({1.0, 2.0}, {1.0}), Error);
}

// A triangular strain cycle 0 -> +g -> -g -> 0 of n samples per quarter, with stress that
// loads with modulus g_load (softer: contacts slip on loading) and unloads with g_unload.
struct Loop {
  std::vector<double> strain, stress;
};
Loop hysteretic_loop(double amplitude, double g_load, double g_unload, double noise_sigma, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  Loop l;
  const double peak_stress = g_load * amplitude;
  for (int k = 0; k <= n; ++k) {  // loading
    const double e = amplitude * k / n;
    l.strain.push_back(e);
    l.stress.push_back(g_load * e + noise(rng));
  }
  for (int k = 1; k <= 2 * n; ++k) {  // unloading from the peak to -amplitude
    const double e = amplitude * (1.0 - static_cast<double>(k) / n);
    l.strain.push_back(e);
    l.stress.push_back(peak_stress + g_unload * (e - amplitude) + noise(rng));
  }
  for (int k = 1; k <= n; ++k) {  // reloading to 0
    const double e = -amplitude * (1.0 - static_cast<double>(k) / n);
    l.strain.push_back(e);
    l.stress.push_back(l.stress[3 * n] + g_load * (e + amplitude) + noise(rng));
  }
  return l;
}

TEST(UnloadingFit, TakesTheUnloadingSlopeOfAHystereticLoop) {
  const double g = 8.6e-6, g_unload = 1.2e6, g_load = 0.6e6;
  const Loop l = hysteretic_loop(g, g_load, g_unload, 0.02, 100, 5);
  const UnloadingFit f = fit_initial_unloading(l.strain, l.stress, 0.25);
  EXPECT_EQ(f.begin, 100u) << "the branch starts at the peak";
  // A quarter of the 2g swing: from g down to g/2, 51 samples.
  EXPECT_EQ(f.end - f.begin, 51u);
  EXPECT_NEAR(f.peak_strain, g, 1e-18);
  EXPECT_NEAR(f.end_strain, 0.5 * g, 1e-18);
  EXPECT_NEAR(f.line.slope, g_unload, 4.0 * f.line.slope_stderr);
  EXPECT_LT(f.line.slope_stderr, 0.02 * g_unload) << "the test needs a fit precise enough to tell the branches apart";
  // A fit over the whole loop would blend the two moduli: the test can tell.
  const LineFit all = fit_line(l.strain, l.stress);
  EXPECT_GT(std::abs(all.slope - g_unload), 0.1 * g_unload);
}

TEST(UnloadingFit, RefusesALoopWithoutUnloading) {
  std::vector<double> e = {0, 1e-6, 2e-6, 3e-6}, s = {0, 1, 2, 3};
  EXPECT_THROW(fit_initial_unloading(e, s, 0.25), Error);
  const Loop l = hysteretic_loop(8.6e-6, 1e6, 1e6, 0.0, 2, 1);
  EXPECT_THROW(fit_initial_unloading(l.strain, l.stress, 0.25), Error) << "2 samples are not a fit";
  EXPECT_THROW(fit_initial_unloading(l.strain, l.stress, 0.0), Error);
}
