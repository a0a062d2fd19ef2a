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
  s.add("output.series_every", &series_every, "time-series sampling interval", Range::positive(), false);
  s.add("output.checkpoint_every", &checkpoint_every, "interval of the rolling restart file STEM.restart.h5 (0 = off)",
        Range::non_negative(), false);
  s.add("output.checkpoint_times", &checkpoint_times, "comma-separated times for checkpoints STEM.t<TIME>.h5", {},
        false);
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
      series_(LayerSample::names()) {
  controllers_.push_back(&drive_);
  for (auto* c : extra_controllers) controllers_.push_back(c);
  stem_ = out_path_;
  if (stem_.size() > 3 && stem_.compare(stem_.size() - 3, 3, ".h5") == 0) stem_.resize(stem_.size() - 3);
  shear_velocity_ = drive_.shear_velocity();
}

std::vector<const CheckpointPart*> ShearProtocol::parts() const {
  std::vector<const CheckpointPart*> ps(controllers_.begin(), controllers_.end());
  ps.insert(ps.end(), extra_parts_.begin(), extra_parts_.end());
  return ps;
}

void ShearProtocol::write_state(const std::string& path) const {
  write_checkpoint(path, sim_.snapshot(), parameters_, provenance_, parts());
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

namespace {

// The run's own state in a rolling restart: /gouge/run (plan and stick bookkeeping) and the
// series so far as H5MD observables.
struct RunPart : CheckpointPart {
  ShearRunPlan plan;
  double last_slip_end = -1.0;
  int stick_count = 0;
  const TimeSeries* series = nullptr;
  void write(const h5::File& f) const override {
    h5::create_group(f, "/gouge/run");
    h5::set_attr(f, "/gouge/run", "first_step", plan.first_step);
    h5::set_attr(f, "/gouge/run", "end_step", plan.end_step);
    h5::set_attr(f, "/gouge/run", "duration", plan.duration);
    h5::set_attr(f, "/gouge/run", "input_sha256", plan.input_sha256);
    h5::set_attr(f, "/gouge/run", "configuration", plan.configuration);
    h5::set_attr(f, "/gouge/run", "last_slip_end", last_slip_end);
    h5::set_attr(f, "/gouge/run", "stick_count", static_cast<std::int64_t>(stick_count));
    if (series) series->write_observables(f);
  }
  void read(const h5::File& f) override {
    auto text = [&](const char* name) { return h5::attr_text(f, "/gouge/run", name); };
    plan.first_step = std::stoll(text("first_step"));
    plan.end_step = std::stoll(text("end_step"));
    plan.duration = std::stod(text("duration"));
    plan.input_sha256 = text("input_sha256");
    plan.configuration = h5::has_attr(f, "/gouge/run", "configuration") ? text("configuration") : "";
    last_slip_end = std::stod(text("last_slip_end"));
    stick_count = std::stoi(text("stick_count"));
  }
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<RunPart>(*this); }
};

// The first setting in which two INI texts differ, as "key: old -> new", for the message.
std::string first_difference(const std::string& old_text, const std::string& new_text) {
  std::istringstream a(old_text), b(new_text);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) return "same text";
    if (la != lb || ga != gb) return (ga ? la : std::string("(none)")) + " -> " + (gb ? lb : std::string("(none)"));
  }
}

}  // namespace

std::string ShearProtocol::restart_path(const std::string& out_path) {
  std::string stem = out_path;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem + ".restart.h5";
}

std::optional<ShearRunPlan> ShearProtocol::matching_restart(const std::string& path, const ShearRunPlan& plan) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  RunPart stored;
  try {
    h5::File f = h5::File::open_read(path);
    if (!h5::exists(f, "/gouge/run")) throw Error("it has no /gouge/run");
    stored.read(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not resuming from %s: %s\n", path.c_str(), e.what());
    return std::nullopt;
  }
  if (stored.plan.input_sha256 != plan.input_sha256 || stored.plan.duration != plan.duration) {
    std::fprintf(stderr, "not resuming from %s: it continues another input or duration\n", path.c_str());
    return std::nullopt;
  }
  if (stored.plan.configuration != plan.configuration) {
    std::fprintf(stderr, "not resuming from %s: it was written with other settings (%s)\n", path.c_str(),
                 first_difference(stored.plan.configuration, plan.configuration).c_str());
    return std::nullopt;
  }
  return stored.plan;
}

void ShearProtocol::resume_from(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  RunPart stored;
  stored.read(f);
  last_slip_end_ = stored.last_slip_end;
  stick_count_ = stored.stick_count;
  const TimeSeries stored_series = TimeSeries::read_observables(f, path);  // columns by name order
  series_ = TimeSeries(LayerSample::names());
  series_.step = stored_series.step;
  series_.time = stored_series.time;
  for (std::size_t c = 0; c < series_.names.size(); ++c) series_.columns[c] = stored_series.column(series_.names[c]);
  const auto& mu = series_.column("mu");
  const auto& ke = series_.column("gouge_kinetic_energy");
  replayed_events_.clear();
  for (std::size_t r = 0; r < series_.rows(); ++r)
    if (auto e = detector_.feed(series_.time[r], mu[r], ke[r])) replayed_events_.push_back(*e);
  resumed_ = true;
}

void ShearProtocol::write_restart(const ShearRunPlan& plan) const {
  RunPart run;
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
                      {"recurrence", format_double(e.recurrence)},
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

ShearRunResult ShearProtocol::run(const ShearRunPlan& plan, bool show_progress) {
  ShearRunResult result;
  result.stop_reason = "duration";
  const double dt = sim_.dt();
  auto steps_of = [&](double t) { return std::max<std::int64_t>(1, std::llround(t / dt)); };
  // k counts steps from the start of the run (not of this process), so that sampling and
  // checkpoints fall on the same steps in a resumed run as in a straight one.
  const std::int64_t first = plan.first_step;
  const std::int64_t total = plan.end_step - plan.first_step;
  const std::int64_t resumed_at = sim_.state().step - first;
  const std::int64_t sample_every = steps_of(out_.series_every);
  const std::int64_t checkpoint_every = out_.checkpoint_every > 0 ? steps_of(out_.checkpoint_every) : 0;
  const std::int64_t snapshot_every = steps_of(out_.stick_snapshot_every);
  // Scheduled checkpoints are named by the time as the user wrote it (STEM.t1.h5), and must
  // fall inside the run: a time outside it would silently never be written.
  std::vector<std::pair<std::int64_t, std::string>> scheduled;
  {
    std::string list = out_.checkpoint_times;
    std::replace(list.begin(), list.end(), ',', ' ');
    std::istringstream in(list);
    const double run_start = sim_.state().time - resumed_at * dt;
    for (std::string word; in >> word;) {
      char* end = nullptr;
      const double t = std::strtod(word.c_str(), &end);
      if (*end != '\0' || !std::isfinite(t)) throw UsageError("bad time '" + word + "' in output.checkpoint_times");
      const std::int64_t k = resumed_at + std::llround((t - sim_.state().time) / dt);
      if (k < 1 || k > total)
        throw UsageError("output.checkpoint_times: " + word + " is outside the run (t = " + format_double(run_start) +
                         " .. " + format_double(run_start + total * dt) + ")");
      scheduled.emplace_back(k, word);
    }
  }
  const std::int64_t frame_every = out_.frame_every > 0 ? steps_of(out_.frame_every) : 0;
  const double frame_end = out_.frame_end > 0 ? out_.frame_end : std::numeric_limits<double>::infinity();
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
    handle(detector_.feed(sim_.state().time, s.mu, s.gouge_ke));
  };
  if (!resumed_) record();
  for (std::int64_t k = resumed_at + 1; k <= total; ++k) {
    if (stop_requested()) {
      progress.finish();
      if (checkpoint_every) write_restart(plan);  // so that --resume continues from here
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
    if (checkpoint_every && k % checkpoint_every == 0) write_restart(plan);
    for (const auto& [s, word] : scheduled)
      if (s == k) {
        const std::string path = stem_ + ".t" + word + ".h5";
        write_state(path);
        result.written.push_back(path);
      }
    // Frames: numbered by the step count of the run, so a resumed run names them the same.
    if (frame_every && k % frame_every == 0 && sim_.state().time >= out_.frame_start - 0.5 * dt &&
        sim_.state().time <= frame_end + 0.5 * dt) {
      char name[32];
      std::snprintf(name, sizeof name, ".frame%05lld.h5", static_cast<long long>(k / frame_every));
      write_state(stem_ + name);
      result.written.push_back(stem_ + name);
    }
    progress.update(sim_.state().step, sim_.state().time, "mu", mu);
  }
  progress.finish();
  handle(detector_.flush());  // an event still waiting for its merge window
  if (stop_now && result.stop_reason == "duration") result.stop_reason = stop_reason_ + " (at the end)";
  return result;
}

}  // namespace gouge
