// The storage rows of a fixed set of particles, for code outside the engine that acts on the
// same particles from step to step (a driven row, the gouge, a probe's face rows).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "core/particles.hpp"

namespace gouge {

// The engine re-sorts its storage during a run (neighbor.sort_every), so a row kept from an
// earlier step may hold another particle by now: rows() checks every row's id (a load per
// member, cheap beside a step) and looks the particles up again where they moved.
class TrackedRows {
 public:
  TrackedRows() = default;
  TrackedRows(const Particles& p, const std::vector<Index>& rows);

  // The rows in p's current storage, ascending: a sum over the set adds in storage order, as
  // the engine's sums do, so two runs that store alike (a run and its restart) add alike.
  const std::vector<Index>& rows(const Particles& p) const;
  // The ids in the order of the rows given at construction: slots for data kept per member.
  const std::vector<ParticleId>& ids() const { return ids_; }
  // slots()[k]: where in ids() the particle at rows(p)[k] is, for the rows() last returned.
  const std::vector<std::uint32_t>& slots() const { return slot_; }
  std::size_t size() const { return ids_.size(); }

 private:
  void look_up(const Particles& p) const;
  std::vector<ParticleId> ids_;
  std::vector<std::pair<ParticleId, std::uint32_t>> slot_of_id_;  // sorted by id
  // Where the ids were last seen: a cache, filled by the const lookups.
  mutable std::vector<Index> rows_;
  mutable std::vector<std::uint32_t> slot_;
};

}  // namespace gouge
