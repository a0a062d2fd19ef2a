// The boundary vibration of a perturbed run: the displacement u(t) = A w(s) sin(2 pi F (t - t_v)),
// s = (t - t_v) / D, prescribed on a kinematic row (the substrate's base) along one axis for
// t_v <= t <= t_v + D. Positions are prescribed, not integrated: before each step the row gets
// the chord velocity that carries it exactly to its rest position plus u(t + dt).
#pragma once
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "drive/controller.hpp"

namespace gouge {

enum class Envelope { hann, tukey, flat };

struct VibrationSettings {
  double amplitude = 0.0;           // A (L0)
  double frequency = 1000.0;        // F (1/t0; t0 = 1 s, so Hz)
  std::string direction = "y";      // axis of the displacement: x, y (normal, the paper's) or z
  double duration = 0.1;            // D (t0)
  double start = -1.0;              // t_v; negative: the time of the input checkpoint
  std::string envelope = "hann";    // hann | tukey | flat
  double taper = 0.25;              // tukey: fraction of D spent in the two cosine tapers together
  std::string group = "substrate_base";
  void register_keys(ConfigSchema& schema);
  int axis() const;
  Envelope envelope_kind() const;
};

// w(s) on [0, 1], zero outside. hann: sin^2(pi s); tukey(alpha): cosine tapers of width
// alpha / 2 at both ends around a flat top; flat: 1 (a rectangular window).
double envelope_weight(Envelope kind, double taper, double s);

class BoundaryVibration : public Controller {
 public:
  // start_time: t_v (the settings' start if non-negative, else `default_start`). The rest
  // positions are the row's positions in `state` (it must be at rest there, before t_v);
  // read() replaces them by the stored ones when the run resumes from a checkpoint.
  BoundaryVibration(const VibrationSettings& settings, const State& state, double default_start);

  void before_step(Simulation& sim) override;
  void write(const h5::File& f) const override;
  void read(const h5::File& f) override;
  std::unique_ptr<CheckpointPart> clone() const override { return std::make_unique<BoundaryVibration>(*this); }

  double displacement_at(double t) const;  // u(t)
  double start_time() const { return start_; }
  double end_time() const { return start_ + settings_.duration; }
  const std::vector<Index>& members(const Particles& p) const { return members_.rows(p); }
  const VibrationSettings& settings() const { return settings_; }
  // Largest amplitude for which the row, moved by A along its axis, brings no pair with the
  // rest of the scene closer than the overlap guard allows (guard.max_overlap of the smaller radius).
  double amplitude_limit(const State& state) const;

 private:
  double unwrapped(const State& s, Index i) const;
  VibrationSettings settings_;
  int axis_;
  Envelope envelope_;
  TrackedRows members_;
  std::vector<double> rest_;  // unwrapped coordinate along the axis, per member (slots of members_.ids())
  double start_ = 0.0;
};

}  // namespace gouge
