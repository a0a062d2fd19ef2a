// perturb: continues a stick-phase checkpoint exactly as shear would and shakes the substrate's
// base row for a while (the boundary vibration); stops once the slip of the reference event
// (or an earlier one that does what it does) has happened.
#include <chrono>
#include <cmath>
#include <cstdio>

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
  PerturbSettings perturb;
  ShearFiles files;
  std::string modulus;
  bool resume = false;
  auto& s = fe.schema();
  settings.register_keys(s);
  perturb.register_keys(s);
  register_shear_files(s, files, settings.output);
  s.add_input("modulus", &modulus, "probe-modulus result of --in (its K and rho give the strain)");
  s.add("resume", &resume, "continue from OUT.restart.h5 if it was written by this very command", false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (files.in.empty()) throw UsageError("--in is required");
    if (files.out.empty()) throw UsageError("--out is required");
    if (files.series.empty()) throw UsageError("--series is required (it holds the slip time clock-advance reads)");
    LoadedCheckpoint loaded = load_configured(inv, files.in);
    if (inv.stop_after_print_config()) return;
    const VibrationSettings& vibration = perturb.vibration;
    if (loaded.state.particles.find_group(vibration.group) < 0)
      throw Error(files.in + ": no group '" + vibration.group + "' to vibrate (not a gouge scene?)");
    if (loaded.state.particles.find_group(settings.drive.group) < 0)
      throw Error(files.in + ": no drive group '" + settings.drive.group + "'");

    PerturbationPlan plan = plan_perturbation(perturb, files.in, loaded.state);
    PerturbationRecord& record = plan.record;
    const double t_v = plan.vibration_start();
    if (perturb.null_jitter > 0) jitter_group(loaded.state, groups::kGouge, perturb.null_jitter, perturb.null_seed);

    const State start_state = loaded.state;  // the row's rest positions and the amplitude limit
    ShearSession session(inv, s, std::move(loaded), settings, files, plan.max_duration, resume);
    record.dt = session.sim().dt();
    VibrationSettings v = vibration;
    v.start = t_v;
    BoundaryVibration shaker(v, start_state, t_v);
    check_vibration(vibration, record.dt, shaker.amplitude_limit(start_state));
    session.add_controller(shaker, false);  // an input from another perturbed run: its vibration is not ours

    record.start_sha256 = session.provenance().parents.front().sha256;
    // From the input, which a run and its resumption share (the probe's state may be a restart's).
    record.mean_diameter = session.probe().totals(start_state).mean_diameter;
    if (!modulus.empty()) record_strain(record, read_layer_elasticity(modulus, record.start_sha256));
    session.add_part(record);
    const SlipMatch rule = record.match;
    session.stop_when([rule](const SlipEvent& e) { return rule.matches(e); }, "slip");

    if (!inv.quiet()) {
      std::fprintf(stderr, "vibration: A %g L0 at %g Hz along %s, %s envelope, t = %g..%g (%.0f steps per period)\n",
                   vibration.amplitude, vibration.frequency, vibration.direction.c_str(), vibration.envelope.c_str(),
                   t_v, t_v + vibration.duration, 1.0 / (vibration.frequency * record.dt));
      std::fprintf(stderr, "stops at the first slip from t = %g on that takes mu to %.4f or below, or at t = %g\n",
                   rule.after, rule.mu_level, record.start_time + plan.max_duration);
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
