// The clock advance of triggered slips and the threshold strain, from the outcomes of
// perturbed continuations of a stick-phase checkpoint (Ferdowsi et al., Fig. 3):
// advance = (t_reference - t_perturbed) / T_rec, T_rec the recurrence interval of the
// reference event. Because the sheared layer is chaotic, an advance means something only
// against the spread of a null ensemble (round-off-sized perturbations of the same start):
// it is significant when it exceeds the noise floor, max(sigmas * sd(null), min_advance).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "config/schema.hpp"

namespace gouge {

struct SignificanceSettings {
  double sigmas = 3.0;        // the floor in standard deviations of the null ensemble
  double min_advance = 0.05;  // and never below this share of the recurrence interval
  void register_keys(ConfigSchema& schema);
};

struct NoiseFloor {
  int members = 0;                 // null runs with a slip, besides the reference itself
  int censored = 0;                // null runs without a slip by their end
  double sd = 0, max_abs = 0;      // of the null advances (the reference counts as 0)
  double floor = 0;                // max(sigmas * sd, min_advance)
};
// `advances`: the null runs' clock advances (their slip against the reference's).
NoiseFloor noise_floor(const std::vector<double>& advances, int censored, const SignificanceSettings& s);

enum class Significance { none, advance, delay };
const char* to_string(Significance s);

// advance: NaN when the run had no slip by its end; then `delay_at_least` (a lower bound of the
// delay, in recurrence intervals) decides whether it is a significant delay.
Significance classify(double advance, double delay_at_least, const NoiseFloor& floor);

struct StrainOutcome {
  double strain;
  bool triggered;  // a significant advance
};

// The threshold strain of one group of runs (one event, frequency, direction, duration): the
// smallest strain from which on every run is a significant advance, with the largest strain
// below it that is not (the transition lies between). Not found when the largest strain is
// not a significant advance: then there is no threshold in range, and the note says so.
struct ThresholdStrain {
  bool found = false;
  double strain = 0;         // the threshold (valid when found)
  double below = 0;          // largest untriggered strain under it (0: every strain in range triggers)
  std::string note;
};
ThresholdStrain threshold_strain(std::vector<StrainOutcome> outcomes);

}  // namespace gouge
