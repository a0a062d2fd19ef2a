#include "protocol/run_plan.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "cli/signals.hpp"
#include "core/error.hpp"
#include "io/provenance.hpp"
#include "io/xdmf.hpp"
#include "protocol/shear_protocol.hpp"

namespace gouge {

void RunRecord::write(const h5::File& f) const {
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

void RunRecord::read(const h5::File& f) {
  auto text = [&](const char* name) { return h5::attr_text(f, "/gouge/run", name); };
  plan.first_step = std::stoll(text("first_step"));
  plan.end_step = std::stoll(text("end_step"));
  plan.duration = std::stod(text("duration"));
  plan.input_sha256 = text("input_sha256");
  plan.configuration = h5::has_attr(f, "/gouge/run", "configuration") ? text("configuration") : "";
  last_slip_end = std::stod(text("last_slip_end"));
  stick_count = std::stoi(text("stick_count"));
}

namespace {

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

std::string output_stem(const std::string& out_path) {
  std::string stem = out_path;
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  return stem;
}

std::string restart_path(const std::string& out_path) { return output_stem(out_path) + ".restart.h5"; }

namespace {

// Whether the run that wrote the restart `path` finished: its output is in place and was
// written by the same command from the same input.
bool run_finished(const std::string& path, const std::string& out_path) {
  if (!std::filesystem::exists(out_path)) return false;
  try {
    const Provenance restart = Provenance::read(h5::File::open_read(path));
    const Provenance out = Provenance::read(h5::File::open_read(out_path));
    const auto parent = [](const Provenance& p) { return p.parents.empty() ? std::string() : p.parents.front().sha256; };
    return restart.command_line == out.command_line && restart.config_ini == out.config_ini &&
           parent(restart) == parent(out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::optional<RunRecord> matching_restart(const std::string& path, const std::string& out_path, const RunPlan& plan) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  RunRecord stored;
  try {
    h5::File f = h5::File::open_read(path);
    if (!h5::exists(f, "/gouge/run")) throw Error("it has no /gouge/run");
    stored.read(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not resuming from %s: %s\n", path.c_str(), e.what());
    return std::nullopt;
  }
  std::string other;
  if (stored.plan.input_sha256 != plan.input_sha256 || stored.plan.duration != plan.duration)
    other = "it continues another input or duration";
  else if (stored.plan.configuration != plan.configuration)
    other = "it was written with other settings (" + first_difference(stored.plan.configuration, plan.configuration) +
            ")";
  if (other.empty()) return stored;
  if (!run_finished(path, out_path))
    throw UsageError(path + " holds the unfinished run of another command: " + other +
                     "; continue it with that command, or remove it to start this one");
  std::fprintf(stderr, "not resuming from %s: %s (that run finished)\n", path.c_str(), other.c_str());
  return std::nullopt;
}

void require_restarts_for_resume(bool resume, const ShearOutputSettings& out) {
  if (resume && !(out.checkpoint_every > 0))
    throw UsageError("--resume true continues the rolling restart OUT.restart.h5, which only "
                     "output.checkpoint_every writes: give output.checkpoint_every too");
}

RemoveIfFailed::~RemoveIfFailed() {
  if (std::uncaught_exceptions() == 0 || stop_requested()) return;
  for (const auto& path : written_) {
    std::remove(path.c_str());
    std::remove(xdmf_path_for(path).c_str());
  }
}

std::int64_t steps_for(double run_time, double dt, const std::string& what) {
  const double steps = run_time / dt;
  // Step counters are 64-bit; far below that a run could never finish anyway (1e15 steps is
  // centuries at today's speed), so anything above is a mistake, not a plan.
  if (!std::isfinite(steps) || steps > 1e15)
    throw UsageError(what + " of " + format_double(run_time) + " is " + format_double(steps) + " steps of dt " +
                     format_double(dt) + ": more than the 1e15 a run may take");
  return std::llround(steps);
}

std::int64_t steps_of(double interval, double dt, const std::string& key) {
  return std::max<std::int64_t>(1, steps_for(interval, dt, key));
}

CheckpointSchedule::CheckpointSchedule(const ShearOutputSettings& out, double dt, double now,
                                       std::int64_t resumed_at, std::int64_t total)
    : dt_(dt),
      restart_every_(out.checkpoint_every > 0 ? steps_of(out.checkpoint_every, dt, "output.checkpoint_every") : 0),
      frame_every_(out.frame_every > 0 ? steps_of(out.frame_every, dt, "output.frame_every") : 0),
      frame_start_(out.frame_start),
      frame_end_(out.frame_end > 0 ? out.frame_end : std::numeric_limits<double>::infinity()) {
  // Scheduled checkpoints are named by the time as the user wrote it (STEM.t1.h5), and must
  // fall inside the run: a time outside it would silently never be written.
  std::string list = out.checkpoint_times;
  std::replace(list.begin(), list.end(), ',', ' ');
  std::istringstream in(list);
  const double run_start = now - resumed_at * dt;
  for (std::string word; in >> word;) {
    char* end = nullptr;
    const double t = std::strtod(word.c_str(), &end);
    if (*end != '\0' || !std::isfinite(t)) throw UsageError("bad time '" + word + "' in output.checkpoint_times");
    const double ahead = (t - now) / dt;  // steps from now; far outside the run it would overflow llround
    const std::int64_t k = std::abs(ahead) <= 1e15 ? resumed_at + std::llround(ahead) : -1;
    if (k < 1 || k > total)
      throw UsageError("output.checkpoint_times: " + word + " is outside the run (t = " + format_double(run_start) +
                       " .. " + format_double(run_start + total * dt) + ")");
    scheduled_.emplace_back(k, word);
  }
}

std::vector<std::string> CheckpointSchedule::due(std::int64_t k, double time, const std::string& stem) const {
  std::vector<std::string> paths;
  for (const auto& [s, word] : scheduled_)
    if (s == k) paths.push_back(stem + ".t" + word + ".h5");
  // Frames: numbered by the step count of the run, so a resumed run names them the same.
  if (frame_every_ && k % frame_every_ == 0 && time >= frame_start_ - 0.5 * dt_ && time <= frame_end_ + 0.5 * dt_) {
    char name[32];
    std::snprintf(name, sizeof name, ".frame%05lld.h5", static_cast<long long>(k / frame_every_));
    paths.push_back(stem + name);
  }
  return paths;
}

}  // namespace gouge
