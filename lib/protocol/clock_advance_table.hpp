// The table of Fig. 3: perturbed continuations of stick-phase checkpoints read back from their
// series, the slip of the reference event found in each again under one rule, and per run the
// normalised clock advance, its significance against the start checkpoint's null ensemble and
// the threshold strain of its group (lib/analysis/clock_advance.hpp for the arithmetic).
#pragma once
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/clock_advance.hpp"
#include "analysis/series.hpp"
#include "analysis/slip_events.hpp"
#include "analysis/slip_match.hpp"
#include "io/provenance.hpp"
#include "io/table.hpp"
#include "protocol/perturbation.hpp"

namespace gouge {

// One perturb series read back: what the run was, the slip found in it again, where it ended.
struct RunOutcome {
  std::string file;
  PerturbationRecord record;
  std::optional<SlipEvent> slip;
  double end_time = 0;
  std::string label() const;  // the start checkpoint's file name without .h5
};

// The slip settings to detect slips of a series with, from its provenance (the run's own, with
// the caller's explicit choices on top); `origin` names the file in errors.
using SlipSettingsOf = std::function<SlipSettings(const Provenance& stored, const std::string& origin)>;

// The observables of a series, refused when its time does not increase or mu is not finite
// (NaN is accepted only where the series flags the sample load_lost).
TimeSeries read_checked_series(const h5::File& f, const std::string& path);

// Reads a perturb series, refusing a file without /gouge/perturbation or with a time that does
// not increase or a mu that is not finite, and applies `match` to its slips.
RunOutcome read_run_outcome(const std::string& path, const SlipSettingsOf& slip_settings,
                            const SlipMatchSettings& match);

struct ReferenceSummary {
  RunOutcome run;
  double recurrence = 0;  // T_rec of the reference event
  NoiseFloor floor;
};

struct ClockAdvanceRow {
  RunOutcome run;
  double reference_slip = 0, recurrence = 0;
  double advance = NAN;         // (t_ref - t_pert) / T_rec, NaN without a slip
  double delay_at_least = NAN;  // without a slip: (t_end - t_ref) / T_rec
  double noise_floor = 0;
  double stick_fraction = NAN;  // where in the reference stick phase the vibration started
  Significance significance = Significance::none;
  std::string group;            // event, frequency, direction, duration, envelope, stick fraction, twin
  std::string twin_reference;   // a vibrated twin's null member (its reference_slip), else empty
};

// (t_v - stick start) / (slip onset - stick start) of the reference event; NaN without one.
double stick_fraction_of(const PerturbationRecord& r);

struct ClockAdvanceResult {
  std::map<std::string, ReferenceSummary> references;  // by start checkpoint SHA-256
  std::vector<ClockAdvanceRow> rows;                    // perturbed runs, in the order given
  std::map<std::string, ThresholdStrain> thresholds;    // by group
};

// references: amplitude-0 runs without jitter, one per start checkpoint; perturbed: the
// perturbed runs and the null-ensemble members (amplitude 0 with null.jitter). Throws
// UsageError naming the file for a run without reference, a second reference, a perturbed
// reference; Error for a reference without its slip or recurrence interval.
ClockAdvanceResult clock_advance(const std::vector<RunOutcome>& references, const std::vector<RunOutcome>& perturbed,
                                 const SignificanceSettings& significance);

// The result as a table (one row per perturbed run; notes: the references with their noise
// floors, the units, the match rule and the significance criterion).
Table clock_advance_table(const ClockAdvanceResult& result, const SlipMatchSettings& match,
                          const SignificanceSettings& significance);

}  // namespace gouge
