// How many of a simulation's threads run its steps: all of them, unless the machine's load
// makes the team slower than one thread. A team meets several times per step; when the cores
// are shared with other jobs, a member that the scheduler has taken off its core keeps the
// others waiting for a time slice (milliseconds, where a step takes one), and 2 threads ran up
// to 10x slower than 1. The results do not depend on the number of row blocks nor on the team
// that runs them (Simulation's pair pass), so the choice changes the speed only, never a bit
// of the result; a step on one thread also runs one block, without cross-block buffers.
#pragma once
#include <algorithm>
#include <limits>
#include <vector>

namespace gouge {

class TeamChooser {
 public:
  explicit TeamChooser(int threads = 1) : threads_(threads) {}

  // The team for the next step.
  int size() const { return phase_ == Phase::probe_one ? 1 : phase_ == Phase::probe_full ? threads_ : chosen_; }

  // The wall time of the step just run on size() threads. Steps are timed in windows, and a
  // window is judged by its median step: a single slow step (the VM taking a core away for a
  // few milliseconds, a list build) does not decide it, a load that slows most steps does.
  // The team and one thread are compared on windows next to each other in time: a VM whose
  // speed flips for a while slows both, so the single thread's median from before a slow spell
  // must not judge a team window inside it. The sequence is a window on the full team, one on
  // a single thread, then the faster of the two for hold_ windows; a hold on one thread keeps
  // its median fresh, and ends in a team window judged against it at once.
  // A window on the full team ends early once more than half of its steps were slower than
  // the single thread's median (its median can no longer win), or once it has taken twice
  // what a single-thread window of its length would (a heavy load: each team step can cost
  // ten); a hold on the team that ends so goes to a single-thread window. One thread takes over
  // from the team only after winning twice in a row (its window, then a short team window
  // right after): a spell that slowed the team's window and ended before the single thread's
  // does not hand it the steps. The hold doubles (up to kMaxHold) while the same team keeps
  // winning, so a quiet machine loses little to the probes. The first two windows are short
  // (kFirstWindow), so that a short run on a loaded machine does not pay a long team window;
  // the first is the full team's, so a run of a few steps (a test) runs on all threads.
  void record(double seconds) {
    if (threads_ <= 1) return;
    window_seconds_ += seconds;
    times_.push_back(seconds);
    const bool on_team = size() == threads_;
    if (on_team && seconds > one_median_) ++slower_;
    const bool team_lost = on_team && (2 * slower_ > window_ || window_seconds_ > 2.0 * one_median_ * window_);
    if (static_cast<int>(times_.size()) < window_ && !team_lost) return;
    (on_team ? full_median_ : one_median_) = median_of(times_);
    times_.clear();
    window_seconds_ = 0.0;
    slower_ = 0;
    switch (phase_) {
      case Phase::probe_full:
        if (one_fresh_)
          hold(faster());
        else
          phase_ = Phase::probe_one;
        break;
      case Phase::probe_one:
        if (faster() == 1 && chosen_ == threads_) {
          // The team once more, right after, in a short window (a loaded team's steps are
          // dear): the second win decides.
          phase_ = Phase::probe_full;
          window_ = kFirstWindow;
        } else {
          hold(faster());
        }
        break;
      case Phase::hold:
        if (team_lost)
          phase_ = Phase::probe_one;
        else if (--held_ == 0)
          phase_ = on_team ? Phase::probe_one : Phase::probe_full;  // the probe's other side
        break;
    }
    one_fresh_ = !on_team;
  }

 private:
  enum class Phase { probe_full, probe_one, hold };
  // The team of the last two windows' medians (ties to the full team).
  int faster() const { return one_median_ < full_median_ ? 1 : threads_; }
  static double median_of(std::vector<double>& t) {
    const std::size_t mid = t.size() / 2;
    std::nth_element(t.begin(), t.begin() + mid, t.end());
    return t[mid];
  }
  void hold(int winner) {
    window_ = kWindow;
    hold_ = winner == chosen_ ? std::min(2 * hold_, kMaxHold) : kMinHold;
    chosen_ = winner;
    held_ = hold_;
    phase_ = Phase::hold;
  }
  static constexpr int kWindow = 64;      // steps per measurement
  static constexpr int kFirstWindow = 16;  // ... in the first two
  static constexpr int kMinHold = 8;       // windows on the winner after a change
  static constexpr int kMaxHold = 128;     // ... and at most, after repeated wins
  int threads_;
  int chosen_ = threads_;
  Phase phase_ = Phase::probe_full;
  int window_ = kFirstWindow;
  std::vector<double> times_;  // the step times of the current window
  int slower_ = 0;  // its full-team steps slower than one_median_
  double window_seconds_ = 0.0;
  double full_median_ = 0.0;  // median step time of the last full-team window
  double one_median_ = std::numeric_limits<double>::infinity();  // ... and single-thread window
  bool one_fresh_ = false;  // the last window ran on one thread
  int hold_ = kMinHold, held_ = 0;
};

}  // namespace gouge
