#include "protocol/compaction.hpp"

#include <cmath>

#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"
#include "engine/simulation.hpp"
#include "protocol/run_plan.hpp"

namespace gouge {

void CompactionSettings::register_keys(ConfigSchema& s) {
  s.add("pack.damping", &damping, "background damping of all moving particles while compacting", Range::non_negative(),
        false);
  s.add("pack.max_duration", &max_duration, "give up compacting after this time", Range::positive(), false);
  s.add("pack.stress_tolerance", &stress_tolerance, "at rest: relative normal-stress error below this",
        Range::positive(), false);
  s.add("pack.speed_tolerance", &speed_tolerance, "at rest: rms gouge speed below this", Range::positive(), false);
  s.add("pack.approach_speed", &approach_speed, "speed of the driving block until it meets the gouge",
        Range::positive(), false);
  s.add("pack.friction", &friction,
        "friction coefficient while compacting (denser packings with less); < 0 keeps contact.mu_*", Range{-1.0, 10.0},
        false);
  s.add("pack.check_every", &check_every, "interval of the at-rest test", Range::positive(), false);
}

namespace {

// What shear would refuse in the built scene with the stored configuration, refused here
// instead: the compaction runs with its own damping, so its engine does not see them, and the
// packed state would be written only for every later tool to refuse it.
void check_stored_physics(const State& built, const SimConfig& config, const GougeSceneSettings& scene) {
  const std::string unknown = built.particles.find_groups(config.damping.groups).unknown;
  if (!unknown.empty()) {
    std::string known;
    for (const auto& g : built.particles.group_names) known += (known.empty() ? "" : ", ") + g;
    throw UsageError("damping.groups names group '" + unknown + "', which the gouge scene does not have (" + known + ")");
  }
  const double cut = contact_cutoff(built.particles, config.neighbor.skin);
  const char* keys[3] = {"scene.lx", nullptr, "scene.lz"};
  const double asked[3] = {scene.lx, 0.0, scene.lz};
  for (int a : {0, 2})
    if (built.box.edges[a] <= 2.0 * cut)
      throw UsageError(std::string(keys[a]) + " = " + format_double(asked[a]) + " gives a periodic box edge of " +
                       format_double(built.box.edges[a]) + " (whole lattice cells of 2 scene.block_radius), not longer "
                       "than twice the contact cutoff " + format_double(cut) + " (2 x the largest radius + neighbor.skin)");
}

}  // namespace

CompactedLayer compact_layer(BuiltScene built, const SimConfig& config, const GougeSceneSettings& scene,
                             const DriveSettings& drive, const CompactionSettings& c, bool show_progress) {
  check_stored_physics(built.state, config, scene);
  built.state.config = config;
  built.state.config.damping.viscous = c.damping;
  built.state.config.damping.groups = "";  // every moving particle: the blocks ring otherwise
  if (c.friction >= 0.0) {
    built.state.config.contact.mu_static = c.friction;
    built.state.config.contact.mu_dynamic = c.friction;
  }
  Simulation sim(std::move(built.state));

  DriveSettings packing = drive;
  packing.mode = "off";
  packing.servo = true;
  packing.approach_speed = c.approach_speed;
  ShearDrive servo(packing, sim.state());
  LayerProbe probe(sim.state(), scene);
  const TrackedRows gouge = group_rows(sim.state().particles, groups::kGouge);

  const std::int64_t check = steps_of(c.check_every, sim.dt(), "pack.check_every");
  const std::int64_t last = steps_for(c.max_duration, sim.dt(), "pack.max_duration");
  Progress progress(show_progress, 0, last);
  install_stop_handlers();
  int calm_checks = 0;
  double error = 1.0, rms_speed = 0.0;
  std::int64_t k = 0;
  for (; k < last && calm_checks < 3; ++k) {
    if (stop_requested()) throw Interrupted(stop_signal());
    servo.before_step(sim);
    sim.step();
    if ((k + 1) % check) continue;
    double v2 = 0.0;
    const Particles& p = sim.state().particles;
    for (Index i : gouge.rows(p)) v2 += p.velocity[i].squaredNorm();
    rms_speed = std::sqrt(v2 / gouge.size());
    error = std::abs(servo.normal_stress() - drive.normal_stress) / drive.normal_stress;
    calm_checks = (error < c.stress_tolerance && rms_speed < c.speed_tolerance) ? calm_checks + 1 : 0;
    progress.update(sim.state().step, sim.state().time, "stress_error", error);
  }
  progress.finish();
  if (calm_checks < 3)
    throw Error("the layer did not come to rest within pack.max_duration = " + format_double(c.max_duration) +
                " (stress error " + format_double(error) + ", rms speed " + format_double(rms_speed) + ")");

  CompactedLayer out;
  out.sample = probe.sample(sim, servo, 0.0);
  out.overlaps = overlap_stats(sim);
  out.steps = k;
  out.dt = sim.dt();
  out.gouge_spheres = gouge.size();
  out.state = sim.snapshot();
  out.state.step = 0;  // shearing starts its own clock
  out.state.time = 0.0;
  for (Index i : servo.members(out.state.particles)) out.state.particles.velocity[i] = Vec3::Zero();
  // The stored physics is the user's, not the compaction's damping and friction.
  out.state.config = config;
  return out;
}

}  // namespace gouge
