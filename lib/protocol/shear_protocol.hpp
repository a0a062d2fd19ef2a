// The shearing run shared by shear and perturb: steps the simulation under its controllers,
// samples the layer into a time series, detects slips online, and writes periodic, scheduled
// and stick-phase checkpoints; stops after N large slips or at an event a caller asks for, and
// on a signal writes its restart and throws Interrupted.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/layer_observables.hpp"
#include "analysis/series.hpp"
#include "analysis/slip_events.hpp"
#include "config/schema.hpp"
#include "drive/controller.hpp"
#include "protocol/run_plan.hpp"

namespace gouge {

struct ShearOutputSettings {
  double series_every = 0.002;       // sampling interval of the time series
  double checkpoint_every = 0.0;     // rolling restart file STEM.restart.h5 (0 = none)
  std::string checkpoint_times = ""; // comma-separated times: STEM.t<time>.h5
  double stick_fraction = 0.0;       // >0: STEM.stickNN.h5 at this fraction of every stick phase
  double stick_snapshot_every = 0.01;  // finest spacing of the kept stick-phase snapshots (time)
  long stop_after_events = 0;        // stop once this many large slips were seen (0 = never)
  double frame_every = 0.0;          // full checkpoints STEM.frameNNNNN.h5 at this interval (0 = none)
  double frame_start = 0.0, frame_end = 0.0;  // absolute window of the frames (end 0: the run's end)
  void register_keys(ConfigSchema& schema);
};

struct ShearRunResult {
  std::string stop_reason;  // "duration", "events", or the reason given with stop_when
  std::vector<SlipEvent> events;
  std::vector<std::string> written;  // checkpoint files written besides --out
  std::optional<SlipEvent> stopping_event;  // the event stop_when stopped at
};

class ShearProtocol {
 public:
  ShearProtocol(Simulation& sim, ShearDrive& drive, std::vector<Controller*> extra_controllers,
                const LayerProbe& probe, const SlipSettings& slip, const ShearOutputSettings& out,
                std::string out_path, std::map<std::string, std::string> parameters, Provenance provenance);

  // Checkpoint parts written besides the controllers (perturbation metadata, say).
  void add_parts(std::vector<const CheckpointPart*> parts) { extra_parts_ = std::move(parts); }
  // Stop after the sample at which an event satisfying `stop` became final.
  void stop_when(std::function<bool(const SlipEvent&)> stop, std::string reason) {
    stop_ = std::move(stop);
    stop_reason_ = std::move(reason);
  }

  ShearRunResult run(const RunPlan& plan, bool show_progress);
  const TimeSeries& series() const { return series_; }
  void write_state(const std::string& path) const;
  // The end state added to a set of outputs published together (with the series).
  void add_state(PendingOutputs& out, const std::string& path) const;

  // Before run(): takes the series and stick bookkeeping from the restart file the simulation
  // was loaded from, and replays the series through the slip detector to restore its state.
  void resume_from(const std::string& path);

 private:
  struct Snapshot {
    State state;
    std::vector<std::unique_ptr<CheckpointPart>> parts;
  };
  Snapshot take_snapshot() const;
  // Stick-phase snapshots: a few at a time, thinned as the phase grows; the checkpoint at the
  // target time is replayed from the latest one before it.
  void keep_snapshot();
  Snapshot replay_to(const Snapshot& origin, double target) const;
  // How long after a slip's onset the detector may still report it (its fall, merges and the
  // merge window): snapshots that recent are never thinned out.
  static constexpr double kSlipLatency = 1.0;
  void write_snapshot(const Snapshot& s, const std::string& path, const std::map<std::string, std::string>& extra) const;
  void on_large_slip(const SlipEvent& e, ShearRunResult& result);
  void write_restart(const RunPlan& plan) const;
  // Warns once (stderr) when a sample has lost its load or left the quasi-static range.
  void warn_about(const LayerSample& s);
  std::vector<const CheckpointPart*> parts() const;

  Simulation& sim_;
  ShearDrive& drive_;
  std::vector<Controller*> controllers_;
  std::vector<const CheckpointPart*> extra_parts_;
  std::function<bool(const SlipEvent&)> stop_;
  std::string stop_reason_;
  const LayerProbe& probe_;
  SlipDetector detector_;
  ShearOutputSettings out_;
  std::string out_path_, stem_;
  std::map<std::string, std::string> parameters_;
  Provenance provenance_;
  TimeSeries series_;
  double shear_velocity_;
  std::vector<Snapshot> stick_snapshots_;
  double last_slip_end_ = -1.0;
  int stick_count_ = 0;
  bool resumed_ = false;
  std::vector<SlipEvent> replayed_events_;
  TimeStepRecord time_step_;  // /gouge/state@dt in every checkpoint of the run
  bool warned_load_lost_ = false, warned_inertia_ = false;
};

// The warnings of a finished run about its series (load lost, inertia number above the
// quasi-static range), one line each; none when the run stayed loaded and quasi-static.
std::vector<std::string> layer_warnings(const TimeSeries& series, const LayerLoadSettings& load);

}  // namespace gouge
