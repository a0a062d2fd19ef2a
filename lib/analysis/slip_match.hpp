// Which slip of a continuation is "the" slip of a reference event. A drop threshold cannot
// tell: a perturbation can swell a microslip of the stick phase past any fixed threshold
// (docs/triggering.md). The match is by what the slip does: the first slip that begins at or
// after the vibration and releases a stated share of the reference event's drop, both in its
// own drop and in the level it takes mu down to (measured from the reference peak). The event
// often fails in two steps; its first substantial step is its onset.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "analysis/slip_events.hpp"
#include "config/schema.hpp"
#include "io/h5.hpp"

namespace gouge {

// The reference event a stick-phase checkpoint was taken before (/gouge/stick, written by
// shear --output.stick_fraction).
struct StickMetadata {
  double time = 0;          // of the checkpoint
  double stick_start = 0;   // end of the previous large slip
  double slip_onset = 0;    // onset of the reference slip
  double recurrence = 0;    // onset to onset of the previous large slip (0 if unknown)
  double mu_peak = 0, mu_trough = 0, mu_drop = 0;
  double fraction = 0;      // (time - stick_start) / (slip_onset - stick_start)
  bool has_mu_levels = false;  // mu_peak and mu_trough recorded (older files lack them)
  // The recurrence if recorded, else the stick phase (slip_onset - stick_start).
  double recurrence_interval() const { return recurrence > 0 ? recurrence : slip_onset - stick_start; }
};
// Read from and written to `group` (perturb copies the reference into its own records).
std::optional<StickMetadata> read_stick_metadata(const h5::File& f, const std::string& group = "/gouge/stick");
void write_stick_metadata(const h5::File& f, const std::string& group, const StickMetadata& m);

struct SlipMatchSettings {
  // Share of the reference drop a slip must release: it matches when its own drop is at least
  // release * drop and it ends at mu_end <= mu_peak - release * drop.
  double release = 0.3;
  double mu_level = 0.0;  // > 0: this mu level instead of the one from the reference event
  void register_keys(ConfigSchema& schema);
};

struct SlipMatch {
  double after = 0;     // a slip must begin at or after this time
  double mu_level = 0;  // and take mu down to this level or below
  double min_drop = 0;  // and fall by at least this much itself
  bool matches(const SlipEvent& e) const {
    return e.t_start >= after && e.mu_end <= mu_level && e.drop >= min_drop;
  }
  // The first matching event, if any.
  std::optional<SlipEvent> first(const std::vector<SlipEvent>& events) const;
};

// The rule for a continuation of `stick` from time `after`; throws a UsageError when neither
// the metadata nor the settings give a mu level.
SlipMatch match_for(const std::optional<StickMetadata>& stick, const SlipMatchSettings& s, double after,
                    const std::string& origin);

}  // namespace gouge
