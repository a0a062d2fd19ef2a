// shear: continues a checkpoint under constant normal stress and shear velocity (or, for a
// scene without a driven group, integrates it as it is), writing the end state, a time
// series and checkpoints.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "cli/frontend.hpp"
#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"
#include "protocol/shear_session.hpp"

using namespace gouge;

namespace {

// A scene without the drive group: integrated as it is.
void integrate_free(Invocation& inv, const ConfigSchema& schema, LoadedCheckpoint loaded, const ShearSettings& st,
                    const std::string& in, const std::string& out, double duration, long steps) {
  Simulation sim = simulation_of(std::move(loaded.state), st.config, in);
  Provenance prov = inv.provenance();
  prov.add_parent(in);
  const std::int64_t n = steps > 0 ? steps : steps_for(duration, sim.dt(), "--duration");
  const std::int64_t first = sim.state().step;
  Progress progress(!inv.quiet(), first, first + n);
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t k = 0; k < n; ++k) {
    if (stop_requested()) throw Interrupted(stop_signal());
    sim.step();
    progress.update(sim.state().step, sim.state().time);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.finish();
  std::printf("integrated %lld steps of %zu particles in %.3f s: %.4g particle-steps/s (dt %g, %lld neighbour builds)\n",
              static_cast<long long>(n), sim.state().particles.size(), seconds,
              n * double(sim.state().particles.size()) / seconds, sim.dt(),
              static_cast<long long>(sim.diagnostics().neighbor_builds));
  write_checkpoint(out, sim.snapshot(), schema.persistent_values(), prov);
}

}  // namespace

int main(int argc, char** argv) {
  Frontend fe("shear",
              "Reads a checkpoint (--in) and continues it for --duration: the servo holds\n"
              "servo.normal_stress on the driven row while the drive moves it at drive.velocity in +X.\n"
              "Writes the end state (--out), the time series (--series: time, displacement, stresses,\n"
              "mu, thickness, packing fraction, gouge kinetic energy, coordination number, inertia\n"
              "number), optional checkpoints (output.*) and prints the detected slip events.\n"
              "Free mode: a scene without the drive group, or with drive.mode=off and\n"
              "servo.enabled=false, is integrated as it is.");
  ShearSettings settings;
  ShearFiles files;
  double duration = 0.0;
  long steps = 0;
  bool resume = false;
  auto& s = fe.schema();
  settings.register_keys(s);
  register_shear_files(s, files, settings.output);
  s.add("duration", &duration, "simulated time to run", Range::non_negative(), false);
  s.add("steps", &steps, "number of steps (instead of --duration)", Range{0, 1e15}, false);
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
    if (!driven) return integrate_free(inv, s, std::move(loaded), settings, files.in, files.out, duration, steps);

    ShearSession session(inv, s, std::move(loaded), settings, files, duration, resume, steps);
    const auto start = std::chrono::steady_clock::now();
    const ShearRunResult result = session.run(!inv.quiet());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    session.write_outputs(result);
    session.print_report(result, seconds);
  });
}
