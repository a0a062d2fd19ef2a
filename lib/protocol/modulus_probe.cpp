#include "protocol/modulus_probe.hpp"

#include <cmath>

#include "analysis/stress.hpp"
#include "cli/progress.hpp"
#include "drive/row_motion.hpp"

namespace gouge {

void ModulusProbeSettings::register_keys(ConfigSchema& s) {
  s.add("probe.relax_steps", &relax_steps, "relaxation steps before and after the strain step", Range{1, 1e9}, false);
  s.add("probe.strain", &strain, "uniaxial compressive strain of the step", Range{0.0, 0.1, true}, false);
  s.add("probe.ramp_time", &ramp_time, "duration of the strain ramp", Range::positive(), false);
}

namespace {

// Runs n steps; averages the gouge stress and thickness over the last fifth of them.
LayerAverages run_and_average(Simulation& sim, RowMotion& row, long n, const std::vector<std::uint8_t>& gouge,
                              const GougeSceneSettings& scene, Progress& progress) {
  LayerAverages avg;
  const long from = n - n / 5;
  long samples = 0;
  const double area = sim.state().box.edges[0] * sim.state().box.edges[2];
  for (long k = 0; k < n; ++k) {
    row.before_step(sim);
    sim.step();
    progress.update(sim.state().step, sim.state().time);
    if (k < from || (n - k) % 10) continue;
    const double h = measure_faces(sim.state(), scene).thickness;
    const Mat3 stress = contact_moment(sim, gouge) / (area * h);
    avg.pressure += pressure(stress);
    avg.sigma_yy += -stress(1, 1);
    avg.thickness += h;
    ++samples;
  }
  avg.pressure /= samples;
  avg.sigma_yy /= samples;
  avg.thickness /= samples;
  return avg;
}

}  // namespace

BulkModulusResult measure_bulk_modulus(Simulation& sim, const GougeSceneSettings& scene,
                                       const ModulusProbeSettings& s, bool show_progress) {
  const Particles& p = sim.state().particles;
  std::vector<std::uint8_t> gouge(p.size(), 0);
  double mass = 0.0;
  for (Index i : group_members(p, groups::kGouge)) {
    gouge[i] = 1;
    mass += p.mass[i];
  }
  RowMotion row(sim.state(), groups::kDriverTop, [](double) { return Vec3::Zero(); });
  const long ramp_steps = std::max<long>(1, std::lround(s.ramp_time / sim.dt()));
  const std::int64_t first = sim.state().step;
  Progress progress(show_progress, first, first + 2 * s.relax_steps + ramp_steps);

  BulkModulusResult r{};
  r.before = run_and_average(sim, row, s.relax_steps, gouge, scene, progress);
  const double speed = s.strain * r.before.thickness / (ramp_steps * sim.dt());
  row.set_profile([speed](double) { return Vec3(0.0, -speed, 0.0); }, sim.state().time);
  for (long k = 0; k < ramp_steps; ++k) {
    row.before_step(sim);
    sim.step();
  }
  row.set_profile([](double) { return Vec3::Zero(); }, sim.state().time);
  r.after = run_and_average(sim, row, s.relax_steps, gouge, scene, progress);
  progress.finish();

  r.strain = (r.before.thickness - r.after.thickness) / r.before.thickness;
  r.bulk_modulus = (r.after.pressure - r.before.pressure) / r.strain;
  r.p_wave_modulus = (r.after.sigma_yy - r.before.sigma_yy) / r.strain;
  const double area = sim.state().box.edges[0] * sim.state().box.edges[2];
  r.density = mass / (area * r.before.thickness);
  r.sound_speed = std::sqrt(std::max(r.bulk_modulus, 0.0) / r.density);
  return r;
}

}  // namespace gouge
