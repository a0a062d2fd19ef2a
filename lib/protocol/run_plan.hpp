// What every run of shear (and perturb) shares, driven or free: the plan of steps it covers,
// the rolling restart that lets an interrupted run continue as if it had never stopped, and
// the schedule of the further checkpoints it writes on the way (at given times, frames).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/series.hpp"
#include "io/checkpoint.hpp"

namespace gouge {

struct ShearOutputSettings;  // protocol/shear_protocol.hpp

// Which steps a run covers and what it started from; a rolling restart records it so that a
// resumed run ends where the interrupted one would have, and never continues another run.
struct RunPlan {
  std::int64_t first_step = 0, end_step = 0;
  double duration = 0.0;
  std::string input_sha256;
  std::string configuration;  // the effective configuration (INI text) of the command
};

// The run's own state in a rolling restart: /gouge/run (plan and stick bookkeeping) and the
// series so far as H5MD observables.
struct RunRecord : CheckpointPart {
  RunPlan plan;
  double last_slip_end = -1.0;  // stick-phase bookkeeping of a shearing run (-1: none yet)
  int stick_count = 0;
  const TimeSeries* series = nullptr;
  void write(const h5::File& f) const override;
  void read(const h5::File& f) override;
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<RunRecord>(*this); }
};

// OUT without its .h5: the stem of the further checkpoints (STEM.restart.h5, STEM.t1.h5, ...).
std::string output_stem(const std::string& out_path);
// The rolling restart of a run writing out_path.
std::string restart_path(const std::string& out_path);
// The record stored in the restart file `path` of a run writing `out_path` if it continues
// `plan` (same input file, duration and effective configuration), else nothing: a damaged
// restart, or one whose run finished (its out_path, written by the same command, is in
// place), is reported on stderr and will be replaced. The unfinished restart of another
// command is progress that replacing it would lose: a UsageError naming it.
std::optional<RunRecord> matching_restart(const std::string& path, const std::string& out_path, const RunPlan& plan);

// The steps at which a run writes its further checkpoints, counted from the start of the run
// (not of this process), so that a resumed run writes them at the same steps and under the
// same names as a straight one.
class CheckpointSchedule {
 public:
  // `resumed_at`: steps of the run already done when this process starts at `now`; `total`:
  // steps of the whole run. Checkpoint times outside the run are a UsageError.
  CheckpointSchedule(const ShearOutputSettings& out, double dt, double now, std::int64_t resumed_at,
                     std::int64_t total);
  // Whether step k of the run writes the rolling restart.
  bool restart_due(std::int64_t k) const { return restart_every_ && k % restart_every_ == 0; }
  bool writes_restarts() const { return restart_every_ > 0; }
  // The checkpoints due at step k of the run, ending at `time` (scheduled times, then frames).
  std::vector<std::string> due(std::int64_t k, double time, const std::string& stem) const;

 private:
  double dt_ = 0.0;
  std::int64_t restart_every_ = 0, frame_every_ = 0;
  double frame_start_ = 0.0, frame_end_ = 0.0;
  std::vector<std::pair<std::int64_t, std::string>> scheduled_;  // step of the run, time as written
};

// --resume continues the rolling restart, which only output.checkpoint_every writes: without
// it the flag would silently do nothing, so that is a UsageError.
void require_restarts_for_resume(bool resume, const ShearOutputSettings& out);

// Removes the checkpoints a run wrote while it ran (`written`: scheduled times, frames,
// stick-phase checkpoints, with their sidecars) when the scope is left by an error: a failed
// run leaves none of its outputs. A run stopped by a signal keeps them, with its rolling
// restart, since --resume continues from there and does not write them again; the rolling
// restart is kept either way (the run's recovery state, as after a kill).
class RemoveIfFailed {
 public:
  explicit RemoveIfFailed(const std::vector<std::string>& written) : written_(written) {}
  RemoveIfFailed(const RemoveIfFailed&) = delete;
  RemoveIfFailed& operator=(const RemoveIfFailed&) = delete;
  ~RemoveIfFailed();

 private:
  const std::vector<std::string>& written_;
};

// The number of steps of `run_time` at dt, refused (UsageError naming `what`) when it does not
// fit a step counter or is not finite.
std::int64_t steps_for(double run_time, double dt, const std::string& what);
// The whole number of steps (at least 1) nearest to the interval `key` (an option: its value
// at dt), refused as steps_for refuses: 1e300 would otherwise overflow to "every step".
std::int64_t steps_of(double interval, double dt, const std::string& key);

}  // namespace gouge
