// Every configuration key the tools accept (pack, shear, probe-modulus), registered on one
// schema, so the fuzz targets take any INI file or command line a tool takes. The shared
// groups come from the library; the few tool-local keys mirror tools/*.cpp.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "analysis/layer_observables.hpp"
#include "analysis/slip_events.hpp"
#include "config/schema.hpp"
#include "config/sim_config.hpp"
#include "drive/shear_drive.hpp"
#include "protocol/modulus_probe.hpp"
#include "protocol/shear_protocol.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge::fuzz {

struct ToolKeys {
  SimConfig config;
  GougeSceneSettings scene;
  DriveSettings drive;
  SlipSettings slip;
  LayerLoadSettings load;
  ShearOutputSettings output;
  ModulusProbeSettings probe;
  std::string in, out, series;
  double duration = 0.0;
  long steps = 0, seed = 1;
  double pack_damping = 50.0, pack_max_duration = 20.0, pack_stress_tolerance = 0.01,
         pack_speed_tolerance = 2e-3, pack_approach_speed = 5.0, pack_check_every = 0.01, pack_friction = -1.0;

  void register_all(ConfigSchema& s) {
    config.register_keys(s);
    scene.register_keys(s);
    drive.register_keys(s);
    slip.register_keys(s);
    load.register_keys(s);
    output.register_keys(s);
    probe.register_keys(s);
    s.add("in", &in, "input checkpoint", {}, false);
    s.add("out", &out, "output checkpoint", {}, false);
    s.add("series", &series, "time-series output", {}, false);
    s.add("duration", &duration, "simulated time to run", Range::non_negative(), false);
    s.add("steps", &steps, "number of steps", Range{0, 1e15}, false);
    s.add("seed", &seed, "random seed", Range{0, 9.2e18}, false);
    s.add("pack.damping", &pack_damping, "compaction damping", Range::non_negative(), false);
    s.add("pack.max_duration", &pack_max_duration, "compaction time limit", Range::positive(), false);
    s.add("pack.stress_tolerance", &pack_stress_tolerance, "at-rest stress error", Range::positive(), false);
    s.add("pack.speed_tolerance", &pack_speed_tolerance, "at-rest rms speed", Range::positive(), false);
    s.add("pack.approach_speed", &pack_approach_speed, "approach speed", Range::positive(), false);
    s.add("pack.friction", &pack_friction, "compaction friction", Range{-1.0, 10.0}, false);
    s.add("pack.check_every", &pack_check_every, "at-rest test interval", Range::positive(), false);
    // Two tools registering the same key would make the union ambiguous: stop loudly.
    std::set<std::string> seen;
    for (const auto& e : s.entries())
      if (!seen.insert(e.key).second) {
        std::fprintf(stderr, "fuzz/tool_keys.hpp: key %s registered twice\n", e.key.c_str());
        std::abort();
      }
  }
};

}  // namespace gouge::fuzz
