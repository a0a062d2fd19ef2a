// Incremental tangential spring with a Coulomb cap (static and dynamic friction).
#pragma once
#include <algorithm>
#include <cmath>

#include "contact/geometry.hpp"
#include "contact/history.hpp"
#include "contact/normal.hpp"
#include "core/small_angle.hpp"

namespace gouge {

// Shear stiffness of the linear law: constant, or a modulus scaled like LinearNormal.
struct LinearShear {
  double kt = 1e6;
  bool scale_by_radius = true;
  double operator()(const ContactGeometry& g, const NormalResponse&) const {
    return scale_by_radius ? kt * (g.radius_i + g.radius_j) * 0.25 : kt;
  }
  double bound(double r_i, double r_j, double) const {
    return scale_by_radius ? kt * (r_i + r_j) * 0.25 : kt;
  }
};

// Mindlin's no-slip shear stiffness kt = 8 G* sqrt(R* d), 1/G* = 2 (2 - nu) / G for one
// material (Johnson 1985, eq. 7.29 with Mindlin 1949).
struct MindlinShear {
  double effective_shear_modulus = 1e6;  // G*
  // The normal part has taken sqrt(R* d) already (HertzNormal::evaluate).
  double operator()(const ContactGeometry&, const NormalResponse& nr) const {
    return 8.0 * effective_shear_modulus * nr.contact_radius;
  }
  double bound(double r_i, double r_j, double max_overlap) const {
    return 8.0 * effective_shear_modulus * std::sqrt(r_i * r_j / (r_i + r_j) * max_overlap);
  }
};

// Per-contact state of the incremental tangential spring (TangentialSpring's History).
struct TangentialHistory {
  Vec3 spring = Vec3::Zero();  // accumulated tangential displacement of j relative to i
  std::uint8_t sliding = 0;    // 1 while the Coulomb cap is active

  // Checkpoint datasets spring (length, 3 columns) and sliding (flag), as since version 1.
  template <class H, class Visit>
  static void for_each_field(H& h, Visit&& visit) {
    visit(HistoryField{"spring", HistoryField::Quantity::length}, h.spring);
    visit(HistoryField{"sliding", HistoryField::Quantity::none}, h.sliding);
  }
  // The spring is the displacement of j relative to i: from the other end it is negated.
  TangentialHistory seen_from_other_end() const { return {-spring, sliding}; }
  // The test the pair list and the wall contacts have always made (a spring so short that its
  // square underflows counts as none).
  bool at_rest() const { return spring.squaredNorm() == 0.0 && !sliding; }
};

// Without damping_ratio the spring alone carries the tangential force, undamped: a resting
// contact loaded at once overshoots to twice its load and rings at sqrt(k_t / m) until friction
// or background damping takes the energy. damping_ratio zeta_t adds a dashpot beside it,
// c_t = 2 zeta_t sqrt(k_t m*) with m* the pair's reduced mass (the sliding mode; a rolling
// sphere's tangential mode is lighter), as LAMMPS' and LIGGGHTS' linear tangential models do.
template <class ShearStiffness>
struct TangentialSpring {
  ShearStiffness stiffness;
  double mu_static = 0.5;
  double mu_dynamic = 0.5;
  double damping_ratio = 0.0;
  using History = TangentialHistory;

  struct Response {
    Vec3 force_on_i;
  };

  // normal_force is the (non-negative) normal force that sets the Coulomb limit; nr is the
  // normal part's response, which a shear stiffness may reuse.
  [[gnu::always_inline]] Response evaluate(const ContactGeometry& g, const NormalResponse& nr, double normal_force,
                                           History& h) const {
    const Vec3& n = g.normal;
    Vec3 s = h.spring;
    // Keep the spring in the current tangent plane as the contact rotates: remove the normal
    // part, restore the length, then turn it with the pair about n. A rigid rotation of the
    // pair therefore rotates the spring without changing its length (frame indifference).
    const double len2 = s.squaredNorm();
    if (len2 > 0.0) {
      const double along = n.dot(s);
      s -= n * along;
      // Restore the length: factor sqrt(len2 / proj2) = (1 - x)^(-1/2), x = along^2 / len2.
      // The contact turns little per step, so x is tiny and the series (exact to round-off
      // for x < 1e-4: the next term is 5/16 x^3) avoids a square root and a division.
      const double x = along * along / len2;
      if (x < 1e-4) {
        s *= 1.0 + x * (0.5 + 0.375 * x);
      } else {
        const double proj2 = s.squaredNorm();
        if (proj2 > 0.0) s *= std::sqrt(len2 / proj2);
      }
      if (g.twist_angle != 0.0) {
        double sn, c;
        sin_cos(g.twist_angle, sn, c);
        s = s * c + n.cross(s) * sn;
      }
    }
    s += g.tangential_velocity * g.dt;

    const double kt = stiffness(g, nr);
    Vec3 f = kt * s;  // pulls i along with the tangential displacement of j
    // The dashpot drags i along with j's tangential motion, like the spring.
    Vec3 dashpot = Vec3::Zero();
    if (damping_ratio > 0.0) {
      dashpot = 2.0 * damping_ratio * std::sqrt(kt / g.inverse_mass_sum) * g.tangential_velocity;
      f += dashpot;
    }
    const double limit = (h.sliding ? mu_dynamic : mu_static) * normal_force;
    const double f2 = f.squaredNorm();
    if (f2 > limit * limit) {
      const double fmag = std::sqrt(f2);
      f *= (mu_dynamic * normal_force) / fmag;
      // The spring takes what the cap leaves beside the dashpot, so that sticking again
      // continues from a force no larger than the cap.
      s = (kt > 0.0) ? Vec3((f - dashpot) / kt) : Vec3::Zero();
      h.sliding = 1;
    } else {
      h.sliding = 0;
    }
    h.spring = s;
    return {f};
  }
};

}  // namespace gouge
