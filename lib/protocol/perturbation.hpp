// What a perturbed run did, as /gouge/perturbation in its series and checkpoints: the start
// checkpoint and its reference event, the vibration and its strain, the matching rule, the
// slip found and why the run stopped. clock-advance reads it back.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "analysis/slip_match.hpp"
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

// Moves every particle of `group` by a vector with components uniform in [-jitter, jitter],
// from a generator seeded with `seed` (the same draws on every platform).
void jitter_group(State& state, const std::string& group, double jitter, std::uint64_t seed);

}  // namespace gouge
