// One shearing run from a checkpoint, wired the way shear and perturb share it: the stored
// configuration under the command line, the simulation built from the file, the run plan and
// its rolling restart (resumed only when the restart belongs to this very run), the drive and
// any further controllers restored from the file the state came from, and the outputs written
// together at the end.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/frontend.hpp"
#include "config/sim_config.hpp"
#include "drive/shear_drive.hpp"
#include "io/checkpoint.hpp"
#include "protocol/shear_protocol.hpp"
#include "scene/gouge_scene.hpp"

namespace gouge {

struct ShearFiles {
  std::string in, out, series;  // series may be empty
};

// The settings a shearing run reads, bound to the tool's schema.
struct ShearSettings {
  SimConfig config;
  GougeSceneSettings scene;
  DriveSettings drive;
  SlipSettings slip;
  LayerLoadSettings load;
  ShearOutputSettings output;
  void register_keys(ConfigSchema& schema);
};

// The files a shearing run writes beside OUT (its XDMF sidecar, the rolling restart, the
// stick-phase, scheduled and frame checkpoints), for the front-end's file guard.
std::vector<DerivedOutput> shear_outputs_of(const std::string& out, const ShearOutputSettings& output);
// Registers --in, --out and --series of a shearing tool with the file guard.
void register_shear_files(ConfigSchema& schema, ShearFiles& files, const ShearOutputSettings& output);

// Reads `path` and makes its /parameters the base of the configuration (command line wins).
LoadedCheckpoint load_configured(Invocation& inv, const std::string& path);

// A Simulation of a loaded state under `config`; a scene the engine refuses names the file.
Simulation simulation_of(State state, const SimConfig& config, const std::string& origin);

// Where a run of `run_time` (or of `steps` when positive) from the input `in` starts: its
// simulation and plan, or, with `resume` and a rolling restart of OUT written for this very
// plan, the restart's state and stored plan. `what` names the run length in errors.
struct RunStart {
  std::unique_ptr<Simulation> sim;
  RunPlan plan;
  std::string state_file;  // where the state came from: `in` or the restart
  bool resumed = false;
};
RunStart start_run(State state, const SimConfig& config, const std::string& in, const std::string& out,
                   const Provenance& provenance, double run_time, long steps, bool resume, const std::string& what);

class ShearSession {
 public:
  // After load_configured (and --print-config): builds the run of `run_time` (or of `steps`
  // steps, when positive) from `loaded`,
  // continuing OUT.restart.h5 instead when `resume` is set and the restart was written by the
  // same command (same input, duration and effective configuration).
  ShearSession(Invocation& inv, const ConfigSchema& schema, LoadedCheckpoint loaded, ShearSettings& settings,
               ShearFiles files, double run_time, bool resume, long steps = 0);

  Simulation& sim() { return *sim_; }
  const ShearDrive& drive() const { return *drive_; }
  const LayerProbe& probe() const { return *probe_; }
  bool resumed() const { return resumed_; }
  double start_time() const { return start_time_; }  // of the run (not of this process)
  const Provenance& provenance() const { return provenance_; }
  const ShearSettings& settings() const { return settings_; }

  // Adds a controller after the drive. Its saved state is read from the restart being resumed,
  // and also from the input when `restore_from_input` (state that continues across runs).
  void add_controller(Controller& c, bool restore_from_input = true);
  // Further state written into every checkpoint of the run (end state, restarts, snapshots).
  void add_part(const CheckpointPart& p);
  // The run stops (reason `reason`) once an event satisfies `stop`.
  void stop_when(std::function<bool(const SlipEvent&)> stop, std::string reason);

  ShearRunResult run(bool show_progress);
  // Writes the end state and the series (with the slip events and `series_extra`) together:
  // if one cannot be written, neither is left behind.
  void write_outputs(const ShearRunResult& result,
                     const std::function<void(const h5::File&)>& series_extra = {});
  void print_report(const ShearRunResult& result, double seconds) const;

 private:
  ShearSettings& settings_;
  ShearFiles files_;
  Provenance provenance_;
  std::map<std::string, std::string> parameters_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<ShearDrive> drive_;
  std::unique_ptr<LayerProbe> probe_;
  std::unique_ptr<ShearProtocol> protocol_;
  std::vector<Controller*> extra_controllers_;
  std::vector<const CheckpointPart*> extra_parts_;
  std::function<bool(const SlipEvent&)> stop_;
  std::string stop_reason_;
  RunPlan plan_;
  std::string state_file_;
  bool resumed_ = false;
  double start_time_ = 0.0;
  std::int64_t first_step_of_process_ = 0;
};

}  // namespace gouge
