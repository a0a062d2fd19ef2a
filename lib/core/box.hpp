// Orthogonal simulation box [0, L) with periodicity chosen per axis.
#pragma once
#include <array>
#include <cmath>

#include "core/types.hpp"

namespace gouge {

struct Box {
  Vec3 edges{1.0, 1.0, 1.0};
  std::array<bool, 3> periodic{false, false, false};

  // Minimum-image convention on periodic axes. Valid for |d| < 1.5 L, which holds because
  // positions are wrapped every step.
  // Written as selects, not branches: a pair across the boundary is a coin toss to the branch
  // predictor, and this sits in the innermost loop of the force pass.
  Vec3 min_image(Vec3 d) const {
    for (int a = 0; a < 3; ++a) {
      const double half = 0.5 * edges[a];
      const double down = d[a] - edges[a], up = d[a] + edges[a];
      const bool above = periodic[a] && d[a] > half, below = periodic[a] && d[a] < -half;
      d[a] = above ? down : below ? up : d[a];
    }
    return d;
  }

  // Brings x back into [0, L) on periodic axes and counts the crossing in image.
  void wrap(Vec3& x, Vec3i& image) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      if (x[a] >= edges[a]) {
        x[a] -= edges[a];
        ++image[a];
      } else if (x[a] < 0.0) {
        x[a] += edges[a];
        --image[a];
      }
    }
  }

  // Like wrap, for positions any number of box lengths outside (scenes as users give them).
  void wrap_fully(Vec3& x, Vec3i& image) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a] || !std::isfinite(x[a])) continue;
      const double shift = std::floor(x[a] / edges[a]);
      x[a] -= shift * edges[a];
      if (x[a] >= edges[a]) x[a] -= edges[a];  // round-off at the upper edge
      image[a] += static_cast<int>(shift);
    }
  }

  // True if x lies inside the box on every non-periodic axis; false for NaN or Inf.
  bool contains(const Vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (periodic[a]) {
        if (!std::isfinite(x[a])) return false;
      } else if (!(x[a] >= 0.0 && x[a] <= edges[a])) {
        return false;
      }
    }
    return true;
  }

  double volume() const { return edges.prod(); }
};

}  // namespace gouge
