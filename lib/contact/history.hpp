// Per-contact history as the parts of a contact law declare it. Each part names its own
// History type: a struct with its fields, their checkpoint names and units (for_each_field),
// how it reads from the other end of the pair (seen_from_other_end: the pair list stores a pair
// as i < j, and a re-sort may swap its ends), and whether it holds nothing a fresh contact would
// not (at_rest). A part with no state declares NoHistory. ContactLaw::History composes the
// parts' histories (compose_history_t), so the pair list, the wall contacts, the state record and
// the checkpoint store what the law declares (as LAMMPS' granular sub-models declare their
// history sizes, and MercuryDPM's stateful objects read and write themselves).
#pragma once
#include <type_traits>

namespace gouge {

// How a history field is named in the checkpoint: dataset <contacts group>/<name>, one row per
// contact (a Vec3 field: 3 columns; a double: 1; a byte: a 0/1 flag), with H5MD's unit
// attribute for its quantity (the symbols live in config/units.hpp, above this folder).
struct HistoryField {
  enum class Quantity { none, length };
  const char* name;
  Quantity quantity;
};

// The history of a part without per-contact state (the normal springs, the dashpots).
struct NoHistory {
  template <class H, class Visit>
  static void for_each_field(H&, Visit&&) {}
  NoHistory seen_from_other_end() const { return {}; }
  bool at_rest() const { return true; }
};

// Two or more parts' histories side by side (distinct types: each part's own fields, reached
// through its own base, so that the part's evaluate() takes its History& as before).
template <class... Parts>
struct CombinedHistory : Parts... {
  template <class H, class Visit>
  static void for_each_field(H& h, Visit&& visit) {
    (Parts::for_each_field(static_cast<std::conditional_t<std::is_const_v<H>, const Parts, Parts>&>(h), visit), ...);
  }
  CombinedHistory seen_from_other_end() const {
    CombinedHistory out;
    ((static_cast<Parts&>(out) = Parts::seen_from_other_end()), ...);
    return out;
  }
  bool at_rest() const { return (Parts::at_rest() && ...); }
};

namespace detail {
template <class... Kept>
struct HistoryList {};
template <class List, class... Rest>
struct Compose;
template <>
struct Compose<HistoryList<>> {
  using type = NoHistory;
};
template <class One>
struct Compose<HistoryList<One>> {
  using type = One;
};
template <class First, class Second, class... More>
struct Compose<HistoryList<First, Second, More...>> {
  using type = CombinedHistory<First, Second, More...>;
};
template <class... Kept, class Next, class... Rest>
struct Compose<HistoryList<Kept...>, Next, Rest...>
    : Compose<std::conditional_t<std::is_same_v<Next, NoHistory>, HistoryList<Kept...>, HistoryList<Kept..., Next>>,
              Rest...> {};
}  // namespace detail

// The parts' histories without the stateless ones: NoHistory if none is left, the one part's
// own type if one is (the shipped laws: TangentialHistory, so the layout the lanes load stays
// a plain 32-byte record), else CombinedHistory of them in the parts' order.
template <class... Parts>
using compose_history_t = typename detail::Compose<detail::HistoryList<>, Parts...>::type;

}  // namespace gouge
