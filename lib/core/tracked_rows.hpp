// The storage rows of a fixed set of particles, for code outside the engine that acts on the
// same particles from step to step (a driven row, the gouge, a probe's face rows).
#pragma once
#include <cstdint>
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

  // The rows in p's current storage, ascending: sums over the set add in storage order, as
  // sums over the whole storage do.
  const std::vector<Index>& rows(const Particles& p) const;
  // The ids, ascending: an order that no storage order changes, for data kept per member.
  const std::vector<ParticleId>& ids() const { return ids_; }
  // slots()[k]: where in ids() the particle at rows(p)[k] is, for the rows() last returned.
  const std::vector<std::uint32_t>& slots() const { return slot_; }
  // The rows in the order of ids(): for a constant of the run summed over the set, which must
  // not depend on where a run resumed from a checkpoint finds its particles stored.
  std::vector<Index> rows_in_id_order(const Particles& p) const;
  std::size_t size() const { return ids_.size(); }

 private:
  void look_up(const Particles& p) const;
  std::vector<ParticleId> ids_;
  // Where the ids were last seen: a cache, filled by the const lookups.
  mutable std::vector<Index> rows_;
  mutable std::vector<std::uint32_t> slot_;
};

}  // namespace gouge
