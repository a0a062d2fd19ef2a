#include "analysis/clock_advance.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

void SignificanceSettings::register_keys(ConfigSchema& s) {
  s.add("significance.sigmas", &sigmas, "noise floor: this many standard deviations of the null ensemble's advances",
        Range::positive(), false);
  s.add("significance.min_advance", &min_advance, "noise floor: at least this clock advance (recurrence intervals)",
        Range::non_negative(), false);
}

NoiseFloor noise_floor(const std::vector<double>& advances, int censored, const SignificanceSettings& s) {
  NoiseFloor f;
  f.members = static_cast<int>(advances.size());
  f.censored = censored;
  // The reference is itself one outcome of the ensemble, at advance 0 by definition.
  std::vector<double> all = advances;
  all.push_back(0.0);
  double mean = 0;
  for (double a : all) mean += a / all.size();
  double sq = 0;
  for (double a : all) {
    sq += (a - mean) * (a - mean);
    f.max_abs = std::max(f.max_abs, std::abs(a));
  }
  f.sd = all.size() > 1 ? std::sqrt(sq / (all.size() - 1)) : 0.0;
  f.floor = std::max(s.sigmas * f.sd, s.min_advance);
  return f;
}

const char* to_string(Significance s) {
  switch (s) {
    case Significance::advance: return "advance";
    case Significance::delay: return "delay";
    case Significance::none: return "no";
  }
  return "no";
}

Significance classify(double advance, double delay_at_least, const NoiseFloor& floor) {
  if (std::isnan(advance)) return delay_at_least > floor.floor ? Significance::delay : Significance::none;
  if (advance > floor.floor) return Significance::advance;
  if (advance < -floor.floor) return Significance::delay;
  return Significance::none;
}

ThresholdStrain threshold_strain(std::vector<StrainOutcome> outcomes) {
  ThresholdStrain t;
  if (outcomes.empty()) {
    t.note = "no runs";
    return t;
  }
  std::sort(outcomes.begin(), outcomes.end(),
            [](const StrainOutcome& a, const StrainOutcome& b) { return a.strain < b.strain; });
  // Walk down from the largest strain while every run triggers.
  std::size_t k = outcomes.size();
  while (k > 0 && outcomes[k - 1].triggered) --k;
  // Runs at the same strain as the first untriggered one do not all trigger: move above it.
  while (k < outcomes.size() && k > 0 && outcomes[k].strain == outcomes[k - 1].strain) ++k;
  if (k == outcomes.size()) {
    t.note = "no threshold in range: the largest strain (" + format_double(outcomes.back().strain) +
             ") is not a significant advance";
    return t;
  }
  t.found = true;
  t.strain = outcomes[k].strain;
  t.below = k > 0 ? outcomes[k - 1].strain : 0.0;
  t.note = k > 0 ? "transition between " + format_double(t.below) + " and " + format_double(t.strain)
                 : "every strain in range triggers: the threshold is at or below " + format_double(t.strain);
  return t;
}

}  // namespace gouge
