// Verlet list of candidate contact pairs (i < j) with the law's per-contact history in a store
// keyed by pair (contact/history_store.hpp); rebuilt only when some particle moved more than
// half the skin.
#pragma once
#include <functional>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/history_store.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "neighbor/cell_grid.hpp"

namespace gouge {

class PairList {
 public:
  // Pairs whose surfaces are closer than skin enter the list, except excluded ones. The rows
  // are listed in `threads` shares; on_team(pass), if given, calls pass(member, threads) for
  // every member at once on a team of that many threads (excluded() is then called from all
  // of them), else the shares are listed one after the other. The list is the same for any
  // count.
  using ExcludeFn = std::function<bool(Index, Index)>;
  using TeamRun = std::function<void(const std::function<void(int member, int team)>& pass)>;

  void build(const Particles& p, const Box& box, double skin, const ExcludeFn& excluded, int threads = 1,
             const TeamRun& on_team = {});

  // After the particles were re-sorted (old row i now at new_of_old[i]): the pairs that carry a
  // history (touching, or with a spring or sliding flag), under their new rows with i < j and
  // partners ascending, so that the next build() carries their history as after any move. Only
  // the next build() may follow: the other arrays are left for it to make.
  void renumber(const std::vector<Index>& new_of_old);

  // Positions at the last build: the caller rebuilds when the largest displacement since
  // (plus wall travel) exceeds half the skin, the only way a pair can come into contact unseen.
  const std::vector<Vec3>& reference_positions() const { return position_at_build_; }

  std::size_t pair_count() const { return partner.size(); }
  Index first(Index i) const { return start[i]; }
  Index last(Index i) const { return start[i + 1]; }

  // Per-pair data, index-aligned: CSR rows by i, partners ascending within a row.
  std::vector<Index> start, partner;
  // The row of each pair (start[row[k]] <= k < start[row[k] + 1]), for passes that walk the
  // pairs without walking the rows.
  std::vector<Index> row;
  // Each pair's history and whether it touched in the last force pass (a contact that
  // separates forgets its history).
  HistoryStore<ContactHistory> history;
  // Results of the last force pass for pairs across a thread-block edge only (the others are
  // added straight into the particles).
  std::vector<Vec3> force_on_i, torque_on_i, torque_on_j;
  // Transposed rows: for particle j, the pairs (ascending) in which it is the partner.
  std::vector<Index> reverse_start, reverse_pair;


 private:
  std::vector<Vec3> position_at_build_;
  // The next build's arrays (the last build's, swapped out) and the shares of its rows.
  std::vector<Index> spare_start_, spare_partner_;
  std::vector<Index> spare_row_;
  std::vector<std::vector<Index>> share_;
  CellGrid grid_;
};

}  // namespace gouge
