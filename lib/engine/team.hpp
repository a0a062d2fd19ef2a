// The engine's own thread team: threads that a Simulation starts once and keeps, and the
// barrier its passes meet at. OpenMP's regions and barriers wait as the process-wide
// OMP_WAIT_POLICY says: passive (the front end's choice, so that a loaded machine does not
// collapse) makes every region start and barrier a futex wake-up, tens of microseconds on a
// VM where a dense step takes one millisecond; active burns the cores of a loaded machine.
// Here every wait spins for a bounded time (of the order of a step's imbalance) and then
// sleeps on a futex, and nothing outside the team is touched.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace gouge {

// A 32-bit word that threads wait on until it changes: spinning first (kSpinNanoseconds at
// most), then asleep; change() wakes the sleepers, and makes a system call only if there are.
class WaitWord {
 public:
  std::uint32_t load() const { return word_.load(std::memory_order_acquire); }
  // Waits until the word differs from `seen`.
  void wait_while(std::uint32_t seen);
  // Stores `value`, or adds `delta`, and wakes whoever waits for a change.
  void set(std::uint32_t value);
  void add(std::uint32_t delta);

 private:
  std::atomic<std::uint32_t> word_{0};
  std::atomic<int> sleepers_{0};
};

class Team {
 public:
  // A team of `threads` members: the caller's thread and threads - 1 of its own, started at
  // the first run.
  explicit Team(int threads);
  ~Team();
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  int size() const { return threads_; }
  // Calls pass(member, size()) once on each member, member 0 on the caller's thread, and
  // returns when all have returned. The pass must not throw (its partners would wait for it
  // at meet()). Every run has the whole team: a worker never misses a run, so it reads the
  // job only while the caller waits for it.
  template <class Pass>
  void run(const Pass& pass) {
    if (threads_ == 1) return pass(0, 1);
    busy_.store(true, std::memory_order_relaxed);
    launch(pass);
    busy_.store(false, std::memory_order_relaxed);
  }
  // For a pass that does not meet (work between steps, from a const method too): on the team
  // when it is free, else (another thread holds it, or a pass of its own calls this) the members
  // one after the other on the caller's thread. The pass's result must not depend on which.
  template <class Pass>
  void run_shares(const Pass& pass) {
    if (threads_ > 1 && !busy_.exchange(true, std::memory_order_acquire)) {
      launch(pass);
      busy_.store(false, std::memory_order_release);
      return;
    }
    for (int member = 0; member < threads_; ++member) pass(member, threads_);
  }
  // The barrier of a run: returns once every member of the run has called it.
  void meet();

 private:
  template <class Pass>
  void launch(const Pass& pass) {
    job_ = [](const void* p, int member, int team) { (*static_cast<const Pass*>(p))(member, team); };
    context_ = &pass;
    start();
    pass(0, threads_);
    finish();
  }
  void start();
  void finish();
  void work(int member);

  int threads_;
  std::vector<std::thread> workers_;
  void (*job_)(const void*, int, int) = nullptr;
  const void* context_ = nullptr;
  bool stopping_ = false;
  WaitWord started_;                // run count: a change starts the workers
  WaitWord done_;                   // workers finished with the current run
  std::atomic<int> arrived_{0};     // at the barrier
  WaitWord passed_;                 // barrier count: a change lets the members go on
  std::atomic<bool> busy_{false};   // a run is in progress
};

// A Team inside an object that may be copied (a Simulation is, by the modulus probe): threads
// belong to one owner, so a copy starts a team of its own of the same size; a move takes the
// team along.
class OwnedTeam {
 public:
  explicit OwnedTeam(int threads = 1) : team_(std::make_unique<Team>(threads)) {}
  OwnedTeam(const OwnedTeam& other) : OwnedTeam(other->size()) {}
  OwnedTeam& operator=(const OwnedTeam& other) {
    if (this != &other) team_ = std::make_unique<Team>(other->size());
    return *this;
  }
  OwnedTeam(OwnedTeam&&) = default;
  OwnedTeam& operator=(OwnedTeam&&) = default;
  Team& operator*() const { return *team_; }
  Team* operator->() const { return team_.get(); }

 private:
  std::unique_ptr<Team> team_;
};

}  // namespace gouge
