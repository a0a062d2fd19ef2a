// Reordering of per-particle arrays: a storage order is a list `order` where new row k holds
// the particle of old row order[k].
#pragma once
#include <vector>

#include "core/types.hpp"

namespace gouge {

template <class T>
void apply_order(std::vector<T>& v, const std::vector<Index>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// The other direction of `order`: old row i now lives at new_of_old[i].
inline std::vector<Index> inverse_order(const std::vector<Index>& order) {
  std::vector<Index> new_of_old(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) new_of_old[order[k]] = static_cast<Index>(k);
  return new_of_old;
}

}  // namespace gouge
