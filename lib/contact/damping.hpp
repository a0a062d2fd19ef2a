// Normal viscous damping set from a coefficient of restitution; stateless.
#pragma once
#include <algorithm>
#include <cmath>

#include "contact/geometry.hpp"
#include "contact/history.hpp"
#include "contact/normal.hpp"

namespace gouge {

// The dashpot force c d' of one velocity-Verlet step (the default scheme), second order in dt.
//
// Velocity Verlet applies the force of step n over the window from half a step before to half
// a step after it. Three first-order errors of the plain force -c v_{n-1/2} are removed:
//  - Lag: the half-step velocity is half a step old. The velocity at the step is predicted as
//    v_{n-1/2} + dt/2 F_{n-1} / m from each sphere's whole force of the last step
//    (g.step_normal_velocity), plus half a step of this pair's own change of elastic force
//    (k times the overlap's rise over the step), which for an impact is most of what the
//    centred (v_{n-1/2} + v_{n+1/2}) / 2 adds. A contact at rest feels no damping.
//  - Touch: the spheres touch only for part of the window of the first step and part of the
//    window before it, whose step did not touch. With the overlap on a straight line between
//    steps (d_{n-1} = d_n + v dt, exact for the drift), the two windows hold the contact for
//    1/2 + d_n / (d_n - d_{n-1}) of a step, which the first step applies.
//  - Release: likewise the last step's window is in contact only until the overlap reaches 0,
//    and the window after it, whose step no longer touches, for the rest. The first step apart
//    (release()) knows the last overlap exactly, d_{n-1} = d_n + v dt, and applies the
//    difference, d_{n-1} / (d_{n-1} - d_n) - 1/2 of a step (negative when the last window was
//    over-counted): a dashpot force on spheres that no longer touch, central, no torque.
// The plain force errs by up to c |v| dt / 2 at each end, up to 5 % in the restitution at the
// default step; deep and resting contacts see only the predicted velocity.
struct StepDashpot {
  // The centred velocity for an overlap that rose by `rise` over the step (elastic force 0
  // while apart: rise = max(d_n, 0) - max(d_{n-1}, 0)).
  static double centred_velocity(const ContactGeometry& g, double stiffness, double rise) {
    return g.step_normal_velocity + 0.5 * g.dt * g.inverse_mass_sum * stiffness * rise;
  }
  static double force(const ContactGeometry& g, const NormalResponse& nr, double c) {
    const double d = g.overlap, before = d + g.normal_velocity * g.dt;
    const double v = centred_velocity(g, nr.tangent_stiffness, d - std::max(before, 0.0));
    if (before >= 0.0) return -c * v;
    return c * d / g.dt - 0.5 * c * v;  // touch: c (d_n - 0) exactly, then half a window
  }
  // g: the geometry of the first step apart (overlap <= 0), c as at the last overlap.
  static double release(const ContactGeometry& g, double c) {
    const double d = g.overlap, before = d + g.normal_velocity * g.dt;
    if (before <= 0.0) return 0.0;  // not in contact at the last step along the drift
    return -c * 0.5 * (before + d) / g.dt;
  }
};

// The dashpot impulse of one velocity-Verlet step, from the overlaps at the steps around it.
//
// Velocity Verlet applies the force evaluated at step n over the window from half a step
// before to half a step after it. A dashpot c d' delivers in that window c times the change of
// the overlap d across it, counted while the spheres touch. Positions move on straight lines
// between steps, so the overlap at a window boundary is the mean of the overlaps of the steps
// on either side. A step whose spheres do not touch applies nothing, so a boundary next to such
// a step carries 0; and as one of the two overlaps becomes small against the other, the
// boundary value is ramped to 0 (below a ratio of kRamp), so the impulse is continuous in the
// state: a step that barely touches takes almost nothing, its neighbour the rest. The impulses
// of a contact then sum to c (0 - 0) = 0, as the dashpot's do, whatever the phase of the first
// touch within a step, where the plain force c d'(t_n) errs by up to c |d'| dt / 2 at the first
// and at the last step (a restitution error of first order in dt, up to 5 % at the default
// step). In deep contact the force is c (d_{n+1} - d_{n-1}) / (2 dt), a central difference.
//
// The previous overlap is d_{n-1} = d_n - rate dt (rate = closing speed, the drift velocity of
// the last step); the next one is predicted from this pair's own force, elastic plus this
// damping, solved implicitly: exact for an isolated pair (impacts, dilute flows). In a packing
// the other forces on the two spheres are missing from the prediction, and the damping force
// errs by c dt F_other / (2 m*), first order: a loaded contact at rest, whose elastic force the
// neighbours balance, feels -c dt F / (2 m*), i.e. it is softened by beta omega_n dt (3.6 % at
// e = 0.3 and omega_n dt = 0.1). Hence it is an option (contact.damping_scheme = overlap), not
// the default; removing the bias needs the spheres' total acceleration, which the force pass
// does not have yet.
struct OverlapDashpot {
  static constexpr double kRamp = 0.1;

  // Overlap at the window boundary between two steps with overlaps a and b (<= 0: apart).
  static double boundary(double a, double b) {
    if (a <= 0.0 || b <= 0.0) return 0.0;
    const double ratio = std::min(a, b) / std::max(a, b);
    return 0.5 * (a + b) * std::min(1.0, ratio / kRamp);
  }

  // The next overlap y from y + a boundary(d, y) = rhs (rhs: the next overlap without the
  // boundary's own damping). The left side rises monotonically in y (for a < 2 / kRamp: a =
  // c dt / m* is at most 2 beta omega dt < 2 at any stable step), piecewise quadratic or linear.
  static double next_overlap(double d, double rhs, double a) {
    if (rhs <= 0.0) return rhs;  // apart at the next step: boundary 0
    const double q = kRamp;
    if (rhs <= q * d + 0.5 * a * (d + q * d)) {  // y <= q d: boundary (d + y) y / (2 q d)
      const double b = 1.0 + a / (2.0 * q);
      return 2.0 * rhs / (b + std::sqrt(b * b + 2.0 * a * rhs / (q * d)));
    }
    if (rhs < d / q + 0.5 * a * (d + d / q)) return (rhs - 0.5 * a * d) / (1.0 + 0.5 * a);  // (d + y) / 2
    // y >= d / q: boundary (d + y) d / (2 q y)
    const double p = rhs - a * d / (2.0 * q);
    return 0.5 * (p + std::sqrt(std::max(p * p - 2.0 * a * d * d / q, 0.0)));
  }

  // Damping part of the normal force (positive: repulsive) of a touching pair with dashpot c.
  static double force(const ContactGeometry& g, const NormalResponse& nr, double c) {
    const double dt = g.dt, d = g.overlap, rate = -g.normal_velocity, inv_m = g.inverse_mass_sum;
    const double behind = boundary(d - rate * dt, d);
    const double a = c * dt * inv_m;
    const double undamped_next = d + rate * dt - dt * dt * inv_m * nr.force;
    const double ahead = boundary(d, next_overlap(d, undamped_next + a * behind, a));
    return c * (ahead - behind) / dt;
  }
};

// c = factor * beta * sqrt(k m*), beta = -ln e / sqrt(pi^2 + ln^2 e).
// factor 2 gives the exact restitution e of a linear spring-dashpot (damping ratio beta);
// factor 2 sqrt(5/6) with k = 2 E* sqrt(R* d) is the Hertzian form of Tsuji et al.,
// Powder Technol. 71 (1992) 239, as used by LIGGGHTS' hertz model.
struct RestitutionDamping {
  double beta = 0.0;
  double factor = 2.0;
  // false (default): the force c times the closing speed at the step (first order at the start
  // and end of a contact); true: the dashpot impulse of each step from the overlaps (OverlapDashpot).
  bool by_overlap = false;
  using History = NoHistory;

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
  // The damping part of the normal force, positive when repulsive. Without a time step
  // (g.dt = 0: analysis of a state, no step taken) it is the instantaneous -c d'.
  double force(const ContactGeometry& g, const NormalResponse& nr) const {
    if (beta == 0.0) return 0.0;
    const double c = coefficient(nr.tangent_stiffness, g.inverse_mass_sum);
    if (g.dt == 0.0) return -c * g.normal_velocity;
    if (!by_overlap) return StepDashpot::force(g, nr, c);
    return OverlapDashpot::force(g, nr, c);
  }
  // The damping force (positive: repulsive) on a pair in the first step after its contact
  // ended (g.overlap <= 0), with nr the normal response at the last overlap; see StepDashpot.
  double release_force(const ContactGeometry& g, const NormalResponse& nr) const {
    if (beta == 0.0 || by_overlap || g.dt == 0.0) return 0.0;
    return StepDashpot::release(g, coefficient(nr.tangent_stiffness, g.inverse_mass_sum));
  }
  // Whether release_force() can be non-zero: the engine then keeps the velocities at the step
  // and evaluates pairs in the step after they separate.
  bool acts_on_release() const { return beta > 0.0 && !by_overlap; }
};

}  // namespace gouge
