// Normal viscous damping set from a coefficient of restitution; stateless.
#pragma once
#include <cmath>

namespace gouge {

// c = factor * beta * sqrt(k m*), beta = -ln e / sqrt(pi^2 + ln^2 e).
// factor 2 gives the exact restitution e of a linear spring-dashpot (damping ratio beta);
// factor 2 sqrt(5/6) with k = 2 E* sqrt(R* d) is the Hertzian form of Tsuji et al.,
// Powder Technol. 71 (1992) 239, as used by LIGGGHTS' hertz model.
struct RestitutionDamping {
  double beta = 0.0;
  double factor = 2.0;
  struct History {};

  static double beta_from_restitution(double e) {
    if (e >= 1.0) return 0.0;
    const double l = std::log(e);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  // inverse_mass_sum = 1/m_i + 1/m_j = 1/m*
  double coefficient(double tangent_stiffness, double inverse_mass_sum) const {
    if (beta == 0.0) return 0.0;
    return factor * beta * std::sqrt(tangent_stiffness / inverse_mass_sum);
  }
};

}  // namespace gouge
