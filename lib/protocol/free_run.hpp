// Free mode of shear: a scene without a driven group (two colliding spheres, a heap under
// gravity, any custom scene) integrated as it is, writing what a shearing run writes: the end
// state, a time series of the whole system (energy, momentum, angular momentum, contacts),
// the rolling restart, checkpoints at given times and frames; resumable like a shearing run.
#pragma once
#include <string>
#include <vector>

#include "analysis/series.hpp"
#include "protocol/run_plan.hpp"
#include "protocol/shear_session.hpp"

namespace gouge {

// The whole system at one instant; kinematic spheres (moved by a prescribed motion, not by
// forces) are left out of the energies and momenta, as from the engine's energy budget.
struct SystemSample {
  double translational_ke = 0, rotational_ke = 0, total_energy = 0;
  Vec3 momentum = Vec3::Zero();
  Vec3 angular_momentum = Vec3::Zero();  // about the origin, from unwrapped positions, plus spins
  double contacts = 0, wall_contacts = 0;

  static SystemSample of(const Simulation& sim);
  // The series columns, each declared once: name, unit, meaning and the field it reads.
  struct Column {
    SeriesColumn declared;
    double (*value)(const SystemSample&);
  };
  static const std::vector<Column>& columns();
  static std::vector<SeriesColumn> declared_columns();
  std::vector<double> values() const;
};

struct FreeRunResult {
  std::vector<std::string> written;  // checkpoint files written besides --out
};

class FreeRun {
 public:
  // After load_configured (and --print-config): the run of `run_time` (or `steps` steps, when
  // positive) from `loaded`, or the continuation of OUT.restart.h5 when `resume` is set and the
  // restart was written by the same command. Options that need a sheared layer (stick-phase
  // checkpoints, stopping after slips) are a UsageError here.
  FreeRun(Invocation& inv, const ConfigSchema& schema, LoadedCheckpoint loaded, const ShearSettings& settings,
          ShearFiles files, double run_time, long steps, bool resume);

  FreeRunResult run(bool show_progress);
  // Writes the end state and (with --series) the series together: if one cannot be written,
  // neither is left behind, nor the checkpoints the run wrote (result.written).
  void write_outputs(const FreeRunResult& result) const;
  void print_report(const FreeRunResult& result, double seconds) const;
  const TimeSeries& series() const { return series_; }

 private:
  void write_state(const std::string& path) const;
  void write_restart() const;
  std::vector<const CheckpointPart*> parts() const { return {&time_step_}; }

  ShearFiles files_;
  ShearOutputSettings output_;
  Provenance provenance_;
  std::map<std::string, std::string> parameters_;
  std::unique_ptr<Simulation> sim_;
  RunPlan plan_;
  TimeSeries series_;
  TimeStepRecord time_step_;
  bool resumed_ = false;
  std::string state_file_;
  std::int64_t first_step_of_process_ = 0;
};

}  // namespace gouge
