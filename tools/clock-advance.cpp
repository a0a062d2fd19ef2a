// clock-advance: the normalised clock advance of perturbed runs against their reference, the
// noise floor of the null ensemble and the threshold strain per group; or, with --reference
// alone on a shear series, the slip events and recurrence of that series.
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "analysis/clock_advance.hpp"
#include "analysis/series.hpp"
#include "analysis/slip_events.hpp"
#include "analysis/slip_match.hpp"
#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "io/h5.hpp"
#include "io/provenance.hpp"
#include "io/text_file.hpp"
#include "protocol/perturbation.hpp"

using namespace gouge;

namespace {

// One series read back: what the run was, and the slip found in it again.
struct Outcome {
  std::string file, sha256;
  PerturbationRecord record;
  std::optional<SlipEvent> slip;
  double end_time = 0;
  std::string label() const {
    std::string base = record.start_checkpoint.substr(record.start_checkpoint.find_last_of('/') + 1);
    return base.size() > 3 && base.compare(base.size() - 3, 3, ".h5") == 0 ? base.substr(0, base.size() - 3) : base;
  }
};

const std::vector<std::string> kSlipKeys = {"slip.noise", "slip.large_drop", "slip.merge_time"};

// The series' slip settings as its run used them, with the keys given on this command line.
SlipSettings slip_settings_of(const Provenance& p, const Invocation& inv, const SlipSettings& given,
                              const std::string& origin) {
  SlipSettings s;
  ConfigSchema schema;
  s.register_keys(schema);
  const auto stored = parse_ini_text(p.config_ini, origin);
  for (const auto& key : kSlipKeys) {
    auto it = stored.find(key);
    if (it != stored.end()) schema.find(key)->set(it->second);
  }
  if (inv.given("slip.noise")) s.noise = given.noise;
  if (inv.given("slip.large_drop")) s.large_drop = given.large_drop;
  if (inv.given("slip.merge_time")) s.merge_time = given.merge_time;
  return s;
}

// The friction series of a file, refused when its time does not increase or mu is not finite.
TimeSeries checked_series(const h5::File& f, const std::string& path) {
  TimeSeries series = TimeSeries::read_observables(f, path);
  const auto& mu = series.column("mu");
  for (std::size_t k = 0; k < series.rows(); ++k) {
    if (!std::isfinite(mu[k]) || !std::isfinite(series.time[k]))
      throw Error(path + ": mu or time is not finite at sample " + std::to_string(k));
    if (k > 0 && !(series.time[k] > series.time[k - 1]))
      throw Error(path + ": time does not increase at sample " + std::to_string(k));
  }
  return series;
}

Outcome read_outcome(const std::string& path, const Invocation& inv, const SlipSettings& slip,
                     const SlipMatchSettings& match) {
  Outcome o;
  o.file = path;
  const h5::File f = h5::File::open_read(path);
  if (!h5::exists(f, "/gouge/perturbation"))
    throw Error(path + ": no /gouge/perturbation: not a perturb series (make references with perturb --amplitude 0)");
  o.record.read(f);
  const TimeSeries series = checked_series(f, path);
  const SlipSettings s = slip_settings_of(Provenance::read(f), inv, slip, path);
  const auto events = detect_slips(series.time, series.column("mu"), series.column("gouge_kinetic_energy"), s);
  // One rule for every run of the table (this command's match.* settings), not each run's own
  // stopping rule: a run stopped at its first slip under its rule, so a rule at least as loose
  // finds its slip in the series.
  const SlipMatch rule = match_for(o.record.reference, match, o.record.vibration_start, path);
  o.slip = rule.first(events);
  if (!o.slip && o.record.stop_reason == "slip")
    std::fprintf(stderr, "clock-advance: warning: %s stopped at a slip its run accepted (mu %g, drop %g) that the "
                 "rule here does not: its table row counts it as no slip\n",
                 path.c_str(), o.record.match.mu_level, o.record.match.min_drop);
  o.end_time = series.time.empty() ? o.record.start_time : series.time.back();
  o.sha256 = o.record.start_sha256;
  return o;
}

std::string csv_number(double v) { return std::isfinite(v) ? format_double(v) : ""; }

// The early form: events and regularity of one plain series.
void report_series(const std::string& path, const Invocation& inv, const SlipSettings& slip) {
  const h5::File file = h5::File::open_read(path);
  const TimeSeries series = checked_series(file, path);
  const SlipSettings s = slip_settings_of(Provenance::read(file), inv, slip, path);
  const auto events = detect_slips(series.time, series.column("mu"), series.column("gouge_kinetic_energy"), s);
  std::printf("reference: %s, t = %g..%g, %zu samples (slip.large_drop %g, slip.noise %g)\n", path.c_str(),
              series.time.empty() ? 0.0 : series.time.front(), series.time.empty() ? 0.0 : series.time.back(),
              series.rows(), s.large_drop, s.noise);
  print_slip_report(stdout, events);
}

}  // namespace

int main(int argc, char** argv) {
  Frontend fe("clock-advance",
              "With --perturbed: reads perturb series (--reference: the amplitude-0 continuations of each\n"
              "start checkpoint; --perturbed: the perturbed runs, where amplitude-0 runs with null.jitter form\n"
              "the null ensemble of their start checkpoint), finds in each the slip of the reference event\n"
              "again (the first slip from the vibration on that takes mu down to the run's match level), and\n"
              "writes one row per perturbed run to --out (CSV, or HDF5 when it ends in .h5): clock advance\n"
              "(t_ref - t_pert) / T_rec, whether it exceeds the noise floor, and the threshold strain of its\n"
              "group (start checkpoint, frequency, direction, duration).\n"
              "With --reference alone (a shear series): prints its slip events and their regularity.");
  SlipSettings slip;
  SlipMatchSettings match;
  SignificanceSettings significance;
  std::vector<std::string> references, perturbed;
  std::string out;
  auto& s = fe.schema();
  slip.register_keys(s);
  match.register_keys(s);
  significance.register_keys(s);
  s.add("reference", &references, "reference series: perturb --amplitude 0 of each start checkpoint (HDF5)");
  s.add("perturbed", &perturbed, "perturbed series and null-ensemble members (HDF5, from perturb)");
  s.add("out", &out, "table of clock advances (.csv, or .h5)", {}, false);
  return fe.main(argc, argv, [&](Invocation& inv) {
    if (references.empty()) throw UsageError("--reference is required");
    if (inv.stop_after_print_config()) return;
    if (perturbed.empty()) {
      if (!out.empty()) throw UsageError("--out needs --perturbed runs");
      for (const auto& r : references) report_series(r, inv, slip);
      return;
    }
    if (out.empty()) throw UsageError("--out is required with --perturbed");
    for (const auto& f : references)
      if (f == out) throw UsageError("--out must differ from the inputs (inputs are never overwritten)");
    for (const auto& f : perturbed)
      if (f == out) throw UsageError("--out must differ from the inputs (inputs are never overwritten)");

    std::map<std::string, Outcome> reference_of;  // by start checkpoint hash
    for (const auto& path : references) {
      Outcome o = read_outcome(path, inv, slip, match);
      if (o.record.amplitude != 0 || o.record.null_jitter != 0)
        throw UsageError(path + ": a reference must be unperturbed (amplitude 0, no null.jitter)");
      if (!o.slip) throw Error(path + ": the reference has no slip of its event by t = " + format_double(o.end_time));
      if (!reference_of.emplace(o.sha256, o).second)
        throw UsageError(path + ": a second reference for " + o.record.start_checkpoint);
    }
    std::vector<Outcome> runs;
    std::map<std::string, std::vector<double>> null_advances;
    std::map<std::string, int> null_censored;
    for (const auto& path : perturbed) {
      Outcome o = read_outcome(path, inv, slip, match);
      auto ref = reference_of.find(o.sha256);
      if (ref == reference_of.end())
        throw UsageError(path + ": no --reference continues its start checkpoint " + o.record.start_checkpoint);
      if (o.record.amplitude == 0) {
        const double T = ref->second.record.reference->recurrence_interval();
        if (o.slip)
          null_advances[o.sha256].push_back((ref->second.slip->t_start - o.slip->t_start) / T);
        else
          ++null_censored[o.sha256];
        continue;
      }
      runs.push_back(o);
    }
    std::map<std::string, NoiseFloor> floors;
    for (const auto& [sha, ref] : reference_of)
      floors[sha] = noise_floor(null_advances[sha], null_censored[sha], significance);

    struct Row {
      const Outcome* run;
      double t_ref, T, advance, delay_at_least;
      Significance sig;
      std::string group;
    };
    std::vector<Row> rows;
    std::map<std::string, std::vector<StrainOutcome>> by_group;
    for (const auto& o : runs) {
      const Outcome& ref = reference_of.at(o.sha256);
      Row r{&o, ref.slip->t_start, ref.record.reference ? ref.record.reference->recurrence_interval() : NAN, NAN, NAN,
            Significance::none, ""};
      if (!(r.T > 0)) throw Error(ref.file + ": its start checkpoint records no recurrence interval (/gouge/stick)");
      if (o.slip)
        r.advance = (r.t_ref - o.slip->t_start) / r.T;
      else
        r.delay_at_least = (o.end_time - r.t_ref) / r.T;
      r.sig = classify(r.advance, r.delay_at_least, floors.at(o.sha256));
      std::ostringstream g;
      g << o.label() << " " << format_double(o.record.frequency) << " Hz " << o.record.direction << " "
        << format_double(o.record.duration) << " t0 " << o.record.envelope;
      r.group = g.str();
      rows.push_back(r);
      by_group[r.group].push_back({o.record.strain, r.sig == Significance::advance});
    }
    std::map<std::string, ThresholdStrain> thresholds;
    for (const auto& [group, outcomes] : by_group) thresholds[group] = threshold_strain(outcomes);

    // The table.
    std::ostringstream csv;
    const Provenance prov = inv.provenance();
    csv << "# clock-advance " << prov.version << ": " << prov.command_line << "\n";
    for (const auto& [sha, ref] : reference_of) {
      const NoiseFloor& f = floors.at(sha);
      csv << "# reference " << ref.file << " (start " << ref.record.start_checkpoint << ", sha256 " << sha
          << "): slip at " << format_double(ref.slip->t_start) << " t0, T_rec " << format_double(ref.record.reference->recurrence_interval())
          << " t0; null ensemble " << f.members << " runs (" << f.censored << " without slip), sd "
          << format_double(f.sd) << ", max |advance| " << format_double(f.max_abs) << ", noise floor "
          << format_double(f.floor) << "\n";
    }
    csv << "# units: times in t0 (1 s), amplitude and wavelength in L0 (150 um), frequency in Hz, strain and "
           "clock advance dimensionless (advance in recurrence intervals; positive = earlier)\n";
    csv << "# the slip of a run: the first from its vibration on that falls by at least " << format_double(match.release)
        << " of the reference drop, down to mu_peak - " << format_double(match.release) << " drop or below"
        << (match.mu_level > 0 ? " (here: down to mu " + format_double(match.mu_level) + ")" : std::string()) << "\n";
    csv << "# significant: advance or delay beyond the noise floor max(" << format_double(significance.sigmas)
        << " sd of the null ensemble, " << format_double(significance.min_advance)
        << "); threshold_strain: smallest strain of the group from which on every run is a significant advance\n";
    csv << "file,start_checkpoint,event,direction,frequency_hz,duration_t0,envelope,amplitude_L0,strain,wavelength_L0,"
           "mean_diameter_L0,vibration_start_t0,reference_slip_t0,perturbed_slip_t0,run_end_t0,recurrence_t0,"
           "clock_advance,delay_at_least,noise_floor,significant,threshold_strain,transition_below,group\n";
    for (const auto& r : rows) {
      const Outcome& o = *r.run;
      const ThresholdStrain& t = thresholds.at(r.group);
      csv << o.file << "," << o.record.start_checkpoint << "," << o.label() << "," << o.record.direction << ","
          << csv_number(o.record.frequency) << "," << csv_number(o.record.duration) << "," << o.record.envelope << ","
          << csv_number(o.record.amplitude) << "," << csv_number(o.record.strain) << ","
          << csv_number(o.record.wavelength) << "," << csv_number(o.record.mean_diameter) << ","
          << csv_number(o.record.vibration_start) << "," << csv_number(r.t_ref) << ","
          << (o.slip ? csv_number(o.slip->t_start) : "") << "," << csv_number(o.end_time) << "," << csv_number(r.T)
          << "," << csv_number(r.advance) << "," << csv_number(r.delay_at_least) << ","
          << csv_number(floors.at(o.sha256).floor) << "," << to_string(r.sig) << ","
          << (t.found ? csv_number(t.strain) : "") << "," << (t.found ? csv_number(t.below) : "") << "," << r.group
          << "\n";
    }
    write_text_file(out, csv.str());

    for (const auto& [sha, ref] : reference_of) {
      const NoiseFloor& f = floors.at(sha);
      std::printf("%s: reference slip %.4f, T_rec %.4f, null ensemble %d (+%d without slip): sd %.4f, max %.4f, floor %.4f\n",
                  ref.label().c_str(), ref.slip->t_start, ref.record.reference->recurrence_interval(), f.members,
                  f.censored, f.sd, f.max_abs, f.floor);
    }
    for (const auto& [group, t] : thresholds)
      std::printf("%s: %s%s\n", group.c_str(), t.found ? ("threshold strain " + format_double(t.strain) + "; ").c_str() : "",
                  t.note.c_str());
    std::printf("wrote %s (%zu runs)\n", out.c_str(), rows.size());
  });
}
