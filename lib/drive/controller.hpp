// A controller sets prescribed motion (kinematic velocities, walls) before each step and
// saves its own state in the checkpoint; the shear drive and the boundary vibration are ones.
#pragma once
#include "core/tracked_rows.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"

namespace gouge {

struct Controller : CheckpointPart {
  // Called before every step with the forces of the current positions available.
  virtual void before_step(Simulation& sim) = 0;
};

// Storage indices of the particles of a named group; throws if the group is absent or empty.
// Rows change when the engine re-sorts its storage: what acts on them from step to step keeps
// them as TrackedRows (group_rows).
std::vector<Index> group_members(const Particles& p, const std::string& group);
inline TrackedRows group_rows(const Particles& p, const std::string& group) {
  return TrackedRows(p, group_members(p, group));
}

}  // namespace gouge
