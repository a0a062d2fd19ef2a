// perturb: continues a stick-phase checkpoint exactly as shear would and shakes the substrate's
// base row for a while (the boundary vibration); stops once the slip of the reference event
// (or an earlier one that does what it does) has happened.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "analysis/slip_match.hpp"
#include "analysis/vibration_strain.hpp"
#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "drive/boundary_vibration.hpp"
#include "protocol/perturbation.hpp"
#include "protocol/shear_session.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  Frontend fe("perturb",
              "Reads a stick-phase checkpoint (--in, from shear --output.stick_fraction) and continues it\n"
              "exactly as shear would (same drive, servo, sampling, slip detection, checkpoints), while the\n"
              "substrate's base row is displaced by u(t) = A w(s) sin(2 pi F (t - t_v)), s = (t - t_v) / D,\n"
              "along --direction for vibration.duration D from vibration.start t_v (default: the\n"
              "checkpoint's time). Stops once the first slip from t_v on takes mu down to the reference\n"
              "event's trough (match.*), or at --max-duration. With --modulus (a probe-modulus result of\n"
              "the same checkpoint) it prints and stores the strain eps = A F / sqrt(K / rho).\n"
              "Writes the end state (--out) and the series (--series), both with /gouge/perturbation.\n"
              "A null-ensemble member (--amplitude 0 --null.jitter 1e-12 --null.seed N) displaces the\n"
              "gouge by round-off-sized random amounts instead, to measure the noise floor.");
  ShearSettings settings;
  VibrationSettings vibration;
  SlipMatchSettings match;
  ShearFiles files;
  std::string modulus;
  double max_duration = 0.0, null_jitter = 0.0, start_fraction = -1.0;
  long null_seed = 1;
  bool resume = false;
  auto& s = fe.schema();
  settings.register_keys(s);
  vibration.register_keys(s);
  match.register_keys(s);
  register_shear_files(s, files, settings.output);
  s.add_input("modulus", &modulus, "probe-modulus result of --in (its K and rho give the strain)");
  s.add("vibration.start_fraction", &start_fraction,
        "start the vibration at this fraction of the reference event's stick phase (from /gouge/stick) instead of "
        "vibration.start; < 0: not used",
        Range{-1.0, 1.0}, false);
  s.add("max-duration", &max_duration,
        "longest run (t0); 0: twice the reference's remaining stick time plus the vibration, at least 1",
        Range::non_negative(), false);
  s.add("null.jitter", &null_jitter, "null-ensemble member: random gouge displacements up to this (L0)",
        Range{0.0, 1e-3}, false);
  s.add("null.seed", &null_seed, "seed of the null-ensemble displacements", Range{0, 9e18}, false);
  s.add("resume", &resume, "continue from OUT.restart.h5 if it was written by this very command", false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (files.in.empty()) throw UsageError("--in is required");
    if (files.out.empty()) throw UsageError("--out is required");
    if (files.series.empty()) throw UsageError("--series is required (it holds the slip time clock-advance reads)");
    LoadedCheckpoint loaded = load_configured(inv, files.in);
    if (inv.stop_after_print_config()) return;
    if (loaded.state.particles.find_group(vibration.group) < 0)
      throw Error(files.in + ": no group '" + vibration.group + "' to vibrate (not a gouge scene?)");
    if (loaded.state.particles.find_group(settings.drive.group) < 0)
      throw Error(files.in + ": no drive group '" + settings.drive.group + "'");

    PerturbationRecord record;
    {
      const h5::File f = h5::File::open_read(files.in);
      record.reference = read_stick_metadata(f);
    }
    record.start_checkpoint = files.in;
    record.start_time = loaded.state.time;
    if (start_fraction >= 0.0 && vibration.start >= 0.0)
      throw UsageError("give vibration.start or vibration.start_fraction, not both");
    if (start_fraction >= 0.0 && !record.reference)
      throw UsageError(files.in + ": vibration.start_fraction needs the stick-phase metadata /gouge/stick");
    const double t_v = start_fraction >= 0.0
                           ? record.reference->stick_start +
                                 start_fraction * (record.reference->slip_onset - record.reference->stick_start)
                           : vibration.start >= 0.0 ? vibration.start : record.start_time;
    if (t_v < record.start_time)
      throw UsageError("vibration.start " + format_double(t_v) + " is before the checkpoint's time " +
                       format_double(record.start_time));
    if (max_duration == 0.0) {
      const double remaining = record.reference ? record.reference->slip_onset - record.start_time : 0.0;
      max_duration = std::max(1.0, 2.0 * std::max(remaining, 0.0) + (t_v - record.start_time) + vibration.duration);
    }
    if (t_v + vibration.duration > record.start_time + max_duration)
      throw UsageError("the vibration ends at t = " + format_double(t_v + vibration.duration) +
                       ", after the run's end at " + format_double(record.start_time + max_duration) +
                       " (--max-duration " + format_double(max_duration) + ")");
    record.match = match_for(record.reference, match, t_v, files.in);
    if (null_jitter > 0) jitter_group(loaded.state, groups::kGouge, null_jitter, null_seed);

    const State start_state = loaded.state;  // the row's rest positions and the amplitude limit
    ShearSession session(inv, s, std::move(loaded), settings, files, max_duration, resume);
    const double dt = session.sim().dt();
    const double steps_per_period = 1.0 / (vibration.frequency * dt);
    if (steps_per_period < 20)
      throw UsageError("frequency " + format_double(vibration.frequency) + " leaves " + format_double(steps_per_period) +
                       " time steps per period (at least 20 needed): at dt " + format_double(dt) + " at most " +
                       format_double(1.0 / (20 * dt)) + " Hz");
    if (vibration.envelope == "flat" && std::abs(std::sin(2 * M_PI * vibration.frequency * vibration.duration)) > 1e-9)
      throw UsageError("a flat envelope must hold a whole number of half periods (F D = " +
                       format_double(vibration.frequency * vibration.duration) + "), or the row jumps back at its end");
    VibrationSettings v = vibration;
    v.start = t_v;
    BoundaryVibration shaker(v, start_state, t_v);
    const double limit = shaker.amplitude_limit(start_state);
    if (vibration.amplitude > limit)
      throw UsageError("amplitude " + format_double(vibration.amplitude) + " would push the vibrated row into its neighbours " +
                       "beyond guard.max_overlap: at most " + format_double(limit));
    session.add_controller(shaker, false);  // an input from another perturbed run: its vibration is not ours

    record.start_sha256 = session.provenance().parents.front().sha256;
    record.amplitude = vibration.amplitude;
    record.frequency = vibration.frequency;
    record.duration = vibration.duration;
    record.vibration_start = t_v;
    record.taper = vibration.taper;
    record.direction = vibration.direction;
    record.envelope = vibration.envelope;
    record.group = vibration.group;
    record.mean_diameter = session.probe().mean_diameter();
    record.null_jitter = null_jitter;
    record.null_seed = null_seed;
    record.dt = dt;
    if (!modulus.empty()) {
      const LayerElasticity e = read_layer_elasticity(modulus, record.start_sha256);
      record.bulk_modulus = e.bulk_modulus;
      record.density = e.density;
      record.sound_speed = e.sound_speed();
      record.wavelength = e.wavelength(vibration.frequency);
      record.strain = e.strain(vibration.amplitude, vibration.frequency);
    }
    session.add_part(record);
    const SlipMatch rule = record.match;
    session.stop_when([rule](const SlipEvent& e) { return rule.matches(e); }, "slip");

    if (!inv.quiet()) {
      std::fprintf(stderr, "vibration: A %g L0 at %g Hz along %s, %s envelope, t = %g..%g (%.0f steps per period)\n",
                   vibration.amplitude, vibration.frequency, vibration.direction.c_str(), vibration.envelope.c_str(),
                   t_v, t_v + vibration.duration, steps_per_period);
      std::fprintf(stderr, "stops at the first slip from t = %g on that takes mu to %.4f or below, or at t = %g\n",
                   rule.after, rule.mu_level, record.start_time + max_duration);
    }
    const auto start = std::chrono::steady_clock::now();
    ShearRunResult result = session.run(!inv.quiet());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    record.slip = rule.first(result.events);
    record.stop_reason = result.stop_reason;
    session.write_outputs(result, [&](const h5::File& f) { record.write(f); });

    session.print_report(result, seconds);
    if (std::isfinite(record.strain))
      std::printf("strain: %.4g (K %.4g, rho %.4g, c %.4g L0/t0, wavelength %.4g L0 = %.3g mean grain diameters)\n",
                  record.strain, record.bulk_modulus, record.density, record.sound_speed, record.wavelength,
                  record.wavelength / record.mean_diameter);
    if (record.slip) {
      std::printf("slip: onset %.4f, end %.4f, mu %.4f -> %.4f\n", record.slip->t_start, record.slip->t_end,
                  record.slip->mu_start, record.slip->mu_end);
      if (record.reference)
        std::printf("against the reference event (onset %.4f, recurrence %.4f): clock advance %.4f\n",
                    record.reference->slip_onset, record.reference->recurrence_interval(),
                    (record.reference->slip_onset - record.slip->t_start) / record.reference->recurrence_interval());
    } else {
      std::printf("slip: none by t = %g\n", session.sim().state().time);
    }
  });
}
