// The physics configuration of a simulation: contact law, time step, neighbour search,
// damping, body force and run-time guards. It travels with the state in every checkpoint.
#pragma once
#include <string>

#include "config/schema.hpp"
#include "core/types.hpp"

namespace gouge {

struct ContactSettings {
  std::string model = "linear";  // linear | hertz
  // linear law: normal and shear stiffness; moduli if scale_by_radius (k = value * rbar / 2)
  double kn = 3e7, kt = 3e7;
  bool scale_by_radius = true;
  // hertz law: material of all spheres and walls
  double youngs_modulus = 1e8, poisson_ratio = 0.25;
  double mu_static = 0.5, mu_dynamic = 0.5;
  double restitution = 1.0;  // normal restitution; 1 switches damping off
  // How a step applies the normal dashpot: "velocity" (c times the closing speed) or "overlap"
  // (its impulse from the overlaps around the step: accurate for impacts, biased in packings).
  std::string damping_scheme = "velocity";
  double tangential_damping = 0.0;  // damping ratio of the tangential spring (0: none)
};

struct TimeSettings {
  double dt = 0.0;             // 0: dt = dt_fraction * critical step
  double dt_fraction = 0.1;
  double safety_fraction = 0.5;  // a dt above this fraction of the critical step is refused
  bool allow_unstable = false;   // explicit override of that refusal
};

struct NeighborSettings {
  double skin = 0.1;  // Verlet skin (length); rebuild when a particle moved skin/2
  bool sort = true;   // store particles in cell order when a run starts at step 0
  // And again at every step that is a multiple of this (0: never again): a run that mixes its
  // particles would leave partners far apart in memory (a random order costs 0.8x). A sort and
  // the list build it forces cost ~1 ms per 1000 spheres (docs/performance.md).
  long sort_every = 10000;
};

struct DampingSettings {
  double viscous = 0.0;     // background damping rate nu: F = -nu m v, T = -nu I w
  std::string groups = "";  // comma-separated groups it acts on; empty = all moving particles
};

struct GuardSettings {
  double max_overlap = 0.1;  // largest overlap allowed, as a fraction of the smaller radius
};

struct SimConfig {
  ContactSettings contact;
  TimeSettings time;
  NeighborSettings neighbor;
  DampingSettings damping;
  Vec3 gravity = Vec3::Zero();
  GuardSettings guard;
  long threads = 1;
  // Contact kernel: auto (the widest this build and CPU have), avx512, avx2 or scalar (the
  // contact law's own code, the reference). All give the same bits.
  std::string kernel = "auto";
  // Leave spin and orientation alone where nothing can turn a sphere (same numbers, less work);
  // false integrates them everywhere, for measuring what the skip saves.
  bool skip_idle_rotations = true;
  // Whose orientation is integrated: "all" (every sphere that turns) or "bonded" (only spheres
  // with bonds, whose forces read it; the others keep the orientation they came with). For
  // unbonded spheres the orientation is output only: nothing in the physics reads it.
  std::string orientations = "all";
  // The force pass tests the Verlet pairs whose surfaces are closer than this fraction of the
  // skin (and those in contact) every step, the others only when that list is refreshed, when
  // a sphere may have moved half of it (1: every Verlet pair every step). Same results.
  double inner_skin = 0.25;
  // A Verlet list gets the inner level only if the last one's refreshes came at least this
  // many steps apart on average: a refresh costs about one step, the shorter list saves 5 to
  // 7 % of a step.
  long inner_min_steps = 20;

  // Registers every key ("contact.kn", ...) bound to this object's fields.
  void register_keys(ConfigSchema& schema);
};

}  // namespace gouge
