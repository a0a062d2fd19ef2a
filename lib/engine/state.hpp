// Everything a checkpoint holds: the complete, restartable state of one simulation.
#pragma once
#include <cstdint>
#include <vector>

#include "bonds/bonds.hpp"
#include "config/sim_config.hpp"
#include "contact/contact_law.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "walls/walls.hpp"

namespace gouge {

// The law's history of one touching pair (ContactLaw::History), keyed by persistent ids, as
// seen from a (a spring: the displacement of b relative to a; either order is accepted on
// reading).
struct ContactRecord {
  ParticleId a, b;
  ContactHistory history;
};

struct WallContactRecord {
  int wall;
  ParticleId particle;
  ContactHistory history;
};

struct State {
  Particles particles;
  Box box;
  BondTable bonds;
  std::vector<PlaneWall> walls;
  SimConfig config;
  std::int64_t step = 0;
  double time = 0.0;
  // True when particles.force/torque hold the forces of the current positions (from the
  // previous step or a checkpoint); false for a scene that was never stepped.
  bool forces_valid = false;
  std::vector<ContactRecord> contacts;
  std::vector<WallContactRecord> wall_contacts;
};

}  // namespace gouge
