#include "protocol/shear_session.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/layer_observables.hpp"
#include "core/error.hpp"
#include "cli/file_guard.hpp"
#include "protocol/run_report.hpp"

namespace gouge {

void ShearSettings::register_keys(ConfigSchema& s) {
  config.register_keys(s);
  scene.register_keys(s);
  s.carry("scene", "pack");  // the scene is built: its keys come with the checkpoint
  drive.register_keys(s);
  slip.register_keys(s);
  load.register_keys(s);
  output.register_keys(s);
}

std::vector<DerivedOutput> shear_outputs_of(const std::string& out, const ShearOutputSettings& output) {
  std::vector<DerivedOutput> d = xdmf_sidecar_of(out);
  const std::string stem = output_stem(out);
  if (output.checkpoint_every > 0) {
    d.push_back({restart_path(out)});
    d.push_back({stem + ".restart.xdmf"});
  }
  if (output.stick_fraction > 0) d.push_back({stem + ".stick[0-9][0-9]*", true});
  if (!output.checkpoint_times.empty()) d.push_back({stem + ".t*", true});
  if (output.frame_every > 0) d.push_back({stem + ".frame[0-9]*", true});
  return d;
}

void register_shear_files(ConfigSchema& s, ShearFiles& files, const ShearOutputSettings& output) {
  s.add_input("in", &files.in, "input checkpoint (HDF5)", xdmf_sidecar_of);
  s.add_output("out", &files.out, "end state (HDF5); written only on success",
               [&output](const std::string& p) { return shear_outputs_of(p, output); });
  s.add_output("series", &files.series, "time series (HDF5, H5MD observables)");
}

LoadedCheckpoint load_configured(Invocation& inv, const std::string& path) {
  LoadedCheckpoint loaded = read_checkpoint(path);
  inv.apply_base(loaded.parameters, path);
  return loaded;
}

Simulation simulation_of(State state, const SimConfig& config, const std::string& origin) {
  state.config = config;
  try {
    return Simulation(std::move(state));
  } catch (const UsageError&) {
    throw;
  } catch (const Error& e) {
    throw Error(origin + ": " + e.what());  // the scene in the file is at fault: name it
  }
}

RunStart start_run(State state, const SimConfig& config, const std::string& in, const std::string& out,
                   const Provenance& provenance, double run_time, long steps, bool resume, const std::string& what) {
  RunStart r;
  r.sim = std::make_unique<Simulation>(simulation_of(std::move(state), config, in));
  const std::int64_t first = r.sim->state().step;
  if (steps > 0) run_time = steps * r.sim->dt();
  r.plan = RunPlan{first, first + steps_for(run_time, r.sim->dt(), what), run_time, provenance.parents.front().sha256,
                   provenance.config_ini};
  r.state_file = in;
  const std::string restart = restart_path(out);
  if (!resume) return r;
  if (std::optional<RunRecord> stored = matching_restart(restart, out, r.plan)) {
    LoadedCheckpoint at = read_checkpoint(restart);
    r.sim = std::make_unique<Simulation>(simulation_of(std::move(at.state), config, restart));
    r.plan = stored->plan;
    r.state_file = restart;
    r.resumed = true;
  }
  return r;
}

ShearSession::ShearSession(Invocation& inv, const ConfigSchema& schema, LoadedCheckpoint loaded,
                           ShearSettings& settings, ShearFiles files, double run_time, bool resume, long steps)
    : settings_(settings),
      files_(std::move(files)),
      provenance_(inv.provenance()),
      parameters_(schema.persistent_values()) {
  require_restarts_for_resume(resume, settings_.output);
  provenance_.add_parent(files_.in);
  start_time_ = loaded.state.time;
  RunStart start = start_run(std::move(loaded.state), settings_.config, files_.in, files_.out, provenance_, run_time,
                             steps, resume, "a run time");
  sim_ = std::move(start.sim);
  plan_ = start.plan;
  state_file_ = start.state_file;
  resumed_ = start.resumed;
  first_step_of_process_ = sim_->state().step;
  drive_ = std::make_unique<ShearDrive>(settings_.drive, sim_->state());
  read_parts(state_file_, {drive_.get()});
  probe_ = std::make_unique<LayerProbe>(sim_->state(), settings_.scene, settings_.load);
}

void ShearSession::add_controller(Controller& c, bool restore_from_input) {
  if (resumed_ || restore_from_input) read_parts(state_file_, {&c});
  extra_controllers_.push_back(&c);
}

void ShearSession::add_part(const CheckpointPart& p) { extra_parts_.push_back(&p); }

void ShearSession::stop_when(std::function<bool(const SlipEvent&)> stop, std::string reason) {
  stop_ = std::move(stop);
  stop_reason_ = std::move(reason);
}

ShearRunResult ShearSession::run(bool show_progress) {
  // The persistent values are those the tool's schema holds now (checkpoint under command line).
  protocol_ = std::make_unique<ShearProtocol>(*sim_, *drive_, extra_controllers_, *probe_, settings_.slip,
                                              settings_.output, files_.out, parameters_, provenance_);
  protocol_->add_parts(extra_parts_);
  if (stop_) protocol_->stop_when(stop_, stop_reason_);
  if (resumed_) {
    protocol_->resume_from(state_file_);
    if (show_progress) std::fprintf(stderr, "resuming from %s at t = %g\n", state_file_.c_str(), sim_->state().time);
  }
  return protocol_->run(plan_, show_progress);
}

void ShearSession::write_outputs(const ShearRunResult& result,
                                 const std::function<void(const h5::File&)>& series_extra) {
  const RemoveIfFailed cleanup(result.written);  // the run's checkpoints go with the end state
  // All outputs of a command appear together or not at all: each is written under a
  // temporary name, and only when every one is complete are they renamed into place (a
  // failure leaves the files of an earlier run as they were).
  PendingOutputs out;
  protocol_->add_state(out, files_.out);
  if (!files_.series.empty())
    protocol_->series().add_to(out, files_.series, provenance_, [&](const h5::File& f) {
      write_slip_events(f, result.events);
      if (series_extra) series_extra(f);
    });
  out.publish();
}

void ShearSession::print_report(const ShearRunResult& result, double seconds) const {
  const TimeSeries& series = protocol_->series();
  const auto& mu = series.column("mu");
  const auto& inertia = series.column("inertia_number");
  // Over the samples where mu is defined (the layer carried its load).
  double mu_sum = 0, inertia_max = 0;
  std::size_t defined = 0;
  for (std::size_t k = 0; k < mu.size(); ++k) {
    if (std::isnan(mu[k])) continue;
    mu_sum += mu[k];
    ++defined;
    inertia_max = std::max(inertia_max, inertia[k]);
  }
  const double mu_mean = defined ? mu_sum / defined : std::numeric_limits<double>::quiet_NaN();
  const Simulation& sim = *sim_;
  const std::int64_t steps = sim.state().step - first_step_of_process_;
  std::printf("stopped: %s at t = %g (step %lld, dt %g)\n", result.stop_reason.c_str(), sim.state().time,
              static_cast<long long>(sim.state().step), sim.dt());
  std::printf("mean mu: %.4f  max inertia number: %.3g\n", mu_mean, inertia_max);
  std::printf("integrated %lld steps of %zu particles in %.3f s: %.4g particle-steps/s (with sampling and checkpoints)\n",
              static_cast<long long>(steps), sim.state().particles.size(), seconds,
              steps * double(sim.state().particles.size()) / seconds);
  print_team_report(sim.diagnostics(), steps);
  print_slip_report(stdout, result.events);
  for (const auto& w : result.written) std::printf("wrote %s\n", w.c_str());
  for (const auto& w : layer_warnings(series, settings_.load)) std::printf("%s\n", w.c_str());
}

}  // namespace gouge
