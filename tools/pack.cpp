// pack: builds the three-layer gouge scene and compacts it under the normal stress.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "analysis/layer_observables.hpp"
#include "analysis/slip_events.hpp"
#include "cli/frontend.hpp"
#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"
#include "drive/shear_drive.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "scene/gouge_scene.hpp"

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
  std::string out;
  long seed = 1;
  double pack_damping = 50.0, max_duration = 20.0, stress_tolerance = 0.01, speed_tolerance = 2e-3,
         approach_speed = 5.0, check_every = 0.01, pack_friction = -1.0;
  auto& s = fe.schema();
  config.register_keys(s);
  scene.register_keys(s);
  drive.register_keys(s);
  slip.register_keys(s);
  s.add_output("out", &out, "output checkpoint (HDF5), with its sidecar OUT.xdmf", xdmf_sidecar_of);
  s.add("seed", &seed, "random seed of the scene", Range{0, 9.2e18}, false);
  s.add("pack.damping", &pack_damping, "background damping of all moving particles while compacting", Range::non_negative(), false);
  s.add("pack.max_duration", &max_duration, "give up compacting after this time", Range::positive(), false);
  s.add("pack.stress_tolerance", &stress_tolerance, "at rest: relative normal-stress error below this",
        Range::positive(), false);
  s.add("pack.speed_tolerance", &speed_tolerance, "at rest: rms gouge speed below this", Range::positive(), false);
  s.add("pack.approach_speed", &approach_speed, "speed of the driving block until it meets the gouge",
        Range::positive(), false);
  s.add("pack.friction", &pack_friction,
        "friction coefficient while compacting (denser packings with less); < 0 keeps contact.mu_*", Range{-1.0, 10.0},
        false);
  s.add("pack.check_every", &check_every, "interval of the at-rest test", Range::positive(), false);

  return fe.main(argc, argv, [&](Invocation& inv) {
    if (inv.stop_after_print_config()) return;
    if (out.empty()) throw UsageError("--out is required");
    BuiltScene built = build_gouge_scene(scene, static_cast<std::uint64_t>(seed));
    built.state.config = config;
    built.state.config.damping.viscous = pack_damping;
    built.state.config.damping.groups = "";  // every moving particle: blocks ring otherwise
    if (pack_friction >= 0.0) {
      built.state.config.contact.mu_static = pack_friction;
      built.state.config.contact.mu_dynamic = pack_friction;
    }
    Simulation sim(std::move(built.state));

    DriveSettings packing = drive;
    packing.mode = "off";
    packing.servo = true;
    packing.approach_speed = approach_speed;
    ShearDrive servo(packing, sim.state());
    LayerProbe probe(sim.state(), scene);
    const std::vector<Index> gouge_members = group_members(sim.state().particles, groups::kGouge);

    const std::int64_t check = std::max<std::int64_t>(1, std::llround(check_every / sim.dt()));
    const std::int64_t last = std::llround(max_duration / sim.dt());
    Progress progress(!inv.quiet(), 0, last);
    install_stop_handlers();
    int calm_checks = 0;
    double error = 1.0, rms_speed = 0.0;
    std::int64_t k = 0;
    for (; k < last && calm_checks < 3; ++k) {
      if (stop_requested()) throw Error("interrupted while compacting; no output written");
      servo.before_step(sim);
      sim.step();
      if ((k + 1) % check) continue;
      double v2 = 0.0;
      for (Index i : gouge_members) v2 += sim.state().particles.velocity[i].squaredNorm();
      rms_speed = std::sqrt(v2 / gouge_members.size());
      error = std::abs(servo.normal_stress() - drive.normal_stress) / drive.normal_stress;
      calm_checks = (error < stress_tolerance && rms_speed < speed_tolerance) ? calm_checks + 1 : 0;
      progress.update(sim.state().step, sim.state().time, "stress_error", error);
    }
    progress.finish();
    if (calm_checks < 3)
      throw Error("the layer did not come to rest within pack.max_duration = " + format_double(max_duration) +
                  " (stress error " + format_double(error) + ", rms speed " + format_double(rms_speed) + ")");

    const LayerSample sample = probe.sample(sim, servo, 0.0);
    const OverlapStats overlaps = overlap_stats(sim);
    State result = sim.snapshot();
    result.step = 0;  // shearing starts its own clock
    result.time = 0.0;
    for (Index i : servo.members()) result.particles.velocity[i] = Vec3::Zero();
    Provenance prov = inv.provenance();
    prov.seed = std::to_string(seed);
    const TimeStepRecord step_record(sim.dt());
    write_checkpoint(out, result, s.persistent_values(), prov, {&step_record});
    std::printf("particles: %zu (gouge %zu)\nbox: %g x %g x %g\ncompaction time: %g (%lld steps, dt %g)\n",
                result.particles.size(), gouge_members.size(), result.box.edges[0], result.box.edges[1],
                result.box.edges[2], k * sim.dt(), static_cast<long long>(k), sim.dt());
    std::printf("normal stress: %g (target %g)\nlayer thickness: %g\npacking fraction: %.4f\n", sample.normal_stress,
                drive.normal_stress, sample.thickness, sample.packing_fraction);
    std::printf("coordination number: %.3f\noverlap / smaller radius: mean %.3g, max %.3g over %ld contacts\n",
                sample.coordination, overlaps.mean_fraction, overlaps.max_fraction, overlaps.contacts);
  });
}
