// Spheres stored as structure-of-arrays, with named groups and per-particle motion flags.
#pragma once
#include <string>
#include <vector>

#include "core/types.hpp"

namespace gouge {

// How a particle is allowed to move; combined as bits.
enum ParticleFlag : std::uint8_t {
  kKinematic = 1,        // velocity is prescribed (by a drive or as given); forces do not move it
  kFixedOrientation = 2, // spin stays as given (zero in practice); torques are ignored
  kBondOnly = 4,         // never enters the contact search (block interior); interacts by bonds
};

struct Particles {
  std::vector<ParticleId> id;
  std::vector<int> group;  // index into group_names
  std::vector<std::uint8_t> flags;
  std::vector<double> radius, mass, inertia;  // inertia = 2/5 m r^2 (solid sphere)
  std::vector<Vec3> position, velocity, angular_velocity, force, torque;
  std::vector<Quat> orientation;
  std::vector<Vec3i> image;  // periodic crossings: unwrapped x = x + image * L
  std::vector<std::string> group_names;

  std::size_t size() const { return id.size(); }

  // Appends one particle at rest with identity orientation; returns its storage index.
  Index add(ParticleId pid, int group_index, double r, double m, const Vec3& x,
            std::uint8_t particle_flags = 0);

  void resize(std::size_t n);

  // Reorders storage so that new index k holds the particle formerly at order[k].
  void permute(const std::vector<Index>& order);

  // Index of a named group, creating it if absent.
  int group_index(const std::string& name);
  // Index of a named group, or -1.
  int find_group(const std::string& name) const;
  // The groups of a comma-separated list of names (empty names skipped); `unknown` is the
  // first name no group has ("" when all exist).
  struct GroupList {
    std::vector<int> groups;
    std::string unknown;
  };
  GroupList find_groups(const std::string& names) const;

  bool is_kinematic(Index i) const { return flags[i] & kKinematic; }
  bool rotates(Index i) const { return !(flags[i] & (kFixedOrientation | kKinematic)); }
};

inline double sphere_mass(double density, double radius) {
  return density * 4.0 / 3.0 * 3.14159265358979323846 * radius * radius * radius;
}
inline double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

}  // namespace gouge
