// Normal elastic parts of the contact laws; stateless, so they declare no history.
#pragma once
#include <cmath>
#include <limits>

#include "contact/geometry.hpp"
#include "contact/history.hpp"

namespace gouge {

struct NormalResponse {
  double force;              // elastic repulsion, >= 0
  double tangent_stiffness;  // d force / d overlap, used by damping and the time-step bound
  // sqrt(R* overlap), the Hertz contact radius, computed once for the Mindlin shear stiffness
  // too; NaN from laws that do not need it, so a shear part that does cannot pass unnoticed.
  double contact_radius;
};

// Linear spring. With scale_by_radius the configured value is a modulus E and the pair
// stiffness is k = E * rbar / 2 with rbar = (r_i + r_j) / 2, the scaling recorded for
// ESyS-Particle 2.3.5 in CALIBRATION-NOTES.md (k ~ 5e6..7.5e6 for E = 3e7, r = 0.35..0.5).
struct LinearNormal {
  double kn = 1e6;
  bool scale_by_radius = true;
  using History = NoHistory;

  double stiffness(double r_i, double r_j) const {
    return scale_by_radius ? kn * (r_i + r_j) * 0.25 : kn;
  }
  NormalResponse evaluate(const ContactGeometry& g) const {
    const double k = stiffness(g.radius_i, g.radius_j);
    return {k * g.overlap, k, std::numeric_limits<double>::quiet_NaN()};
  }
  // Elastic energy, on demand only (the force pass does not need it).
  double energy(const ContactGeometry& g) const {
    return 0.5 * stiffness(g.radius_i, g.radius_j) * g.overlap * g.overlap;
  }
  double stiffness_bound(double r_i, double r_j, double /*max_overlap*/) const {
    return stiffness(r_i, r_j);
  }
};

// Hertz: F = 4/3 E* sqrt(R*) d^(3/2) with 1/E* = 2 (1 - nu^2) / E for two spheres of one
// material (Johnson, Contact Mechanics, 1985, eq. 4.22); the wall is taken as the same material.
struct HertzNormal {
  double effective_modulus = 1e6;  // E*
  using History = NoHistory;

  NormalResponse evaluate(const ContactGeometry& g) const {
    const double root = std::sqrt(g.effective_radius * g.overlap);
    const double force = 4.0 / 3.0 * effective_modulus * root * g.overlap;
    return {force, 2.0 * effective_modulus * root, root};
  }
  double energy(const ContactGeometry& g) const { return 0.4 * evaluate(g).force * g.overlap; }
  double stiffness_bound(double r_i, double r_j, double max_overlap) const {
    const double reff = r_i * r_j / (r_i + r_j);
    return 2.0 * effective_modulus * std::sqrt(reff * max_overlap);
  }
};

}  // namespace gouge
