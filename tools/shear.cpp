// shear: continues a checkpoint in time and writes the end state.
#include <cmath>
#include <iostream>

#include "cli/frontend.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  Frontend fe("shear",
              "Reads a checkpoint (--in), integrates it for --duration (or --steps) and writes the\n"
              "end state (--out). A scene without drive or servo is integrated as it is (free mode).");
  SimConfig config;
  std::string in, out;
  double duration = 0.0;
  long steps = 0;
  auto& s = fe.schema();
  config.register_keys(s);
  s.add("in", &in, "input checkpoint (HDF5)", {}, false);
  s.add("out", &out, "output checkpoint (HDF5); written only on success", {}, false);
  s.add("duration", &duration, "simulated time to integrate", Range::non_negative(), false);
  s.add("steps", &steps, "number of steps (instead of --duration)", Range{0, 1e15}, false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (in.empty()) throw UsageError("--in is required");
    if (out.empty()) throw UsageError("--out is required");
    if (in == out) throw UsageError("--out must differ from --in (inputs are never overwritten)");
    LoadedCheckpoint loaded = read_checkpoint(in);
    inv.apply_base(loaded.parameters, in);
    if (inv.stop_after_print_config()) return;
    loaded.state.config = config;
    Simulation sim(std::move(loaded.state));
    const std::int64_t n = steps > 0 ? steps : static_cast<std::int64_t>(std::llround(duration / sim.dt()));
    if (n == 0 && !inv.given("duration") && !inv.given("steps"))
      throw UsageError("give --duration or --steps");
    const std::int64_t first = sim.state().step;
    Progress progress(!inv.quiet(), first, first + n);
    for (std::int64_t k = 0; k < n; ++k) {
      sim.step();
      progress.update(sim.state().step, sim.state().time);
    }
    progress.finish();
    Provenance prov = inv.provenance();
    prov.add_parent(in);
    write_checkpoint(out, sim.snapshot(), s.persistent_values(), prov);
  });
}
