// Everything a checkpoint holds: the complete, restartable state of one simulation.
#pragma once
#include <cstdint>
#include <vector>

#include "bonds/bonds.hpp"
#include "config/sim_config.hpp"
#include "contact/geometry.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "walls/walls.hpp"

namespace gouge {

// Tangential history of one touching pair, keyed by persistent ids; the spring is the
// displacement of b relative to a (either order is accepted on reading).
struct ContactRecord {
  ParticleId a, b;
  TangentialHistory history;
};

struct WallContactRecord {
  int wall;
  ParticleId particle;
  TangentialHistory history;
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
