// shear: continues a checkpoint under constant normal stress and shear velocity (or, for a
// scene without a driven group, integrates it as it is), writing the end state, a time
// series and checkpoints.
#include <chrono>

#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "protocol/free_run.hpp"
#include "protocol/shear_session.hpp"

using namespace gouge;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  Frontend fe("shear",
              "Reads a checkpoint (--in) and continues it for --duration: the servo holds\n"
              "servo.normal_stress on the driven row while the drive moves it at drive.velocity in +X.\n"
              "Writes the end state (--out), the time series (--series: time, displacement, stresses,\n"
              "mu, thickness, packing fraction, gouge kinetic energy, coordination number, inertia\n"
              "number, load_lost), optional checkpoints (output.*) and prints the detected slip events.\n"
              "Free mode: a scene without the drive group, or with drive.mode=off and\n"
              "servo.enabled=false, is integrated as it is; its series holds the kinetic energy\n"
              "(translational, rotational), total energy, momentum, angular momentum and contact counts,\n"
              "and the rolling restart, checkpoint times, frames and --resume work as in a shear run.");
  ShearSettings settings;
  ShearFiles files;
  double duration = 0.0;
  long steps = 0;
  bool resume = false;
  auto& s = fe.schema();
  settings.register_keys(s);
  register_shear_files(s, files, settings.output);
  s.add("duration", &duration, "simulated time to run", Range::non_negative(), false);
  s.add("steps", &steps, "number of steps, instead of --duration (0: not used)", Range{0, 1e15}, false);
  // Both at once used to let --steps win silently. 0 is "not used" for either, so that the
  // output of --print-config, which shows both, is a valid --config file.
  s.add_rule({"duration", "steps"}, [&] {
    if (duration > 0 && steps > 0)
      throw UsageError("--duration " + format_double(duration) + " and --steps " + std::to_string(steps) +
                       " both set the run's length: give one of them");
  });
  s.add("resume", &resume,
        "continue from OUT.restart.h5 (output.checkpoint_every) if it was written by this very command (same "
        "--in, duration and settings): the result equals an uninterrupted run's",
        false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (files.in.empty()) throw UsageError("--in is required");
    if (files.out.empty()) throw UsageError("--out is required");
    LoadedCheckpoint loaded = load_configured(inv, files.in);
    if (inv.stop_after_print_config()) return;
    if (!inv.given("duration") && !inv.given("steps")) throw UsageError("give --duration (or --steps)");
    // A drive group asked for by name must exist: silently integrating freely instead would
    // drop the series and the drive the user asked for.
    if (inv.given("drive.group") && loaded.state.particles.find_group(settings.drive.group) < 0)
      throw Error(files.in + ": no group '" + settings.drive.group + "' to drive (--drive.group)");
    const bool driven = loaded.state.particles.find_group(settings.drive.group) >= 0 &&
                        (settings.drive.mode != "off" || settings.drive.servo);
    if (!driven) {
      if (hold_drive_group(loaded.state, settings.drive) > 0 && !inv.quiet())
        std::printf("drive.mode off and no servo: the drive group '%s' is held at rest\n",
                    settings.drive.group.c_str());
      FreeRun run(inv, s, std::move(loaded), settings, files, duration, steps, resume);
      const auto start = std::chrono::steady_clock::now();
      const FreeRunResult result = run.run(!inv.quiet());
      const double seconds = seconds_since(start);
      run.write_outputs(result);
      run.print_report(result, seconds);
      return;
    }
    ShearSession session(inv, s, std::move(loaded), settings, files, duration, resume, steps);
    const auto start = std::chrono::steady_clock::now();
    const ShearRunResult result = session.run(!inv.quiet());
    const double seconds = seconds_since(start);
    session.write_outputs(result);
    session.print_report(result, seconds);
  });
}
