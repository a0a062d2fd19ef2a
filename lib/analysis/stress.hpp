// Mean stress tensor of a set of particles from their contact forces (the particle virial:
// sigma = 1/V sum_p sum_c (x_c - x_p) (x) f_c, Bagi, Mech. Mater. 22 (1996) 165), with V the
// volume the particles fill. Compression is negative, as in continuum mechanics.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "engine/simulation.hpp"

namespace gouge {

using Mat3 = Eigen::Matrix3d;

// Sum over the members' contacts of branch (x) force; divide by a volume to get stress.
Mat3 contact_moment(const Simulation& sim, const std::vector<std::uint8_t>& is_member);

inline double pressure(const Mat3& stress) { return -stress.trace() / 3.0; }

}  // namespace gouge
