// Resizing the arrays that are made anew at every neighbour build.
#pragma once
#include <cstddef>

namespace gouge {

// Resizes a per-pair (or per-contact) array with room for a quarter more: a list that grows a
// little from one build to the next must not move it (and fault every page of the new copy in).
template <class V>
void resize_with_room(V& v, std::size_t m) {
  if (v.capacity() < m) v.reserve(m + m / 4);
  v.resize(m);
}

}  // namespace gouge
