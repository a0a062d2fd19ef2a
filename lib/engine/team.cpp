#include "engine/team.hpp"

#include <chrono>
#include <climits>

#ifdef __linux__
#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace gouge {

namespace {

// How long a waiter spins before it sleeps: above a dense step's imbalance between the members
// (about 100 us at the pair pass's barrier; 200 us made a 2-thread step 5 % faster than 50 us,
// docs/performance.md, fourth step). Longer burns a loaded machine's cores for nothing (the
// team chooser then runs the steps on one thread, where no one waits); shorter sends a quiet
// machine's waits through the scheduler.
constexpr auto kSpin = std::chrono::microseconds(200);

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

void sleep_while(std::atomic<std::uint32_t>& word, std::uint32_t seen) {
#ifdef __linux__
  // The kernel compares the word with `seen` before it sleeps: a change made in between is not
  // missed. The word has the layout of a plain 32-bit integer (lock-free std::atomic).
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, seen, nullptr, nullptr, 0);
#else
  (void)word, (void)seen;
  std::this_thread::yield();
#endif
}

void wake_all(std::atomic<std::uint32_t>& word) {
#ifdef __linux__
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
#else
  (void)word;
#endif
}

}  // namespace

void WaitWord::wait_while(std::uint32_t seen) {
  using clock = std::chrono::steady_clock;
  clock::time_point deadline{};
  for (int k = 1;; ++k) {
    if (word_.load(std::memory_order_acquire) != seen) return;
    relax();
    // The clock is read only every 64 rounds: most waits end before the first reading.
    if (k % 64 == 0) {
      const auto now = clock::now();
      if (k == 64)
        deadline = now + kSpin;
      else if (now > deadline)
        break;
    }
  }
  // Counted before the last look at the word, and set() stores before it counts (both
  // sequentially consistent): either this thread sees the change or set() sees the sleeper.
  sleepers_.fetch_add(1, std::memory_order_seq_cst);
  while (word_.load(std::memory_order_seq_cst) == seen) sleep_while(word_, seen);
  sleepers_.fetch_sub(1, std::memory_order_relaxed);
}

void WaitWord::set(std::uint32_t value) {
  word_.store(value, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) > 0) wake_all(word_);
}

void WaitWord::add(std::uint32_t delta) {
  word_.fetch_add(delta, std::memory_order_seq_cst);
  if (sleepers_.load(std::memory_order_seq_cst) > 0) wake_all(word_);
}

Team::Team(int threads) : threads_(threads < 1 ? 1 : threads) {}

Team::~Team() {
  if (workers_.empty()) return;
  stopping_ = true;
  started_.add(1);
  for (auto& w : workers_) w.join();
}

void Team::start() {
  if (workers_.empty())
    for (int member = 1; member < threads_; ++member) workers_.emplace_back([this, member] { work(member); });
  done_.set(0);
  started_.add(1);  // publishes the job (release) to the workers' acquire
}

void Team::finish() {
  const auto workers = static_cast<std::uint32_t>(threads_ - 1);
  for (std::uint32_t done; (done = done_.load()) != workers;) done_.wait_while(done);
}

void Team::work(int member) {
  for (std::uint32_t seen = 0;; ++seen) {
    started_.wait_while(seen);
    if (stopping_) return;
    job_(context_, member, threads_);
    done_.add(1);
  }
}

void Team::meet() {
  const std::uint32_t passed = passed_.load();
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads_) {
    arrived_.store(0, std::memory_order_relaxed);
    passed_.set(passed + 1);
  } else {
    passed_.wait_while(passed);
  }
}

}  // namespace gouge
