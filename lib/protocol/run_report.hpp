// Lines of a run's closing report that every stepping tool prints alike.
#pragma once
#include <cstdint>

#include "engine/simulation.hpp"

namespace gouge {

// How much of the run went on a team and how long its members waited for each other (nothing
// when every step ran on one thread).
void print_team_report(const StepDiagnostics& d, std::int64_t steps);

}  // namespace gouge
