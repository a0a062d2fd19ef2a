// Reads and writes the complete simulation state as an H5MD file with the "gouge" module
// extension (layout in docs/checkpoint-format.md). Writes go to a temporary name and are
// renamed into place only when complete.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/state.hpp"
#include "io/h5.hpp"
#include "io/provenance.hpp"
#include "io/temporary_file.hpp"

namespace gouge {

inline constexpr const char* kSchemaVersion = "1";

// A stateful object outside State (drive, servo, vibration) that saves itself alongside it.
struct CheckpointPart {
  virtual ~CheckpointPart() = default;
  virtual void write(const h5::File& f) const = 0;
  virtual void read(const h5::File& f) = 0;
  // A copy holding the current state, for snapshots written later.
  virtual std::unique_ptr<CheckpointPart> clone() const = 0;
};

// The time step the writer integrated with, as /gouge/state@dt (/parameters keeps
// time.dt = 0 when the step follows from time.dt_fraction, so the step itself is recorded
// here). Informational: a reader computes its own step from the configuration.
struct TimeStepRecord : CheckpointPart {
  explicit TimeStepRecord(double step_length) : dt(step_length) {}
  double dt;
  void write(const h5::File& f) const override;
  void read(const h5::File&) override {}
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<TimeStepRecord>(*this); }
};

// Reads the saved state of each part from a checkpoint file.
void read_parts(const std::string& path, const std::vector<CheckpointPart*>& parts);

struct LoadedCheckpoint {
  State state;                                  // config left at defaults: apply `parameters`
  std::map<std::string, std::string> parameters;  // /parameters attributes
  Provenance provenance;
};

LoadedCheckpoint read_checkpoint(const std::string& path,
                                 const std::vector<CheckpointPart*>& parts = {});

// `parameters` are the persistent configuration values to record (SimConfig and scene keys).
// The checkpoint and its sidecar PATH.xdmf are published together.
void write_checkpoint(const std::string& path, const State& state,
                      const std::map<std::string, std::string>& parameters, const Provenance& provenance,
                      const std::vector<const CheckpointPart*>& parts = {});

// The same as a part of a larger set of files published together (a run's end state and its
// series): the checkpoint and its sidecar are added to `out`, which the caller publishes.
void add_checkpoint(PendingOutputs& out, const std::string& path, const State& state,
                    const std::map<std::string, std::string>& parameters, const Provenance& provenance,
                    const std::vector<const CheckpointPart*>& parts = {});

// The H5MD root group (/h5md: version, author, creator, the gouge module) of every output.
void write_h5md_header(const h5::File& f, const Provenance& provenance);

// The bytes of an HDF5 file built in memory by write_body (errors name `path`).
std::string h5_image(const std::string& path, const std::function<void(const h5::File&)>& write_body);

// Runs write_body on a file built in memory and writes it to path through a temporary name
// (PendingOutputs, lib/io/temporary_file.hpp); on any failure, a full disk included, the
// temporary file is removed and path is left as it was.
void write_atomically(const std::string& path, const std::function<void(const h5::File&)>& write_body);

}  // namespace gouge
