// Slip events in a friction series: alternating peaks and troughs that differ by more than a
// noise band (hysteresis), each peak-to-trough fall an event (falls that follow each other
// within merge_time form one); large if the drop exceeds a threshold, a microslip otherwise. Used online by shear and offline by clock-advance.
#pragma once
#include <cstdio>
#include <optional>
#include <vector>

#include "config/schema.hpp"
#include "io/h5.hpp"

namespace gouge {

struct SlipSettings {
  double noise = 0.004;       // falls and rises smaller than this are ignored as noise
  double large_drop = 0.02;   // a fall of mu at least this large is a large slip
  double merge_time = 0.05;   // falls separated by less than this form one event
  void register_keys(ConfigSchema& schema);
};

struct SlipEvent {
  double t_start, t_end;    // time of the peak (onset) and of the trough (end)
  double mu_start, mu_end;
  double drop;              // mu_start - mu_end
  double ke_peak;           // largest gouge kinetic energy between onset and end
  bool large;
  double recurrence;        // large events: time since the previous large onset; NaN for the first
                            // large slip and for microslips, where it is undefined
};

class SlipDetector {
 public:
  explicit SlipDetector(SlipSettings s) : s_(s) {}
  // Feeds one sample; returns an event once it is final: its trough confirmed (mu rose by
  // noise again) and no further fall began within merge_time. A sample without a defined mu
  // (NaN: the layer had lost its load) is no part of any event: a fall in progress is dropped
  // and the search starts afresh at the next defined sample.
  std::optional<SlipEvent> feed(double t, double mu, double ke);
  // Ends the series: returns the pending event, if any.
  std::optional<SlipEvent> flush();
  const std::vector<SlipEvent>& events() const { return events_; }

 private:
  SlipSettings s_;
  bool started_ = false, falling_ = false;
  double t_ext_ = 0, mu_ext_ = 0;      // current extreme candidate (max while rising, min while falling)
  double t_peak_ = 0, mu_peak_ = 0;    // confirmed peak of the current fall
  double ke_max_ = 0;
  double last_large_onset_ = -1.0;
  std::optional<SlipEvent> pending_;
  std::optional<SlipEvent> emit();
  std::optional<SlipEvent> lose_track();
  std::vector<SlipEvent> events_;
};

// Stores events as /gouge/slip_events/{t_start, t_end, mu_start, mu_end, drop, ke_peak, large, recurrence}.
void write_slip_events(const h5::File& f, const std::vector<SlipEvent>& events);
std::vector<SlipEvent> read_slip_events(const h5::File& f);

// How regular a stick-slip sequence is: large-slip count, drop and recurrence (intervals
// between successive large onsets) as mean and standard deviation; cv = sd / mean (NaN when
// fewer than two values).
struct SlipStatistics {
  int large = 0, micro = 0;
  double drop_mean = 0, drop_sd = 0, drop_cv = 0;
  double recurrence_mean = 0, recurrence_sd = 0, recurrence_cv = 0;
};
SlipStatistics summarize_slips(const std::vector<SlipEvent>& events);

// The large slips as a table (onset, end, mu before and after, drop, kinetic-energy peak,
// recurrence), the count of large slips and microslips, and the regularity line.
void print_slip_report(std::FILE* out, const std::vector<SlipEvent>& events);

std::vector<SlipEvent> detect_slips(const std::vector<double>& t, const std::vector<double>& mu,
                                    const std::vector<double>& ke, const SlipSettings& s);

}  // namespace gouge
