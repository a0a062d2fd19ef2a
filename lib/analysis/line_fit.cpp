#include "analysis/line_fit.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace gouge {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n != y.size()) throw Error("line fit: " + std::to_string(n) + " x values but " + std::to_string(y.size()) + " y values");
  if (n < 2) throw Error("line fit: needs at least 2 points, got " + std::to_string(n));
  // Centred sums (not sum x^2 - n mean^2): the strains the probe fits are ~1e-6 around a
  // non-zero mean, where the raw-moment form loses every significant digit.
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0)) throw Error("line fit: all x values are equal (no slope to fit)");
  LineFit f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double r2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = y[k] - (f.intercept + f.slope * x[k]);
    r2 += r * r;
  }
  f.points = static_cast<long>(n);
  f.rms_residual = std::sqrt(r2 / n);
  f.slope_stderr = n > 2 ? std::sqrt(r2 / (n - 2) / sxx) : 0.0;
  return f;
}

}  // namespace gouge

namespace gouge {

UnloadingFit fit_initial_unloading(const std::vector<double>& strain, const std::vector<double>& stress,
                                   double fraction) {
  if (strain.size() != stress.size()) throw Error("unloading fit: strain and stress differ in length");
  if (!(fraction > 0 && fraction <= 1)) throw Error("unloading fit: fraction must be in (0, 1]");
  if (strain.size() < 3) throw Error("unloading fit: fewer than 3 samples");
  std::size_t peak = 0;
  for (std::size_t k = 1; k < strain.size(); ++k)
    if (strain[k] > strain[peak]) peak = k;
  // The branch runs from the peak to the lowest strain after it. Near a turning point the
  // strain hardly changes, so noise can make it rise for a sample; the branch is therefore
  // not cut at the first rise but taken until the strain first falls below the stop.
  std::size_t bottom = peak;
  for (std::size_t k = peak + 1; k < strain.size(); ++k)
    if (strain[k] < strain[bottom]) bottom = k;
  const double swing = strain[peak] - strain[bottom];
  if (!(swing > 0)) throw Error("unloading fit: the strain never falls after its peak (no unloading branch)");
  const double stop = strain[peak] - fraction * swing;
  UnloadingFit out;
  out.begin = peak;
  out.end = peak;
  while (out.end <= bottom && strain[out.end] >= stop) ++out.end;
  std::vector<double> x(strain.begin() + out.begin, strain.begin() + out.end);
  std::vector<double> y(stress.begin() + out.begin, stress.begin() + out.end);
  if (x.size() < 3)
    throw Error("unloading fit: only " + std::to_string(x.size()) + " samples on the initial unloading branch");
  out.line = fit_line(x, y);
  out.peak_strain = strain[peak];
  out.end_strain = x.back();
  return out;
}

}  // namespace gouge
