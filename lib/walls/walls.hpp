// Frictional plane walls, fixed or moving at a given velocity, touching particles through the
// same contact law as particle pairs.
#pragma once
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/history_store.hpp"
#include "core/particles.hpp"

namespace gouge {

struct PlaneWall {
  std::string name;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitY();  // unit, pointing into the region the particles occupy
  Vec3 velocity = Vec3::Zero();
  Vec3 force = Vec3::Zero();    // total force the particles exert on the wall (last pass)
};

// Candidate (wall, particle) contacts with their history, rebuilt with the pair list.
struct WallContacts {
  std::vector<int> wall;
  std::vector<Index> particle;
  // Each contact's history and whether it touched in the last force pass.
  HistoryStore<ContactHistory> history;
  std::vector<double> normal_force;
  // The last force pass's force on the sphere (zero when apart): the walls' totals are summed
  // from it in contact order, whichever thread evaluated the contact.
  std::vector<Vec3> force_on_particle;

  std::size_t size() const { return wall.size(); }
  // Particles closer than radius + skin to a wall become candidates; history carries over.
  void build(const std::vector<PlaneWall>& walls, const Particles& p, double skin);
  // After the particles were re-sorted (old row i now at new_of_old[i]); build() must follow,
  // which lists the contacts in the new row order and carries their history by (wall, row).
  void renumber(const std::vector<Index>& new_of_old) {
    for (Index& i : particle) i = new_of_old[i];
  }
};

}  // namespace gouge
