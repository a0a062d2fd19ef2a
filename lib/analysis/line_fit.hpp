// Ordinary least-squares straight line y = a + b x, with the standard error of the slope:
// the shear modulus probe fits its unloading branch with it, tests fit energy drifts.
#pragma once
#include <vector>

namespace gouge {

struct LineFit {
  double intercept = 0, slope = 0;
  double rms_residual = 0;    // sqrt(sum r^2 / n)
  double slope_stderr = 0;    // sqrt(sum r^2 / (n - 2) / Sxx); 0 for n = 2
  long points = 0;
};

// x and y of equal length with at least two distinct x; anything else is an Error (a fit
// through fewer points would be a silent guess).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace gouge

namespace gouge {

// The initial unloading part of a stress-strain loop (the shear-modulus protocol of Ferdowsi
// et al., after Nguyen et al. 2011): the samples from the largest strain onward until the
// strain first falls by `fraction` of the swing from that peak to the lowest strain after it. Unloading is fitted rather than loading because a loaded contact network that
// yields anywhere shows it on loading, while the first part of unloading is elastic.
struct UnloadingFit {
  LineFit line;                 // stress = intercept + slope * strain; slope is the modulus
  std::size_t begin = 0, end = 0;  // sample range [begin, end) used
  double peak_strain = 0, end_strain = 0;
};
UnloadingFit fit_initial_unloading(const std::vector<double>& strain, const std::vector<double>& stress,
                                   double fraction);

}  // namespace gouge
