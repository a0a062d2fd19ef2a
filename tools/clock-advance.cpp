// clock-advance: the normalised clock advance of perturbed runs against their reference, the
// noise floor of the null ensemble and the threshold strain per group; or, with --reference
// alone on a shear series, the slip events and recurrence of that series.
#include <cstdio>

#include "analysis/series.hpp"
#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "io/table.hpp"
#include "protocol/clock_advance_table.hpp"

using namespace gouge;

namespace {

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

// The early form: events and regularity of one plain series.
void report_series(const std::string& path, const Invocation& inv, const SlipSettings& slip) {
  const h5::File file = h5::File::open_read(path);
  const TimeSeries series = read_checked_series(file, path);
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
              "group (start checkpoint, frequency, direction, duration). A vibrated run with null.jitter (a\n"
              "twin) is timed against the null member of the same jitter and seed, and grouped by both.\n"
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
  s.add_inputs("reference", &references, "reference series: perturb --amplitude 0 of each start checkpoint (HDF5)");
  s.add_inputs("perturbed", &perturbed, "perturbed series and null-ensemble members (HDF5, from perturb)");
  s.add_output("out", &out, "table of clock advances (.csv, or .h5: a dataset per column under /clock_advance)");
  return fe.main(argc, argv, [&](Invocation& inv) {
    if (references.empty()) throw UsageError("--reference is required");
    if (inv.stop_after_print_config()) return;
    if (perturbed.empty()) {
      if (!out.empty()) throw UsageError("--out needs --perturbed runs");
      for (const auto& r : references) report_series(r, inv, slip);
      return;
    }
    if (out.empty()) throw UsageError("--out is required with --perturbed");
    check_table_path(out, "--out");
    // A reference given again among --perturbed would count as a null member that agrees with
    // it exactly, lowering the noise floor.
    std::vector<FileUse> reference_uses, perturbed_uses;
    for (const auto& path : references) reference_uses.push_back({"--reference", path});
    for (const auto& path : perturbed) perturbed_uses.push_back({"--perturbed", path});
    check_distinct_files(reference_uses, perturbed_uses, "a reference is no perturbed run");
    const SlipSettingsOf settings = [&](const Provenance& p, const std::string& origin) {
      return slip_settings_of(p, inv, slip, origin);
    };
    std::vector<RunOutcome> reference_runs, perturbed_runs;
    for (const auto& path : references) reference_runs.push_back(read_run_outcome(path, settings, match));
    for (const auto& path : perturbed) perturbed_runs.push_back(read_run_outcome(path, settings, match));
    const ClockAdvanceResult result = clock_advance(reference_runs, perturbed_runs, significance);
    Provenance prov = inv.provenance();
    for (const auto& path : references) prov.add_parent(path);
    write_table(out, clock_advance_table(result, match, significance), prov);

    for (const auto& [sha, ref] : result.references) {
      const NoiseFloor& f = ref.floor;
      if (f.members + f.censored == 0)
        std::fprintf(stderr, "clock-advance: warning: %s has no null ensemble among --perturbed: its noise floor is only "
                     "the minimum %g\n", ref.run.file.c_str(), significance.min_advance);
      std::printf("%s: reference slip %.4f, T_rec %.4f, null ensemble %d (+%d without slip): sd %.4f, max %.4f, floor %.4f\n",
                  ref.run.label().c_str(), ref.run.slip->t_start, ref.recurrence, f.members, f.censored, f.sd,
                  f.max_abs, f.floor);
    }
    for (const auto& [group, t] : result.thresholds)
      std::printf("%s: %s%s\n", group.c_str(), t.found ? ("threshold strain " + format_double(t.strain) + "; ").c_str() : "",
                  t.note.c_str());
    std::printf("wrote %s (%zu runs)\n", out.c_str(), result.rows.size());
  });
}
