// What a contact law needs to know about one touching pair (particle-particle or particle-wall).
#pragma once
#include "core/types.hpp"

namespace gouge {

struct ContactGeometry {
  Vec3 normal;              // unit vector from i toward j (toward the wall for a wall contact)
  double overlap;           // r_i + r_j - distance, > 0 while touching
  double radius_i, radius_j;   // for a wall contact radius_j = radius_i (same-material image)
  double effective_radius;     // R* = r_i r_j / (r_i + r_j); r_i for a wall
  double inverse_mass_sum;     // 1/m* = 1/m_i + 1/m_j; 1/m_i for a wall or a kinematic partner
  double normal_velocity;      // (v_j - v_i) . n at the contact point; negative while approaching
  // The same at the step's own time: the half-step velocities plus half a step of last step's
  // force, the dashpot's velocity (RestitutionDamping). Equal to normal_velocity where no
  // prediction is made (analysis of a state, undamped laws).
  double step_normal_velocity;
  Vec3 tangential_velocity;    // tangential part of that relative velocity
  double twist_angle;          // rotation of the contact frame about n during this step (rad)
  double dt;
};

// The geometry of a sphere pair with the distances from the centres to the contact point.
struct PairContact {
  ContactGeometry g;
  double arm_i, arm_j;
};

// Force on i (the force on j is its negative) and what analysis needs about the contact.
struct ContactForce {
  Vec3 force_on_i;
  double normal_force;  // elastic plus damping, along -n on i; positive is repulsive
  // The tangential part of force_on_i on its own: torques come from it alone, so that a
  // frictionless contact exerts exactly none (n x (fn n) is not exactly zero in floating point).
  Vec3 tangential_force;
};

}  // namespace gouge
