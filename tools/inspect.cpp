// inspect: what a file written by the tools holds (lib/io/inspect.hpp), as text or JSON.
#include <cstdio>

#include "analysis/slip_events.hpp"
#include "cli/frontend.hpp"
#include "config/sim_config.hpp"
#include "core/error.hpp"
#include "drive/shear_drive.hpp"
#include "io/inspect.hpp"
#include "scene/gouge_scene.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  Frontend fe("inspect",
              "Prints what a file written by the tools holds (--in FILE): its kind (checkpoint,\n"
              "restart checkpoint, series, contact network, contact statistics, clock-advance table,\n"
              "modulus probe), step and time, particles per group, box, contacts and bonds, the stored\n"
              "parameters that differ from the built-in defaults, the series and table columns with\n"
              "their units and ranges, the slip events, the probe's quantities and the provenance\n"
              "chain. --json prints the same as JSON. Writes nothing.\n"
              "Usage: inspect FILE [--json]");
  // Every persistent key a checkpoint can hold, at its built-in default.
  SimConfig config;
  GougeSceneSettings scene;
  DriveSettings drive;
  SlipSettings slip;
  ConfigSchema defaults;
  config.register_keys(defaults);
  scene.register_keys(defaults);
  drive.register_keys(defaults);
  slip.register_keys(defaults);
  std::string in;
  bool json = false;
  auto& s = fe.schema();
  s.add_input("in", &in, "file to describe (HDF5); also as the one bare argument: inspect FILE");
  fe.positional("in");
  fe.add_flag("json", &json, "print JSON instead of text");
  return fe.main(argc, argv, [&](Invocation& inv) {
    if (inv.stop_after_print_config()) return;
    if (in.empty()) throw UsageError("--in is required");
    const FileReport r = inspect_file(in, defaults.persistent_values());
    std::fputs((json ? report_json(r) : report_text(r)).c_str(), stdout);
  });
}
