#include "cli/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace gouge {

Progress::Progress(bool enabled, std::int64_t first_step, std::int64_t last_step)
    : enabled_(enabled), tty_(::isatty(2)), first_(first_step), last_(last_step) {
  start_ = last_print_ = std::chrono::steady_clock::now();
}

void Progress::update(std::int64_t step, double time, const std::string& label, double value) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (tty_ ? 0.5 : 10.0) && step != last_) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? (step - first_) / elapsed : 0.0;
  const double eta = rate > 0 ? (last_ - step) / rate : 0.0;
  char extra[64] = "";
  if (!label.empty()) std::snprintf(extra, sizeof extra, "  %s %.4f", label.c_str(), value);
  std::fprintf(stderr, "%sstep %lld/%lld  t %.5g  %.0f steps/s  ETA %.0f s%s%s", tty_ ? "\r" : "",
               static_cast<long long>(step), static_cast<long long>(last_), time, rate, eta, extra,
               tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (enabled_ && tty_ && printed_) std::fputc('\n', stderr);
}

}  // namespace gouge
