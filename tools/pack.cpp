// pack: builds the three-layer gouge scene and compacts it under the normal stress.
#include <cstdio>

#include "analysis/slip_events.hpp"
#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "protocol/compaction.hpp"

using namespace gouge;

int main(int argc, char** argv) {
  Frontend fe("pack",
              "Builds the gouge scene described by --config (substrate block, gouge, driving block;\n"
              "periodic in X and Z), compacts it under servo.normal_stress with the servo on the\n"
              "driving block until it is at rest, reports packing fraction, coordination number and\n"
              "overlaps, and writes the state (--out) ready for shear.");
  SimConfig config;
  GougeSceneSettings scene;
  DriveSettings drive;
  SlipSettings slip;
  CompactionSettings compaction;
  std::string out;
  long seed = 1;
  auto& s = fe.schema();
  config.register_keys(s);
  scene.register_keys(s);
  drive.register_keys(s);
  slip.register_keys(s);
  compaction.register_keys(s);
  s.add_output("out", &out, "output checkpoint (HDF5), with its sidecar OUT.xdmf", xdmf_sidecar_of);
  s.add("seed", &seed, "random seed of the scene", Range{0, 9.2e18}, false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (inv.stop_after_print_config()) return;
    if (out.empty()) throw UsageError("--out is required");
    inv.check_rules();  // e.g. contact.mu_dynamic above contact.mu_static, stored for shear
    const CompactedLayer layer = compact_layer(build_gouge_scene(scene, static_cast<std::uint64_t>(seed)), config,
                                               scene, drive, compaction, !inv.quiet());
    Provenance prov = inv.provenance();
    prov.seed = std::to_string(seed);
    const TimeStepRecord step_record(layer.dt);
    write_checkpoint(out, layer.state, s.persistent_values(), prov, {&step_record});
    const State& r = layer.state;
    std::printf("particles: %zu (gouge %zu)\nbox: %g x %g x %g\ncompaction time: %g (%lld steps, dt %g)\n",
                r.particles.size(), layer.gouge_spheres, r.box.edges[0], r.box.edges[1], r.box.edges[2],
                layer.steps * layer.dt, static_cast<long long>(layer.steps), layer.dt);
    std::printf("normal stress: %g (target %g)\nlayer thickness: %g\npacking fraction: %.4f\n",
                layer.sample.normal_stress, drive.normal_stress, layer.sample.thickness,
                layer.sample.packing_fraction);
    std::printf("coordination number: %.3f\noverlap / smaller radius: mean %.3g, max %.3g over %ld contacts\n",
                layer.sample.coordination, layer.overlaps.mean_fraction, layer.overlaps.max_fraction,
                layer.overlaps.contacts);
  });
}
