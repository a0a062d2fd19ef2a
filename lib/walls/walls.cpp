#include "walls/walls.hpp"

#include <map>

namespace gouge {

void WallContacts::build(const std::vector<PlaneWall>& walls, const Particles& p, double skin) {
  // The contacts that carry a history (the touching flag among it: the step after a contact
  // ends still applies a dashpot share, StepDashpot, whether or not the list was rebuilt).
  std::map<std::pair<int, Index>, std::size_t> old;
  for (std::size_t k = 0; k < size(); ++k)
    if (history.carries(k)) old[{wall[k], particle[k]}] = k;
  std::vector<int> new_wall;
  std::vector<Index> new_particle;
  for (int w = 0; w < static_cast<int>(walls.size()); ++w) {
    for (Index i = 0; i < static_cast<Index>(p.size()); ++i) {
      if (p.flags[i] & (kBondOnly | kKinematic)) continue;
      const double gap = (p.position[i] - walls[w].point).dot(walls[w].normal) - p.radius[i];
      if (gap >= skin) continue;
      new_wall.push_back(w);
      new_particle.push_back(i);
    }
  }
  history.begin_rebuild(new_wall.size());
  for (std::size_t q = 0; q < new_wall.size(); ++q) {
    auto it = old.find({new_wall[q], new_particle[q]});
    if (it == old.end())
      history.fresh(q);
    else
      history.carry(q, it->second);
  }
  history.end_rebuild();
  wall.swap(new_wall);
  particle.swap(new_particle);
  normal_force.assign(size(), 0.0);
  force_on_particle.assign(size(), Vec3::Zero());
}

}  // namespace gouge
