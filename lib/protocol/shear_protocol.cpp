#include "protocol/shear_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "cli/progress.hpp"
#include "cli/signals.hpp"
#include "core/error.hpp"

namespace gouge {

void ShearOutputSettings::register_keys(ConfigSchema& s) {
  s.add("output.series_every", &series_every,
        "time-series sampling interval, counted in steps from the run's start (its first sample); a run that ends "
        "between two samples has its end state in --out only",
        Range::positive(), false);
  s.add("output.checkpoint_every", &checkpoint_every, "interval of the rolling restart file STEM.restart.h5 (0 = off)",
        Range::non_negative(), false);
  s.add("output.checkpoint_times", &checkpoint_times,
        "comma-separated absolute times (the checkpoint's clock, not the time since --in) for checkpoints "
        "STEM.t<TIME>.h5, named by the time as written",
        {}, false);
  s.add("output.stick_fraction", &stick_fraction,
        "write STEM.stickNN.h5 at this fraction of every stick phase (0 = off)", Range::unit(), false);
  s.add("output.stick_snapshot_every", &stick_snapshot_every, "time resolution of stick-phase checkpoints",
        Range::positive(), false);
  s.add("output.frame_every", &frame_every,
        "write full checkpoints STEM.frameNNNNN.h5 at this interval (t0; 0 = none), for analyze-contacts and "
        "probe-modulus through an interval",
        Range::non_negative(), false);
  s.add("output.frame_start", &frame_start, "frames from this absolute time on (t0)", {}, false);
  s.add("output.frame_end", &frame_end, "frames up to this absolute time (t0; 0 = the end of the run)",
        Range::non_negative(), false);
  s.add("output.stop_after_events", &stop_after_events, "stop after this many large slips (0 = never)",
        Range{0, 1e9}, false);
}

ShearProtocol::ShearProtocol(Simulation& sim, ShearDrive& drive, std::vector<Controller*> extra_controllers,
                             const LayerProbe& probe, const SlipSettings& slip, const ShearOutputSettings& out,
                             std::string out_path, std::map<std::string, std::string> parameters,
                             Provenance provenance)
    : sim_(sim),
      drive_(drive),
      probe_(probe),
      detector_(slip),
      out_(out),
      out_path_(std::move(out_path)),
      parameters_(std::move(parameters)),
      provenance_(std::move(provenance)),
      series_(LayerSample::declared_columns()),
      time_step_(sim.dt()) {
  controllers_.push_back(&drive_);
  for (auto* c : extra_controllers) controllers_.push_back(c);
  stem_ = output_stem(out_path_);
  shear_velocity_ = drive_.shear_velocity();
}

std::vector<const CheckpointPart*> ShearProtocol::parts() const {
  std::vector<const CheckpointPart*> ps(controllers_.begin(), controllers_.end());
  ps.insert(ps.end(), extra_parts_.begin(), extra_parts_.end());
  ps.push_back(&time_step_);
  return ps;
}

void ShearProtocol::write_state(const std::string& path) const {
  write_checkpoint(path, sim_.snapshot(), parameters_, provenance_, parts());
}

void ShearProtocol::add_state(PendingOutputs& out, const std::string& path) const {
  add_checkpoint(out, path, sim_.snapshot(), parameters_, provenance_, parts());
}

ShearProtocol::Snapshot ShearProtocol::take_snapshot() const {
  Snapshot s{sim_.snapshot(), {}};
  for (const auto* c : parts()) s.parts.push_back(c->clone());
  return s;
}

void ShearProtocol::write_snapshot(const Snapshot& snap, const std::string& path,
                                   const std::map<std::string, std::string>& extra) const {
  std::vector<const CheckpointPart*> ps;
  for (const auto& p : snap.parts) ps.push_back(p.get());
  // Stick metadata (when and where in the cycle) goes into /gouge/stick.
  struct Meta : CheckpointPart {
      std::map<std::string, std::string> values;
      void write(const h5::File& f) const override {
        h5::create_group(f, "/gouge/stick");
        for (const auto& [k, v] : values) h5::set_attr(f, "/gouge/stick", k, v);
      }
      void read(const h5::File&) override {}
      std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<Meta>(*this); }
  } meta;
  meta.values = extra;
  if (!extra.empty()) ps.push_back(&meta);
  write_checkpoint(path, snap.state, parameters_, provenance_, ps);
}

void ShearProtocol::resume_from(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  RunRecord stored;
  stored.read(f);
  last_slip_end_ = stored.last_slip_end;
  stick_count_ = stored.stick_count;
  series_ = TimeSeries(LayerSample::declared_columns());
  series_.take_rows_of(TimeSeries::read_observables(f, path), path);
  const auto& mu = series_.column("mu");
  const auto& ke = series_.column("gouge_kinetic_energy");
  replayed_events_.clear();
  for (std::size_t r = 0; r < series_.rows(); ++r)
    if (auto e = detector_.feed(series_.time[r], mu[r], ke[r])) replayed_events_.push_back(*e);
  resumed_ = true;
}

void ShearProtocol::write_restart(const RunPlan& plan) const {
  RunRecord run;
  run.plan = plan;
  run.last_slip_end = last_slip_end_;
  run.stick_count = stick_count_;
  run.series = &series_;
  std::vector<const CheckpointPart*> ps = parts();
  ps.push_back(&run);
  write_checkpoint(stem_ + ".restart.h5", sim_.snapshot(), parameters_, provenance_, ps);
}

void ShearProtocol::on_large_slip(const SlipEvent& e, ShearRunResult& result) {
  if (out_.stick_fraction > 0.0 && last_slip_end_ >= 0.0 && !stick_snapshots_.empty()) {
    const double target = last_slip_end_ + out_.stick_fraction * (e.t_start - last_slip_end_);
    const Snapshot* origin = nullptr;  // the latest snapshot at or before the target
    for (const auto& s : stick_snapshots_)
      if (s.state.time <= target + 0.5 * sim_.dt() && (!origin || s.state.time > origin->state.time)) origin = &s;
    if (origin) {
      const Snapshot at = replay_to(*origin, target);
      char name[32];
      std::snprintf(name, sizeof name, ".stick%02d.h5", ++stick_count_);
      const std::string path = stem_ + name;
      const double fraction = (at.state.time - last_slip_end_) / (e.t_start - last_slip_end_);
      write_snapshot(at, path,
                     {{"stick_start", format_double(last_slip_end_)},
                      {"slip_onset", format_double(e.t_start)},
                      {"slip_end", format_double(e.t_end)},
                      {"mu_drop", format_double(e.drop)},
                      {"mu_peak", format_double(e.mu_start)},
                      {"mu_trough", format_double(e.mu_end)},
                      // 0: unknown, as /gouge/stick records it (SlipEvent's NaN for the first slip)
                      {"recurrence", format_double(std::isfinite(e.recurrence) ? e.recurrence : 0.0)},
                      {"fraction", format_double(fraction)},
                      {"time", format_double(at.state.time)}});
      result.written.push_back(path);
    }
  }
  last_slip_end_ = e.t_end;
  stick_snapshots_.erase(std::remove_if(stick_snapshots_.begin(), stick_snapshots_.end(),
                                        [&](const Snapshot& s) { return s.state.time <= e.t_end; }),
                         stick_snapshots_.end());
}

ShearProtocol::Snapshot ShearProtocol::replay_to(const Snapshot& origin, double target) const {
  // The engine is deterministic and a Simulation built from a snapshot continues it bit for
  // bit (tests/test_checkpoint_restart.cpp), so the state at the target step is recomputed
  // from the snapshot before it instead of being kept in memory all along.
  Simulation replay(origin.state);
  std::vector<std::unique_ptr<CheckpointPart>> parts;
  std::vector<Controller*> controllers;
  for (const auto& p : origin.parts) {
    parts.push_back(p->clone());
    if (auto* c = dynamic_cast<Controller*>(parts.back().get())) controllers.push_back(c);
  }
  const std::int64_t steps = std::llround((target - origin.state.time) / replay.dt());
  for (std::int64_t k = 0; k < steps; ++k) {
    for (auto* c : controllers) c->before_step(replay);
    replay.step();
  }
  return Snapshot{replay.snapshot(), std::move(parts)};
}

void ShearProtocol::keep_snapshot() {
  // Memory bounded by the scene, not by the stick phase: at time t of a phase that began at
  // t_s, the slip onset is later than t - latency (the detector confirms a slip after it
  // ended), so no target lies before t_s + f (t - latency - t_s); only the latest snapshot
  // before that bound is kept, and newer ones are kept at a spacing of 5 % of the phase so far
  // (replay_to then recomputes at most that much).
  const double t = sim_.state().time, phase = t - last_slip_end_;
  const double latency = kSlipLatency;
  if (!stick_snapshots_.empty() && t - stick_snapshots_.back().state.time < std::max(out_.stick_snapshot_every, 0.05 * phase))
    return;
  stick_snapshots_.push_back(take_snapshot());
  const double bound = last_slip_end_ + out_.stick_fraction * (phase - latency);
  std::size_t first_needed = 0;
  for (std::size_t k = 0; k < stick_snapshots_.size(); ++k)
    if (stick_snapshots_[k].state.time <= bound) first_needed = k;
  stick_snapshots_.erase(stick_snapshots_.begin(), stick_snapshots_.begin() + first_needed);
}

ShearRunResult ShearProtocol::run(const RunPlan& plan, bool show_progress) {
  ShearRunResult result;
  const RemoveIfFailed cleanup(result.written);
  result.stop_reason = "duration";
  const double dt = sim_.dt();
  // k counts steps from the start of the run (not of this process), so that sampling and
  // checkpoints fall on the same steps in a resumed run as in a straight one.
  const std::int64_t first = plan.first_step;
  const std::int64_t total = plan.end_step - plan.first_step;
  const std::int64_t resumed_at = sim_.state().step - first;
  const std::int64_t sample_every = steps_of(out_.series_every, dt, "output.series_every");
  const std::int64_t snapshot_every = steps_of(out_.stick_snapshot_every, dt, "output.stick_snapshot_every");
  const CheckpointSchedule schedule(out_, dt, sim_.state().time, resumed_at, total);
  install_stop_handlers();
  Progress progress(show_progress, first, first + total);
  double mu = 0.0;
  int large_events = 0;
  for (const auto& e : replayed_events_) {
    result.events.push_back(e);
    if (e.large) ++large_events;
  }
  bool stop_now = false;
  auto handle = [&](const std::optional<SlipEvent>& e) {
    if (!e) return;
    result.events.push_back(*e);
    if (stop_ && !stop_now && stop_(*e)) {
      stop_now = true;
      result.stopping_event = *e;
    }
    if (e->large) {
      ++large_events;
      on_large_slip(*e, result);
    }
  };
  auto record = [&] {
    const LayerSample s = probe_.sample(sim_, drive_, shear_velocity_);
    series_.add(sim_.state().step, sim_.state().time, s.values());
    mu = s.mu;
    warn_about(s);
    handle(detector_.feed(sim_.state().time, s.mu, s.gouge_ke));
  };
  if (!resumed_) record();
  for (std::int64_t k = resumed_at + 1; k <= total; ++k) {
    if (stop_requested()) {
      progress.finish();
      if (schedule.writes_restarts()) write_restart(plan);  // so that --resume continues from here
      throw Interrupted(stop_signal());
    }
    for (auto* c : controllers_) c->before_step(sim_);
    sim_.step();
    if (k % sample_every == 0) {
      record();
      if (out_.stop_after_events > 0 && large_events >= out_.stop_after_events) {
        result.stop_reason = "events";
        break;
      }
      if (stop_now) {
        result.stop_reason = stop_reason_;
        break;
      }
    }
    if (out_.stick_fraction > 0.0 && last_slip_end_ >= 0.0 && k % snapshot_every == 0) keep_snapshot();
    if (schedule.restart_due(k)) write_restart(plan);
    for (const std::string& path : schedule.due(k, sim_.state().time, stem_)) {
      write_state(path);
      result.written.push_back(path);
    }
    progress.update(sim_.state().step, sim_.state().time, "mu", mu);
  }
  progress.finish();
  handle(detector_.flush());  // an event still waiting for its merge window
  if (stop_now && result.stop_reason == "duration") result.stop_reason = stop_reason_ + " (at the end)";
  return result;
}

void ShearProtocol::warn_about(const LayerSample& s) {
  const LayerLoadSettings& load = probe_.load_settings();
  const double t = sim_.state().time;
  if (s.load_lost && !warned_load_lost_) {
    warned_load_lost_ = true;
    std::fprintf(stderr,
                 "warning: t = %g: the layer has lost its load (normal stress %g, below %g of the servo's target): mu "
                 "is undefined in such samples (series column load_lost) and no slip event is built from them\n",
                 t, s.normal_stress, load.lost_fraction);
  }
  if (s.inertia_number > load.quasi_static_inertia && !warned_inertia_) {
    warned_inertia_ = true;
    std::fprintf(stderr,
                 "warning: t = %g: inertia number %.3g above %g: the layer flows, it is no longer quasi-static (GDR "
                 "MiDi 2004: I < 1e-3); friction and slips are not those of stick-slip\n",
                 t, s.inertia_number, load.quasi_static_inertia);
  }
}

std::vector<std::string> layer_warnings(const TimeSeries& series, const LayerLoadSettings& load) {
  std::vector<std::string> out;
  const auto& lost = series.column("load_lost");
  const auto& inertia = series.column("inertia_number");
  std::size_t lost_count = 0, fast_count = 0;
  double first_lost = 0, last_lost = 0, inertia_max = 0;
  for (std::size_t r = 0; r < series.rows(); ++r) {
    if (lost[r] != 0.0) {
      if (lost_count++ == 0) first_lost = series.time[r];
      last_lost = series.time[r];
    }
    if (inertia[r] > load.quasi_static_inertia) ++fast_count;
    if (inertia[r] > inertia_max) inertia_max = inertia[r];
  }
  char line[320];
  if (lost_count) {
    std::snprintf(line, sizeof line,
                  "warning: the layer lost its load in %zu of %zu samples (t = %g .. %g): mu is NaN there, and slip "
                  "events are built only from loaded samples",
                  lost_count, series.rows(), first_lost, last_lost);
    out.push_back(line);
  }
  if (fast_count) {
    std::snprintf(line, sizeof line,
                  "warning: inertia number above %g (quasi-static limit, GDR MiDi 2004) in %zu of %zu samples, up to "
                  "%.3g: not a quasi-static shear",
                  load.quasi_static_inertia, fast_count, series.rows(), inertia_max);
    out.push_back(line);
  }
  return out;
}

}  // namespace gouge
