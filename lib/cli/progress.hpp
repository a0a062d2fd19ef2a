// Progress lines on stderr for long runs: step, simulated time, steps/s, ETA and one physics
// value; rewritten in place on a terminal, plain lines (every 10 s) otherwise.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace gouge {

class Progress {
 public:
  Progress(bool enabled, std::int64_t first_step, std::int64_t last_step);
  void update(std::int64_t step, double time, const std::string& label = "", double value = 0.0);
  void finish();

 private:
  bool enabled_, tty_;
  std::int64_t first_, last_;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool printed_ = false;
};

}  // namespace gouge
