#include "core/tracked_rows.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace gouge {

TrackedRows::TrackedRows(const Particles& p, const std::vector<Index>& rows) {
  for (Index i : rows) ids_.push_back(p.id[i]);
  std::sort(ids_.begin(), ids_.end());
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

std::vector<Index> TrackedRows::rows_in_id_order(const Particles& p) const {
  const std::vector<Index>& now = rows(p);
  std::vector<Index> out(now.size());
  for (std::size_t k = 0; k < now.size(); ++k) out[slot_[k]] = now[k];
  return out;
}

void TrackedRows::look_up(const Particles& p) const {
  rows_.clear();
  slot_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto at = std::lower_bound(ids_.begin(), ids_.end(), p.id[i]);
    if (at == ids_.end() || *at != p.id[i]) continue;
    rows_.push_back(static_cast<Index>(i));
    slot_.push_back(static_cast<std::uint32_t>(at - ids_.begin()));
  }
  if (rows_.size() != ids_.size())
    throw Error("the storage holds " + std::to_string(rows_.size()) + " of the " + std::to_string(ids_.size()) +
                " tracked particles");
}

}  // namespace gouge
