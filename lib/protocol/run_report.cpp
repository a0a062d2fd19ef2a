#include "protocol/run_report.hpp"

#include <cstdio>

namespace gouge {

void print_team_report(const StepDiagnostics& d, std::int64_t steps) {
  if (d.team_steps == 0 || !(d.team_seconds > 0.0)) return;
  std::printf("team: %lld of %lld steps on more than one thread (the others on one, where the team was slower); "
              "in those, its members waited %.1f %% of their time for each other at the ends of the drift and "
              "the force pass\n",
              static_cast<long long>(d.team_steps), static_cast<long long>(steps),
              100.0 * d.team_wait_seconds / d.team_seconds);
}

}  // namespace gouge
