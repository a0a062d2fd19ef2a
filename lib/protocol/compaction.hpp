// The compaction protocol of `pack`: the built gouge scene is pressed under the servo's normal
// stress, with background damping on every moving sphere (the blocks ring otherwise) and an
// optional lower friction (denser packings), until the stress error and the rms gouge speed
// stay below their tolerances for three checks in a row.
#pragma once
#include <cstdint>

#include "analysis/layer_observables.hpp"
#include "config/schema.hpp"
#include "config/sim_config.hpp"
#include "drive/shear_drive.hpp"
#include "engine/state.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

struct CompactionSettings {
  double damping = 50.0;            // background damping of every moving sphere while compacting
  double max_duration = 20.0;       // give up after this time
  double stress_tolerance = 0.01;   // at rest: relative normal-stress error below this
  double speed_tolerance = 2e-3;    // and rms gouge speed below this
  double approach_speed = 5.0;      // of the driving block until it meets the gouge
  double check_every = 0.01;        // interval of the at-rest test
  double friction = -1.0;           // < 0 keeps contact.mu_*
  void register_keys(ConfigSchema& schema);
};

struct CompactedLayer {
  State state;           // at rest, clock at 0, the driving block's velocity zeroed
  LayerSample sample;    // stress, thickness, packing fraction, coordination at the end
  OverlapStats overlaps;
  std::int64_t steps = 0;
  double dt = 0;
  std::size_t gouge_spheres = 0;
};

// `config`: the physics the packed state is stored with (the compaction's damping and friction
// are its own, not stored). Throws Error when the layer is not at rest by max_duration and
// Interrupted on SIGINT/SIGTERM (nothing written either way).
CompactedLayer compact_layer(BuiltScene built, const SimConfig& config, const GougeSceneSettings& scene,
                             const DriveSettings& drive, const CompactionSettings& settings, bool show_progress);

}  // namespace gouge
