// How a pass's work is shared among the members of the engine's team: one share per member,
// moved towards the members that waited for the others. A split of the rows never changes a
// result (the passes are written so), only who waits: the cores of a VM need not be equally
// fast, and one ran a dense step's share up to 1.6x slower than the other.
#pragma once
#include <algorithm>
#include <vector>

namespace gouge {

class TeamSplit {
 public:
  // Half of the imbalance per adaptation: fast enough to follow a core that slows down, slow
  // enough that a step's jitter moves the boundaries little. No share falls below a quarter of
  // an even one, so that a member slowed for a while still holds work to be timed on.
  static constexpr double kGain = 0.5;
  // Waits are summed over this many timed steps before the shares move.
  static constexpr int kEvery = 8;

  // Even shares for `members` (nothing noted).
  void reset(int members) {
    share_.assign(members, 1.0 / members);
    waited_.assign(members, 0.0);
    busy_ = 0.0;
    steps_ = 0;
  }
  // Even shares for a team of `members` unless the split already has that many; a team of
  // one leaves the split alone (one block holds everything), so its shares outlast a hold there.
  void fit(int members) {
    if (members > 1 && members != this->members()) reset(members);
  }
  int members() const { return static_cast<int>(share_.size()); }
  const std::vector<double>& shares() const { return share_; }
  // The shares of the members before `member`: where its part of the work begins.
  double share_before(int member) const {
    double before = 0.0;
    for (int m = 0; m < member; ++m) before += share_[m];
    return before;
  }

  // One timed pass: how long each member waited at its end for the others (seconds), and how
  // long the pass took. Every kEvery passes the shares move; true then (split the work anew).
  bool note(const std::vector<double>& waited, double busy) {
    if (static_cast<int>(waited.size()) != members()) return false;
    for (int m = 0; m < members(); ++m) waited_[m] += waited[m];
    busy_ += busy;
    if (++steps_ < kEvery) return false;
    const bool moved = adapt();
    waited_.assign(members(), 0.0);
    busy_ = 0.0;
    steps_ = 0;
    return moved;
  }

 private:
  bool adapt() {
    const int n = members();
    if (n < 2 || !(busy_ > 0.0)) return false;
    double mean = 0.0;
    for (double w : waited_) mean += w / n;
    double total = 0.0;
    for (int m = 0; m < n; ++m) {
      share_[m] *= std::max(0.0, 1.0 + kGain * (waited_[m] - mean) / busy_);
      total += share_[m];
    }
    for (double& s : share_) s /= total;
    // The shares below the floor are raised to it and the others scaled down to make room,
    // again while that brings another below (at most once per member).
    const double floor = 0.25 / n;
    for (int round = 0; round < n; ++round) {
      double pinned = 0.0, rest = 0.0;
      bool below = false;
      for (double s : share_) {
        if (s <= floor) {
          pinned += floor;
          below = below || s < floor;
        } else {
          rest += s;
        }
      }
      if (!below) break;
      for (double& s : share_) s = s <= floor ? floor : s * ((1.0 - pinned) / rest);
    }
    return true;
  }

  std::vector<double> share_;   // per member, summing to 1
  std::vector<double> waited_;  // per member, since the last adaptation
  double busy_ = 0.0;
  int steps_ = 0;
};

}  // namespace gouge
