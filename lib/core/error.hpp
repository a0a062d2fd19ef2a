// Error kinds every tool maps to an exit status: usage errors exit 2, refused results 3,
// everything else 1.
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

// A measurement the tool made but does not stand by: an unphysical value, a layer that did not
// relax, a response that is not linear (exit status 3, so that a pipeline can tell a refused
// result from a failure, and record it).
struct RefusedResult : Error {
  using Error::Error;
};

// The simulation hit a run-time guard (NaN, excessive overlap, particle left the box).
struct SimulationError : Error {
  using Error::Error;
};

// A run stopped by a signal (after writing its restart file, never its outputs); the tool
// exits 128 + signal, the shell's convention, so that make and scripts stop there.
struct Interrupted : Error {
  explicit Interrupted(int sig) : Error("stopped by signal " + std::to_string(sig)), signal(sig) {}
  int signal;
};

}  // namespace gouge
