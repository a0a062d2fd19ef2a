#include "core/particles.hpp"

#include <algorithm>
#include <sstream>

#include "core/storage_order.hpp"

namespace gouge {

Index Particles::add(ParticleId pid, int group_index, double r, double m, const Vec3& x,
                     std::uint8_t particle_flags) {
  id.push_back(pid);
  group.push_back(group_index);
  flags.push_back(particle_flags);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(sphere_inertia(m, r));
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  orientation.push_back(Quat::Identity());
  image.push_back(Vec3i::Zero());
  return static_cast<Index>(id.size() - 1);
}

void Particles::resize(std::size_t n) {
  id.resize(n);
  group.resize(n);
  flags.resize(n);
  radius.resize(n);
  mass.resize(n);
  inertia.resize(n);
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  angular_velocity.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
  orientation.resize(n, Quat::Identity());
  image.resize(n, Vec3i::Zero());
}

void Particles::permute(const std::vector<Index>& order) {
  apply_order(id, order);
  apply_order(group, order);
  apply_order(flags, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(orientation, order);
  apply_order(image, order);
}

int Particles::group_index(const std::string& name) {
  const int found = find_group(name);
  if (found >= 0) return found;
  group_names.push_back(name);
  return static_cast<int>(group_names.size() - 1);
}

int Particles::find_group(const std::string& name) const {
  auto it = std::find(group_names.begin(), group_names.end(), name);
  return it == group_names.end() ? -1 : static_cast<int>(it - group_names.begin());
}

Particles::GroupList Particles::find_groups(const std::string& names) const {
  GroupList out;
  std::stringstream list(names);
  for (std::string name; std::getline(list, name, ',');) {
    if (name.empty()) continue;
    const int g = find_group(name);
    if (g >= 0) {
      out.groups.push_back(g);
    } else if (out.unknown.empty()) {
      out.unknown = name;
    }
  }
  return out;
}

}  // namespace gouge
