// What a perturbed run did, as /gouge/perturbation in its series and checkpoints: the start
// checkpoint and its reference event, the vibration and its strain, the matching rule, the
// slip found and why the run stopped. clock-advance reads it back.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "analysis/slip_match.hpp"
#include "analysis/vibration_strain.hpp"
#include "config/schema.hpp"
#include "drive/boundary_vibration.hpp"
#include "engine/state.hpp"
#include "io/checkpoint.hpp"

namespace gouge {

struct PerturbationRecord : CheckpointPart {
  std::string start_checkpoint, start_sha256;
  std::optional<StickMetadata> reference;  // the start checkpoint's /gouge/stick
  double start_time = 0;                   // of the run (the start checkpoint's time)
  // The vibration.
  double amplitude = 0, frequency = 0, duration = 0, vibration_start = 0, taper = 0;
  std::string direction, envelope, group;
  // Its strain (NaN without a modulus file).
  double bulk_modulus = NAN, density = NAN, sound_speed = NAN, wavelength = NAN, strain = NAN;
  double mean_diameter = 0;  // of the gouge grains
  // Null-ensemble member: random displacements of the gouge of up to null_jitter per axis.
  double null_jitter = 0;
  std::int64_t null_seed = 0;
  double dt = 0;
  SlipMatch match;
  // The outcome.
  std::optional<SlipEvent> slip;
  std::string stop_reason;

  void write(const h5::File& f) const override;
  void read(const h5::File& f) override;
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<PerturbationRecord>(*this); }
  bool is_null() const { return amplitude == 0 && null_jitter > 0; }
};

// What a perturbed run asks for besides the shear run's settings (perturb's own keys).
struct PerturbSettings {
  VibrationSettings vibration;
  SlipMatchSettings match;
  double max_duration = 0.0;     // 0: twice the reference's remaining stick time plus the vibration, at least 1
  double start_fraction = -1.0;  // >= 0: t_v at this share of the reference stick phase
  double null_jitter = 0.0;      // null-ensemble member: random gouge displacements up to this (L0)
  long null_seed = 1;
  void register_keys(ConfigSchema& schema);
};

// The plan of a perturbed run from its start state: the record with the start, the reference
// event (/gouge/stick of `in`), t_v, the vibration and the slip rule filled in, and the run's
// length (`max_duration` resolved). Throws UsageError for a vibration outside the run, both
// vibration.start and start_fraction, or start_fraction without stick metadata.
struct PerturbationPlan {
  PerturbationRecord record;
  double max_duration = 0;
  double vibration_start() const { return record.vibration_start; }
};
PerturbationPlan plan_perturbation(const PerturbSettings& s, const std::string& in, const State& start);

// Refuses (UsageError) what the run cannot resolve: fewer than 20 steps per period at `dt`
// (saying the largest frequency allowed), a flat envelope that is not a whole number of half
// periods (the row would jump back at its end), an amplitude above `amplitude_limit`.
void check_vibration(const VibrationSettings& v, double dt, double amplitude_limit);

// The strain of the vibration from the layer's K and rho (a probe-modulus result of the start
// checkpoint, lib/analysis/vibration_strain.hpp).
void record_strain(PerturbationRecord& r, const LayerElasticity& e);

// Moves every particle of `group` by a vector with components uniform in [-jitter, jitter],
// from a generator seeded with `seed` (the same draws on every platform), drawn by ascending
// id; the state's forces are then recomputed when a Simulation takes it (forces_valid false).
void jitter_group(State& state, const std::string& group, double jitter, std::uint64_t seed);

}  // namespace gouge
