#include "protocol/free_run.hpp"

#include <cstdio>

#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "config/units.hpp"
#include "core/error.hpp"
#include "protocol/run_report.hpp"

namespace gouge {

SystemSample SystemSample::of(const Simulation& sim) {
  const State& s = sim.state();
  const Particles& p = s.particles;
  const EnergyBudget e = sim.energy();
  SystemSample out;
  out.translational_ke = e.kinetic_translational;
  out.rotational_ke = e.kinetic_rotational;
  out.total_energy = e.total();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_kinematic(static_cast<Index>(i))) continue;
    const Vec3 unwrapped = p.position[i] + p.image[i].cast<double>().cwiseProduct(s.box.edges);
    const Vec3 linear = p.mass[i] * p.velocity[i];
    out.momentum += linear;
    out.angular_momentum += unwrapped.cross(linear) + p.inertia[i] * p.angular_velocity[i];
  }
  // Counted on the walk itself (a list of samples only to take its length cost 5 % of a dense
  // run), on the team: the walk was 2.5 % of a dense run, serial.
  out.contacts = static_cast<double>(sim.touching_count());
  sim.for_each_wall_touching([&](const WallContactView&) { out.wall_contacts += 1; });
  return out;
}

const std::vector<SystemSample::Column>& SystemSample::columns() {
  using namespace units::symbol;
  static const std::vector<Column> list = {
      {{"kinetic_energy", kEnergy, "sum of m v^2 / 2 + I w^2 / 2 over the moving spheres"},
       [](const SystemSample& s) { return s.translational_ke + s.rotational_ke; }},
      {{"translational_kinetic_energy", kEnergy, "sum of m v^2 / 2 over the moving spheres"},
       [](const SystemSample& s) { return s.translational_ke; }},
      {{"rotational_kinetic_energy", kEnergy, "sum of I w^2 / 2 over the moving spheres"},
       [](const SystemSample& s) { return s.rotational_ke; }},
      {{"total_energy", kEnergy, "kinetic plus elastic (contacts, bonds) plus gravitational energy"},
       [](const SystemSample& s) { return s.total_energy; }},
      {{"momentum_x", kMomentum, "sum of m v_x"}, [](const SystemSample& s) { return s.momentum[0]; }},
      {{"momentum_y", kMomentum, "sum of m v_y"}, [](const SystemSample& s) { return s.momentum[1]; }},
      {{"momentum_z", kMomentum, "sum of m v_z"}, [](const SystemSample& s) { return s.momentum[2]; }},
      {{"angular_momentum_x", kAngularMomentum, "sum of (x m v + I w)_x about the origin (unwrapped x)"},
       [](const SystemSample& s) { return s.angular_momentum[0]; }},
      {{"angular_momentum_y", kAngularMomentum, "sum of (x m v + I w)_y about the origin (unwrapped x)"},
       [](const SystemSample& s) { return s.angular_momentum[1]; }},
      {{"angular_momentum_z", kAngularMomentum, "sum of (x m v + I w)_z about the origin (unwrapped x)"},
       [](const SystemSample& s) { return s.angular_momentum[2]; }},
      {{"contacts", "", "touching sphere pairs"}, [](const SystemSample& s) { return s.contacts; }},
      {{"wall_contacts", "", "spheres touching a wall"}, [](const SystemSample& s) { return s.wall_contacts; }},
  };
  return list;
}

std::vector<SeriesColumn> SystemSample::declared_columns() {
  std::vector<SeriesColumn> out;
  for (const auto& c : columns()) out.push_back(c.declared);
  return out;
}

std::vector<double> SystemSample::values() const {
  std::vector<double> out;
  for (const auto& c : columns()) out.push_back(c.value(*this));
  return out;
}

FreeRun::FreeRun(Invocation& inv, const ConfigSchema& schema, LoadedCheckpoint loaded, const ShearSettings& settings,
                 ShearFiles files, double run_time, long steps, bool resume)
    : files_(std::move(files)),
      output_(settings.output),
      provenance_(inv.provenance()),
      parameters_(schema.persistent_values()),
      series_(SystemSample::declared_columns()),
      time_step_(0.0) {
  // What only a sheared layer has: no silent drop of an output the user asked for.
  if (output_.stick_fraction > 0)
    throw UsageError("output.stick_fraction: " + files_.in + " is integrated in free mode (no group '" +
                     settings.drive.group + "' driven), which has no stick phases");
  if (output_.stop_after_events > 0)
    throw UsageError("output.stop_after_events: " + files_.in + " is integrated in free mode (no group '" +
                     settings.drive.group + "' driven), which detects no slips");
  require_restarts_for_resume(resume, output_);
  provenance_.add_parent(files_.in);
  RunStart start = start_run(std::move(loaded.state), settings.config, files_.in, files_.out, provenance_, run_time,
                             steps, resume, "--duration");
  sim_ = std::move(start.sim);
  plan_ = start.plan;
  state_file_ = start.state_file;
  resumed_ = start.resumed;
  if (resumed_) {
    const h5::File f = h5::File::open_read(state_file_);
    series_.take_rows_of(TimeSeries::read_observables(f, state_file_), state_file_);
  }
  time_step_.dt = sim_->dt();
  first_step_of_process_ = sim_->state().step;
}

void FreeRun::write_state(const std::string& path) const {
  write_checkpoint(path, sim_->snapshot(), parameters_, provenance_, parts());
}

void FreeRun::write_restart() const {
  RunRecord run;
  run.plan = plan_;
  run.series = &series_;
  std::vector<const CheckpointPart*> ps = parts();
  ps.push_back(&run);
  write_checkpoint(restart_path(files_.out), sim_->snapshot(), parameters_, provenance_, ps);
}

FreeRunResult FreeRun::run(bool show_progress) {
  FreeRunResult result;
  const RemoveIfFailed cleanup(result.written);
  Simulation& sim = *sim_;
  const double dt = sim.dt();
  // k counts steps from the start of the run (not of this process), as in a shearing run.
  const std::int64_t total = plan_.end_step - plan_.first_step;
  const std::int64_t resumed_at = sim.state().step - plan_.first_step;
  const std::int64_t sample_every = steps_of(output_.series_every, dt, "output.series_every");
  const CheckpointSchedule schedule(output_, dt, sim.state().time, resumed_at, total);
  const std::string stem = output_stem(files_.out);
  install_stop_handlers();
  if (resumed_ && show_progress)
    std::fprintf(stderr, "resuming from %s at t = %g\n", state_file_.c_str(), sim.state().time);
  Progress progress(show_progress, plan_.first_step, plan_.end_step);
  double kinetic = 0.0;
  auto record = [&] {
    const SystemSample s = SystemSample::of(sim);
    series_.add(sim.state().step, sim.state().time, s.values());
    kinetic = s.translational_ke + s.rotational_ke;
  };
  if (!resumed_) record();
  for (std::int64_t k = resumed_at + 1; k <= total; ++k) {
    if (stop_requested()) {
      progress.finish();
      if (schedule.writes_restarts()) write_restart();  // so that --resume continues from here
      throw Interrupted(stop_signal());
    }
    sim.step();
    if (k % sample_every == 0) record();
    if (schedule.restart_due(k)) write_restart();
    for (const std::string& path : schedule.due(k, sim.state().time, stem)) {
      write_state(path);
      result.written.push_back(path);
    }
    progress.update(sim.state().step, sim.state().time, "kinetic_energy", kinetic);
  }
  progress.finish();
  return result;
}

void FreeRun::write_outputs(const FreeRunResult& result) const {
  const RemoveIfFailed cleanup(result.written);  // the run's checkpoints go with the end state
  // All outputs of a command appear together or not at all (as ShearSession::write_outputs).
  PendingOutputs out;
  add_checkpoint(out, files_.out, sim_->snapshot(), parameters_, provenance_, parts());
  if (!files_.series.empty()) series_.add_to(out, files_.series, provenance_);
  out.publish();
}

void FreeRun::print_report(const FreeRunResult& result, double seconds) const {
  const Simulation& sim = *sim_;
  const std::int64_t n = sim.state().step - first_step_of_process_;
  const StepDiagnostics& d = sim.diagnostics();
  const auto mean_ms = [](double s, std::int64_t count) { return count ? 1e3 * s / static_cast<double>(count) : 0.0; };
  std::printf("integrated %lld steps of %zu particles in %.3f s: %.4g particle-steps/s (dt %g, %lld neighbour builds "
              "of %.3g ms, %lld refreshes of %.3g ms, %lld sorts of %.3g ms)\n",
              static_cast<long long>(n), sim.state().particles.size(), seconds,
              n * double(sim.state().particles.size()) / seconds, sim.dt(), static_cast<long long>(d.neighbor_builds),
              mean_ms(d.build_seconds, d.neighbor_builds), static_cast<long long>(d.neighbor_refreshes),
              mean_ms(d.refresh_seconds, d.neighbor_refreshes),
              static_cast<long long>(d.sorts), mean_ms(d.sort_seconds, d.sorts));
  print_team_report(d, n);
  if (series_.rows() > 0) {
    const auto& e = series_.column("total_energy");
    std::printf("total energy: %.6g at t = %g, %.6g at t = %g (%zu samples)\n", e.front(), series_.time.front(),
                e.back(), series_.time.back(), series_.rows());
  }
  for (const auto& w : result.written) std::printf("wrote %s\n", w.c_str());
}

}  // namespace gouge
