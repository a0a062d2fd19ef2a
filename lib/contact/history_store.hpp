// The per-contact history of a list of contacts (the pair list's candidate pairs, the wall
// contacts), keyed by the list's slot: the law's declared History (contact/history.hpp) and the
// touching flag, which travels with it (a contact that was touching and separates is still
// reset, and with a dashpot still takes its release step, whether or not the list was rebuilt
// in between). The lists only say which slot is which contact:
//  - at a rebuild, the new slots carry the history of the same contacts in the old list
//    (begin_rebuild, carry or fresh per new slot, end_rebuild; slots may be filled from
//    several threads at once);
//  - at a re-sort of the particles, permute() moves the carrying slots to their new places and
//    turns those whose ends swapped (seen_from_other_end);
//  - on separation, forget() returns a slot to a fresh contact's state.
//
// Layout: one H record per slot, contiguous (array of structures), not one array per field
// component: the lanes (engine/contact_kernel.hpp) load the 8 histories of a chunk as 32-byte
// records and transpose them (lanes::load_records), and the scatter writes each contact's
// spring and flag back into its record. Separate arrays for spring x, y, z and the flag (4
// gathers per chunk, 4 scattered stores per contact) measured no faster on the dense bench
// scene (records / arrays 0.99 to 1.05 over four alternating sets, within the machine's noise;
// docs/performance.md, "Law-declared contact history"), so the records stay: one array, one
// cache line per contact in the scatter, and the struct the scalar law takes by reference.
#pragma once
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/resize_with_room.hpp"

namespace gouge {

template <class H>
class HistoryStore {
 public:
  using History = H;

  std::size_t size() const { return history_.size(); }
  H& operator[](std::size_t k) { return history_[k]; }
  const H& operator[](std::size_t k) const { return history_[k]; }
  // The records, slot by slot (the lanes load them from here).
  H* data() { return history_.data(); }
  const H* data() const { return history_.data(); }

  // Whether slot k's contact touched in the last force pass.
  bool touching(std::size_t k) const { return touching_[k] != 0; }
  void mark_touching(std::size_t k) { touching_[k] = 1; }
  // The flags as bytes, one per slot (the vector filter loads and stores them 8 at a time).
  std::uint8_t* touching_data() { return touching_.data(); }
  const std::vector<std::uint8_t>& touching_flags() const { return touching_; }

  // A contact that has separated: as a fresh one (no spring, not touching).
  void forget(std::size_t k) {
    touching_[k] = 0;
    history_[k] = H{};
  }
  // Slot k as a stored contact (a checkpoint's record) sets it.
  void set(std::size_t k, const H& h, bool touching) {
    history_[k] = h;
    touching_[k] = touching;
  }
  // Whether slot k holds anything a fresh contact would not.
  bool carries(std::size_t k) const { return touching_[k] || !history_[k].at_rest(); }

  // A rebuild into `slots` new slots: each is then either carried from an old slot or fresh,
  // exactly once (distinct slots may be written from different threads), before end_rebuild().
  // The old slots stay readable until then. The arrays are kept from build to build.
  void begin_rebuild(std::size_t slots) {
    resize_with_room(next_history_, slots);
    resize_with_room(next_touching_, slots);
  }
  void carry(std::size_t to, std::size_t from) {
    next_history_[to] = history_[from];
    next_touching_[to] = touching_[from];
  }
  void fresh(std::size_t to) {
    next_history_[to] = H{};
    next_touching_[to] = 0;
  }
  void end_rebuild() {
    history_.swap(next_history_);
    touching_.swap(next_touching_);
  }

  // After the particles were re-sorted: new slot q holds old slot moves[q].from, seen from the
  // other end if its ends swapped.
  struct Move {
    std::size_t from;
    bool swapped;
  };
  void permute(const std::vector<Move>& moves) {
    begin_rebuild(moves.size());
    for (std::size_t q = 0; q < moves.size(); ++q) {
      carry(q, moves[q].from);
      if (moves[q].swapped) next_history_[q] = history_[moves[q].from].seen_from_other_end();
    }
    end_rebuild();
  }

 private:
  std::vector<H> history_;
  std::vector<std::uint8_t> touching_;
  std::vector<H> next_history_;  // the next build's (the last build's, swapped out)
  std::vector<std::uint8_t> next_touching_;
};

}  // namespace gouge
