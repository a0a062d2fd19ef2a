// The contact network (force chains) of a state: every contact (gouge_contacts.hpp) with a
// sphere in the chosen groups, with its normal and friction force from the engine's own law.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/contact_statistics.hpp"
#include "engine/simulation.hpp"
#include "engine/state.hpp"

namespace gouge {

struct NetworkContact {
  Index i, j;              // storage rows of the two spheres in the state
  ParticleId id_i, id_j;
  double fn, ft;           // normal force (elastic plus damping) and friction force magnitude
  Vec3 x_i;                // centre of sphere i
  Vec3 branch;             // x_j - x_i, minimum image: the short way across a periodic boundary
  Vec3 contact_point;      // where the force acts (middle of the overlap)
};

struct ContactNetwork {
  std::vector<NetworkContact> contacts;
  std::vector<std::string> groups;  // selection; empty = every contact
  std::int64_t step = 0;
  double time = 0.0;
  double mean_fn = 0.0;             // over the listed contacts (0 when there are none)

  // Strong: at or above the mean normal force (strong_contact, contact_statistics.hpp).
  bool strong(std::size_t k) const { return strong_contact(contacts[k].fn, mean_fn); }
  std::size_t strong_count() const;
  double strong_fraction() const;
};

// Groups as a comma-separated list ("gouge", "gouge,driver"); "" gives an empty list.
std::vector<std::string> split_groups(const std::string& list);

// From a simulation at its current state; the simulation is not changed.
// A contact is listed when either sphere belongs to one of the groups (all when empty); an
// unknown group name is an error.
ContactNetwork contact_network(const Simulation& sim, const std::vector<std::string>& groups);

// The same from contacts already listed by gouge_contacts(sim, ..., ContactDetail::forces).
ContactNetwork contact_network(const Simulation& sim, const std::vector<std::string>& groups,
                               const std::vector<ContactSample>& contacts);

// A simulation of a state (a checkpoint) with its configuration that keeps the storage order
// (no spatial sort), so that rows are those of the file; for analysis.
Simulation simulation_in_file_order(State state);

// From a state (a checkpoint): builds a simulation of a copy with the state's configuration,
// keeping the storage order (no spatial sort), so i and j are rows of the file it came from.
ContactNetwork contact_network(const State& state, const std::vector<std::string>& groups);

}  // namespace gouge
