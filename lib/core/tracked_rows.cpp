#include "core/tracked_rows.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace gouge {

TrackedRows::TrackedRows(const Particles& p, const std::vector<Index>& rows) {
  for (Index i : rows) {
    slot_of_id_.push_back({p.id[i], static_cast<std::uint32_t>(ids_.size())});
    ids_.push_back(p.id[i]);
  }
  std::sort(slot_of_id_.begin(), slot_of_id_.end());
  look_up(p);
}

const std::vector<Index>& TrackedRows::rows(const Particles& p) const {
  const Index n = static_cast<Index>(p.size());
  for (std::size_t k = 0; k < rows_.size(); ++k)
    if (rows_[k] >= n || p.id[rows_[k]] != ids_[slot_[k]]) {
      look_up(p);
      break;
    }
  return rows_;
}

void TrackedRows::look_up(const Particles& p) const {
  rows_.clear();
  slot_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto at = std::lower_bound(slot_of_id_.begin(), slot_of_id_.end(), std::make_pair(p.id[i], std::uint32_t{0}));
    if (at == slot_of_id_.end() || at->first != p.id[i]) continue;
    rows_.push_back(static_cast<Index>(i));
    slot_.push_back(at->second);
  }
  if (rows_.size() != ids_.size())
    throw Error("the storage holds " + std::to_string(rows_.size()) + " of the " + std::to_string(ids_.size()) +
                " tracked particles");
}

}  // namespace gouge
