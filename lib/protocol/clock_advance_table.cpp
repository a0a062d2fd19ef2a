#include "protocol/clock_advance_table.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis/series.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace gouge {

std::string RunOutcome::label() const {
  const std::string& s = record.start_checkpoint;
  std::string base = s.substr(s.find_last_of('/') + 1);
  return base.size() > 3 && base.compare(base.size() - 3, 3, ".h5") == 0 ? base.substr(0, base.size() - 3) : base;
}

TimeSeries read_checked_series(const h5::File& f, const std::string& path) {
  TimeSeries series = TimeSeries::read_observables(f, path);
  const auto& mu = series.column("mu");
  // mu is undefined (NaN) where the layer lost its load (load_lost = 1); anywhere else NaN is damage.
  const std::vector<double>* lost = series.has_column("load_lost") ? &series.column("load_lost") : nullptr;
  // The slip detector reads the kinetic energy too (the events' ke_peak).
  const std::vector<double>* ke =
      series.has_column("gouge_kinetic_energy") ? &series.column("gouge_kinetic_energy") : nullptr;
  for (std::size_t k = 0; k < series.rows(); ++k) {
    const bool undefined = lost && (*lost)[k] == 1.0 && std::isnan(mu[k]);
    if ((!std::isfinite(mu[k]) && !undefined) || !std::isfinite(series.time[k]))
      throw Error(path + ": mu or time is not finite at sample " + std::to_string(k) +
                  (lost ? " (and the layer had its load there)" : ""));
    if (ke && !std::isfinite((*ke)[k]))
      throw Error(path + ": gouge_kinetic_energy is not finite at sample " + std::to_string(k));
    if (k > 0 && !(series.time[k] > series.time[k - 1]))
      throw Error(path + ": time does not increase at sample " + std::to_string(k));
  }
  return series;
}

RunOutcome read_run_outcome(const std::string& path, const SlipSettingsOf& slip_settings,
                            const SlipMatchSettings& match) {
  RunOutcome o;
  o.file = path;
  const h5::File f = h5::File::open_read(path);
  if (!h5::exists(f, "/gouge/perturbation"))
    throw Error(path + ": no /gouge/perturbation: not a perturb series (make references with perturb --amplitude 0)");
  o.record.read(f);
  const TimeSeries series = read_checked_series(f, path);
  const SlipSettings s = slip_settings(Provenance::read(f), path);
  const auto events = detect_slips(series.time, series.column("mu"), series.column("gouge_kinetic_energy"), s);
  // One rule for every run of a table (the caller's match settings), not each run's own
  // stopping rule: a run stopped at its first slip under its rule, so a rule at least as loose
  // finds that slip in the series.
  const SlipMatch rule = match_for(o.record.reference, match, o.record.vibration_start, path);
  o.slip = rule.first(events);
  if (!o.slip && o.record.stop_reason == "slip")
    std::fprintf(stderr,
                 "clock-advance: warning: %s stopped at a slip its run accepted (mu %g, drop %g) that the rule here "
                 "does not: its row counts it as no slip\n",
                 path.c_str(), o.record.match.mu_level, o.record.match.min_drop);
  o.end_time = series.time.empty() ? o.record.start_time : series.time.back();
  return o;
}

double stick_fraction_of(const PerturbationRecord& r) {
  if (!r.reference) return NAN;
  const StickMetadata& m = *r.reference;
  return m.slip_onset > m.stick_start ? (r.vibration_start - m.stick_start) / (m.slip_onset - m.stick_start) : NAN;
}

namespace {
// A start and its jitter: a null member, and the vibrated twins timed against it.
std::string twin_key(const PerturbationRecord& r) {
  return r.start_sha256 + " " + format_double(r.null_jitter) + " " + std::to_string(r.null_seed);
}
}  // namespace

ClockAdvanceResult clock_advance(const std::vector<RunOutcome>& references, const std::vector<RunOutcome>& perturbed,
                                 const SignificanceSettings& significance) {
  ClockAdvanceResult result;
  for (const RunOutcome& o : references) {
    if (o.record.amplitude != 0 || o.record.null_jitter != 0)
      throw UsageError(o.file + ": a reference must be unperturbed (amplitude 0, no null.jitter)");
    if (!o.slip) throw Error(o.file + ": the reference has no slip of its event by t = " + format_double(o.end_time));
    const double T = o.record.reference ? o.record.reference->recurrence_interval() : NAN;
    if (!(T > 0)) throw Error(o.file + ": its start checkpoint records no recurrence interval (/gouge/stick)");
    if (!result.references.emplace(o.record.start_sha256, ReferenceSummary{o, T, {}}).second)
      throw UsageError(o.file + ": a second reference for " + o.record.start_checkpoint);
  }
  std::map<std::string, std::vector<double>> null_advances;
  std::map<std::string, int> null_censored;
  std::map<std::string, std::vector<const RunOutcome*>> jittered_members;  // by twin_key
  std::vector<const RunOutcome*> runs;
  for (const RunOutcome& o : perturbed) {
    auto ref = result.references.find(o.record.start_sha256);
    if (ref == result.references.end())
      throw UsageError(o.file + ": no --reference continues its start checkpoint " + o.record.start_checkpoint);
    if (o.record.amplitude != 0) {
      runs.push_back(&o);
      continue;
    }
    if (o.record.null_jitter != 0) jittered_members[twin_key(o.record)].push_back(&o);
    if (o.slip)
      null_advances[o.record.start_sha256].push_back((ref->second.run.slip->t_start - o.slip->t_start) /
                                                     ref->second.recurrence);
    else
      ++null_censored[o.record.start_sha256];
  }
  for (auto& [sha, ref] : result.references)
    ref.floor = noise_floor(null_advances[sha], null_censored[sha], significance);

  std::map<std::string, std::vector<StrainOutcome>> by_group;
  for (const RunOutcome* o : runs) {
    const ReferenceSummary& ref = result.references.at(o->record.start_sha256);
    ClockAdvanceRow r;
    r.run = *o;
    r.reference_slip = ref.run.slip->t_start;
    r.recurrence = ref.recurrence;
    // A vibrated twin (a jittered start) is timed against the null member of the same jitter:
    // the same start without the vibration.
    const bool twin = o->record.null_jitter != 0;
    if (twin) {
      const auto members = jittered_members.find(twin_key(o->record));
      const std::string jitter = "null.jitter " + format_double(o->record.null_jitter) + ", null.seed " +
                                 std::to_string(o->record.null_seed);
      if (members == jittered_members.end())
        throw UsageError(o->file + ": a vibrated twin (" + jitter +
                         ") needs the null member of the same jitter and seed among --perturbed");
      if (members->second.size() > 1)
        throw UsageError(o->file + ": a vibrated twin (" + jitter + ") matches " +
                         std::to_string(members->second.size()) + " null members (" + members->second[0]->file +
                         ", " + members->second[1]->file + "): give one");
      const RunOutcome& member = *members->second.front();
      if (!member.slip)
        throw Error(o->file + ": its twin's null member " + member.file + " has no slip of the event by t = " +
                    format_double(member.end_time));
      r.reference_slip = member.slip->t_start;
      r.twin_reference = member.file;
    }
    if (o->slip)
      r.advance = (r.reference_slip - o->slip->t_start) / r.recurrence;
    else
      r.delay_at_least = (o->end_time - r.reference_slip) / r.recurrence;
    r.noise_floor = ref.floor.floor;
    r.significance = classify(r.advance, r.delay_at_least, ref.floor);
    r.stick_fraction = stick_fraction_of(o->record);
    std::ostringstream g;
    g << o->label() << " " << format_double(o->record.frequency) << " Hz " << o->record.direction << " "
      << format_double(o->record.duration) << " t0 " << o->record.envelope;
    char at[32];
    std::snprintf(at, sizeof at, " at %.3g", r.stick_fraction);
    if (std::isfinite(r.stick_fraction)) g << at;
    // The twin's realization is its jitter and seed: twins of one seed and two jitters are
    // different starts, each with its own threshold.
    if (twin) g << " twin " << o->record.null_seed << " (jitter " << format_double(o->record.null_jitter) << ")";
    r.group = g.str();
    by_group[r.group].push_back({o->record.strain, r.significance == Significance::advance});
    result.rows.push_back(r);
  }
  for (const auto& [group, outcomes] : by_group) result.thresholds[group] = threshold_strain(outcomes);
  return result;
}

Table clock_advance_table(const ClockAdvanceResult& result, const SlipMatchSettings& match,
                          const SignificanceSettings& significance) {
  Table t("/clock_advance");
  for (const auto& [sha, ref] : result.references) {
    const NoiseFloor& f = ref.floor;
    t.note("reference " + ref.run.file + " (start " + ref.run.record.start_checkpoint + ", sha256 " + sha +
           "): slip at " + format_double(ref.run.slip->t_start) + " t0, T_rec " + format_double(ref.recurrence) +
           " t0; null ensemble " + std::to_string(f.members) + " runs (" + std::to_string(f.censored) +
           " without slip), sd " + format_double(f.sd) + ", max |advance| " + format_double(f.max_abs) +
           ", noise floor " + format_double(f.floor));
  }
  t.note(std::string("model units: ") + units::kSystemName +
         "; times in t0, amplitude and wavelength in L0, frequency in 1/t0 (Hz), strain and clock advance "
         "dimensionless (advance in recurrence intervals; positive = earlier)");
  t.note("the slip of a run: the first from its vibration on that falls by at least " + format_double(match.release) +
         " of the reference drop, down to mu_peak - " + format_double(match.release) + " drop or below" +
         (match.mu_level > 0 ? " (here: down to mu " + format_double(match.mu_level) + ")" : std::string()));
  t.note("significant: advance or delay beyond the noise floor max(" + format_double(significance.sigmas) +
         " sd of the null ensemble, " + format_double(significance.min_advance) +
         "); threshold_strain: smallest strain of the group from which on every run is a significant advance; "
         "transition_below: the largest strain under it that is not");
  t.note("a vibrated twin (a start jittered as a null member is) is timed against that null member, "
         "twin_reference, and grouped by its null.seed and null.jitter (twin_seed, twin_jitter; 0 for other runs)");

  const auto& rows = result.rows;
  const auto threshold = [&](const ClockAdvanceRow& r) -> const ThresholdStrain& { return result.thresholds.at(r.group); };
  const char* time = units::kTimeName;
  const char* length = units::kLengthName;
  t.add_text("file", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.file; }));
  t.add_text("start_checkpoint", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.start_checkpoint; }));
  t.add_text("event", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.label(); }));
  t.add_text("direction", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.direction; }));
  t.add("frequency_hz", "1/t0", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.frequency; }));
  t.add("duration_t0", time, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.duration; }));
  t.add_text("envelope", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.envelope; }));
  t.add("amplitude_L0", length, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.amplitude; }));
  t.add("strain", "1", column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.strain; }));
  t.add("wavelength_L0", length, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.wavelength; }));
  t.add("mean_diameter_L0", length, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.mean_diameter; }));
  t.add("vibration_start_t0", time, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.record.vibration_start; }));
  t.add("vibration_stick_fraction", "1", column_of(rows, [](const ClockAdvanceRow& r) { return r.stick_fraction; }));
  t.add("reference_slip_t0", time, column_of(rows, [](const ClockAdvanceRow& r) { return r.reference_slip; }));
  t.add("perturbed_slip_t0", time,
        column_of(rows, [](const ClockAdvanceRow& r) { return r.run.slip ? r.run.slip->t_start : NAN; }));
  t.add("run_end_t0", time, column_of(rows, [](const ClockAdvanceRow& r) { return r.run.end_time; }));
  t.add("recurrence_t0", time, column_of(rows, [](const ClockAdvanceRow& r) { return r.recurrence; }));
  t.add("clock_advance", "1", column_of(rows, [](const ClockAdvanceRow& r) { return r.advance; }));
  t.add("delay_at_least", "1", column_of(rows, [](const ClockAdvanceRow& r) { return r.delay_at_least; }));
  t.add("noise_floor", "1", column_of(rows, [](const ClockAdvanceRow& r) { return r.noise_floor; }));
  t.add_text("significant", column_of(rows, [](const ClockAdvanceRow& r) { return std::string(to_string(r.significance)); }));
  t.add("threshold_strain", "1", column_of(rows, [&](const ClockAdvanceRow& r) {
          return threshold(r).found ? threshold(r).strain : NAN;
        }));
  t.add("transition_below", "1", column_of(rows, [&](const ClockAdvanceRow& r) {
          return threshold(r).found ? threshold(r).below : NAN;
        }));
  t.add_text("group", column_of(rows, [](const ClockAdvanceRow& r) { return r.group; }));
  t.add_text("twin_reference", column_of(rows, [](const ClockAdvanceRow& r) { return r.twin_reference; }));
  // A twin's realization as numbers, so that a reader need not parse the group.
  const auto twin_only = [](const ClockAdvanceRow& r, double value) { return r.twin_reference.empty() ? 0.0 : value; };
  t.add("twin_seed", "1", column_of(rows, [&](const ClockAdvanceRow& r) {
          return twin_only(r, static_cast<double>(r.run.record.null_seed));
        }));
  t.add("twin_jitter", length, column_of(rows, [&](const ClockAdvanceRow& r) {
          return twin_only(r, r.run.record.null_jitter);
        }));
  return t;
}

}  // namespace gouge
