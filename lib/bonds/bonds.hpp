// Unbreakable elastic bonds (normal and shear springs) between block particles, in a fixed
// list that needs no neighbour search.
#pragma once
#include <vector>

#include "core/box.hpp"
#include "core/lanes.hpp"
#include "core/particles.hpp"

namespace gouge {

struct BondTable {
  std::vector<Index> i, j;            // storage indices
  std::vector<Vec3> rest;             // x_j - x_i at creation, in the particles' body frames
  std::vector<double> kn, ks;

  std::size_t size() const { return i.size(); }
  void add(Index a, Index b, const Vec3& rest_vector, double normal_stiffness, double shear_stiffness);

  // Sorted partner rows per particle, for excluding bonded pairs from contact search.
  void index_partners(std::size_t particle_count);
  bool bonded(Index a, Index b) const;
  bool has_bonds(Index a) const { return partner_start_[a + 1] > partner_start_[a]; }

  // Adds bond forces and torques to p.force / p.torque.
  // The rest vector is carried by each particle's orientation (half the shear spring each),
  // so a rigidly rotating pair stores no energy; forces and torques derive from one energy,
  // conserving energy and angular momentum (details in bonds.cpp).
  // select_active must have been called for the current particle order.
  // On one thread; in SIMD lanes if path says so (the same bits).
  void accumulate(Particles& p, const Box& box, SimdPath path = SimdPath::scalar) const;
  // The same on a team: each member computes its share of the bonds' loads into buffers
  // (compute_loads), and after a barrier the rows' owners add them (add_loads, rows [a, b)),
  // each particle over its bonds in ascending order, the order of accumulate's additions.
  void compute_loads(const Particles& p, const Box& box, int member, int team, SimdPath path = SimdPath::scalar) const;
  void add_loads(Particles& p, Index a, Index b) const;
  // The same energy without touching forces (all bonds, for diagnostics).
  double energy(const Particles& p, const Box& box) const;

  // Skips bonds whose ends are both kinematic: their forces move nothing, and they cancel in
  // any sum over a rigidly moved group. Call again when flags change.
  void select_active(const Particles& p);

  // After a permutation of particle storage: old index k now lives at new_of_old[k].
  void remap(const std::vector<Index>& new_of_old);

 private:
  // What bond k exerts at the current positions and orientations (on b: minus the force).
  struct Load {
    Vec3 force_on_a, torque_on_a, torque_on_b;
  };
  Load load(std::size_t k, const Particles& p, const Box& box) const;
  void add_load(Particles& p, std::size_t k, const Load& l) const;
  template <class Lanes, class Use>
  void loads_in_lanes(const Particles& p, const Box& box, std::size_t begin, std::size_t end, const Use& use) const;

  std::vector<Index> partner_start_, partners_;
  std::vector<std::uint32_t> active_;
  // Copies in active order for the lanes: the ends, and per bond one 64-byte record.
  struct ActiveBond {
    double rest_x, rest_y, rest_z, rest_length, kn, ks, unused0, unused1;
  };
  std::vector<Index> active_a_, active_b_;
  std::vector<ActiveBond> active_bond_;
  std::vector<double> rest_length_;  // |rest|, as accumulate would compute it every step
  std::vector<Index> particle_bond_start_;
  std::vector<std::uint32_t> particle_bonds_;
  mutable std::vector<Vec3> force_buffer_, torque_buffer_;
};

}  // namespace gouge
