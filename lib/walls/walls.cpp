#include "walls/walls.hpp"

#include <map>

namespace gouge {

void WallContacts::build(const std::vector<PlaneWall>& walls, const Particles& p, double skin) {
  // The touching flag carries over with the history: the step after a contact ends still
  // applies a dashpot share (StepDashpot), whether or not the list was rebuilt in between.
  std::map<std::pair<int, Index>, std::pair<TangentialHistory, std::uint8_t>> old;
  for (std::size_t k = 0; k < size(); ++k)
    if (touching[k] || history[k].spring.squaredNorm() > 0.0 || history[k].sliding)
      old[{wall[k], particle[k]}] = {history[k], touching[k]};
  wall.clear();
  particle.clear();
  history.clear();
  touching.clear();
  for (int w = 0; w < static_cast<int>(walls.size()); ++w) {
    for (Index i = 0; i < static_cast<Index>(p.size()); ++i) {
      if (p.flags[i] & (kBondOnly | kKinematic)) continue;
      const double gap = (p.position[i] - walls[w].point).dot(walls[w].normal) - p.radius[i];
      if (gap >= skin) continue;
      wall.push_back(w);
      particle.push_back(i);
      auto it = old.find({w, i});
      history.push_back(it == old.end() ? TangentialHistory{} : it->second.first);
      touching.push_back(it == old.end() ? 0 : it->second.second);
    }
  }
  normal_force.assign(size(), 0.0);
  force_on_particle.assign(size(), Vec3::Zero());
}

}  // namespace gouge
