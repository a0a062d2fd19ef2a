// Error kinds every tool maps to an exit status: usage errors exit 2, everything else 1.
#pragma once
#include <stdexcept>
#include <string>

namespace gouge {

// A failure with a one-line message meant for the user ("file: problem").
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A bad command line or configuration value (exit status 2).
struct UsageError : Error {
  using Error::Error;
};

// The simulation hit a run-time guard (NaN, excessive overlap, particle left the box).
struct SimulationError : Error {
  using Error::Error;
};

}  // namespace gouge
