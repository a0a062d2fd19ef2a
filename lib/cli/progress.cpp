#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace gouge {

Progress::Progress(bool enabled, std::int64_t first_step, std::int64_t last_step)
    : enabled_(enabled), tty_(::isatty(2)), first_(first_step), last_(last_step) {
  start_ = last_print_ = std::chrono::steady_clock::now();
}

namespace {
// 75 s -> "1:15", 3725 s -> "1:02:05".
std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}
}  // namespace

void Progress::update(std::int64_t step, double time, const std::string& label, double value) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.5 : 10.0) && step != last_) return;
  last_print_ = now;
  // The run's own wall time since it started stepping (not the process's, which includes
  // reading and set-up), and an ETA from the rate so far, said only once it means something.
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? (step - first_) / elapsed : 0.0;
  const bool settled = elapsed >= 2.0 && step > first_;
  const std::string eta = step >= last_ ? "0:00" : settled && rate > 0 ? clock_text((last_ - step) / rate) : "?";
  char extra[64] = "";
  if (!label.empty()) std::snprintf(extra, sizeof extra, "  %s %.4f", label.c_str(), value);
  std::fprintf(stderr, "%sstep %lld/%lld  t %.5g  %.0f steps/s  elapsed %s  ETA %s%s%s", tty_ ? "\r" : "",
               static_cast<long long>(step), static_cast<long long>(last_), time, rate, clock_text(elapsed).c_str(),
               eta.c_str(), extra, tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (enabled_ && tty_ && printed_) std::fputc('\n', stderr);
}

}  // namespace gouge
