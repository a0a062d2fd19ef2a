// Candidate contact pairs (i < j) on two levels: the Verlet list (surfaces closer than the
// skin, from the cell grid; rebuilt only when some particle may have moved half the skin since)
// and the active list drawn from it (closer than the inner skin, or carrying a history),
// which the force pass walks every step, with the law's per-contact history in a store keyed
// by active pair (contact/history_store.hpp). The active list is refreshed from the Verlet
// list when some particle may have moved half the inner skin: a pair left out cannot touch
// before then, so the touching pairs, and their order, are those of the Verlet list.
#pragma once
#include <functional>
#include <limits>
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

  // inner_skin >= skin (the default): every Verlet pair is active, and refresh() is not needed.
  void build(const Particles& p, const Box& box, double skin, const ExcludeFn& excluded, int threads = 1,
             const TeamRun& on_team = {}, double inner_skin = std::numeric_limits<double>::infinity());
  // The active list again from the Verlet list, at the current positions (history carried),
  // with this inner skin from now on. Only after build() (not after renumber()).
  void refresh(const Particles& p, const Box& box, double inner_skin, int threads = 1, const TeamRun& on_team = {});
  // Whether the active list is a part of the Verlet list (refresh() has work to do).
  bool has_inner_level() const { return inner_skin_ < skin_; }
  double inner_skin() const { return inner_skin_; }
  // How far a particle was, at most, at the last refresh() from where it was at build() (0
  // after a build): the caller rebuilds when this plus the largest displacement since that
  // refresh (plus wall travel) exceeds half the skin.
  double verlet_drift() const { return verlet_drift_; }

  // After the particles were re-sorted (old row i now at new_of_old[i]): the pairs that carry a
  // history (touching, or with a spring or sliding flag), under their new rows with i < j and
  // partners ascending, so that the next build() carries their history as after any move. Only
  // the next build() may follow: the other arrays are left for it to make.
  void renumber(const std::vector<Index>& new_of_old);

  // Positions at the last build or refresh of the active list: the caller refreshes it when the
  // largest displacement since exceeds half the inner skin, and rebuilds everything as
  // verlet_drift() says, the only ways a pair can come into contact unseen.
  const std::vector<Vec3>& reference_positions() const { return position_at_build_; }

  std::size_t pair_count() const { return partner.size(); }  // active pairs
  Index first(Index i) const { return start[i]; }
  Index last(Index i) const { return start[i + 1]; }

  // Per active pair, index-aligned: CSR rows by i, partners ascending within a row.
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

 private:
  // A TeamRun that calls pass(member, team) for every member: at once on the team, else in turn.
  static TeamRun shares(int team, const TeamRun& on_team);
  // The active list from the Verlet list: the pairs closer than the inner skin, or carrying a
  // history in the current active list (which is carried), in Verlet order.
  void activate(const Particles& p, const Box& box, int team, const TeamRun& each_member);

  double skin_ = 0.0, inner_skin_ = std::numeric_limits<double>::infinity();
  double verlet_drift_ = 0.0;
  std::vector<Index> verlet_start_, verlet_partner_;  // CSR, as start and partner
  std::vector<Vec3> position_at_verlet_build_;
  std::vector<Vec3> position_at_build_;
  // The next build's arrays (the last build's, swapped out) and the shares of its rows.
  std::vector<Index> spare_start_, spare_partner_;
  std::vector<Index> spare_row_;
  std::vector<std::vector<Index>> share_;
  CellGrid grid_;
};

}  // namespace gouge
