// sin and cos of the small angles a step turns things by, without a libm call: the series
// to fifth order is exact to round-off (error below a^6/720 < 1.4e-15 for |a| < 1e-2).
#pragma once
#include <cmath>

namespace gouge {

inline void sin_cos(double a, double& s, double& c) {
  if (std::abs(a) < 1e-2) {
    const double a2 = a * a;
    s = a * (1.0 - a2 / 6.0 * (1.0 - a2 / 20.0));
    c = 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0);
  } else {
    s = std::sin(a);
    c = std::cos(a);
  }
}

}  // namespace gouge
