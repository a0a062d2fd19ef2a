// The one definition of a contact for everything outside the engine that counts or weighs
// contacts (coordination number of the series, the network export, per-frame contact
// statistics, the contact virial, overlap statistics): a pair from the engine's candidate
// list whose spheres overlap at the current positions (the force pass's own test, |d| < r_i
// + r_j), with at least one sphere in the selection.
//
// gouge_contacts() below lists them from the engine's one contact walk
// (Simulation::for_each_touching); nothing in lib/analysis reads the pair list.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/simulation.hpp"

namespace gouge {

struct ContactSample {
  Index i, j;            // storage rows, in pair-list order
  Vec3 branch;           // x_j - x_i, minimum image
  double overlap;        // r_i + r_j - |branch| (> 0)
  bool sliding;          // the Coulomb cap was active in the last force pass (stored history)
  // With ContactDetail::forces only (zero otherwise): the contact law evaluated at the current
  // state without advancing the springs (Simulation::for_each_touching_load).
  Vec3 contact_point = Vec3::Zero();
  double fn = 0.0;                  // normal force, elastic plus damping; positive is repulsive
  Vec3 ft = Vec3::Zero();           // friction force on i (on j: its negative)
  Vec3 force_on_i() const { return -fn * branch.normalized() + ft; }
};

enum class ContactDetail {
  topology,  // who touches whom: cheap enough for every series sample
  forces,    // plus forces and contact points (one evaluation of the contact law per contact)
};

// 1 for the spheres of the named groups (every sphere when `groups` is empty); an unknown
// group is an Error naming the groups the state has.
std::vector<std::uint8_t> group_mask(const Particles& p, const std::vector<std::string>& groups);

// The contacts with at least one sphere where member[i] != 0, in pair-list order.
std::vector<ContactSample> gouge_contacts(const Simulation& sim, const std::vector<std::uint8_t>& member,
                                          ContactDetail detail);

}  // namespace gouge
