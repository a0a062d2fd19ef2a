// Uniform cell grid over the box: bins particles so that all partners within one cell edge
// are found in the 27 surrounding cells (fewer, de-duplicated, on short periodic axes).
#pragma once
#include <array>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace gouge {

// floor(v) clamped to 0..count-1, done in double first: a cast of an out-of-range (or NaN)
// double to int is undefined behaviour, and damaged inputs can carry huge coordinates.
inline int cell_index(double v, int count) {
  if (!(v >= 0.0)) return 0;  // negative or NaN
  if (v >= static_cast<double>(count)) return count - 1;
  return static_cast<int>(v);
}

constexpr int kMaxCellsPerAxis = 1024;  // bounds the grid of a huge (or damaged) box

// Copies of the binned particles in cell order, a column per field: the scan of a
// neighbourhood reads them front to back (eight at a time in lanes) instead of gathering each
// candidate's position and radius by its row.
struct BinnedSpheres {
  std::vector<double> x, y, z, radius;
  std::vector<Index> row;
};

class CellGrid {
 public:
  // Bins the listed particles into cells of edge >= min_cell_edge.
  void bin(const Box& box, const std::vector<Vec3>& position, const std::vector<double>& radius,
           const std::vector<Index>& members, double min_cell_edge);

  // Calls visit(first, end) for runs [first, end) of binned() that together hold the particles
  // of the cells around cell c, each cell once: along x, neighbouring cells are neighbours in
  // binned(), so a run usually spans three cells.
  template <class Visit>
  void for_each_near_run(int cell, Visit&& visit) const;

  const BinnedSpheres& binned() const { return binned_; }
  int cell_of(const Vec3& x) const;
  int cell_count() const { return dims_[0] * dims_[1] * dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }

 private:
  std::array<int, 3> dims_{1, 1, 1};
  Vec3 inv_edge_ = Vec3::Ones();
  std::array<std::vector<int>, 3> offsets_;  // distinct neighbour offsets per axis
  std::array<bool, 3> periodic_{};
  std::vector<Index> cell_start_;
  BinnedSpheres binned_;
};

template <class Visit>
void CellGrid::for_each_near_run(int cell, Visit&& visit) const {
  const int cx = cell % dims_[0];
  const int cy = (cell / dims_[0]) % dims_[1];
  const int cz = cell / (dims_[0] * dims_[1]);
  // The three x cells in one run when none wraps (and all three are distinct), else cell by cell.
  const bool one_run = offsets_[0].size() == 3 && cx >= 1 && cx + 1 < dims_[0];
  for (int oz : offsets_[2]) {
    int z = cz + oz;
    if (periodic_[2]) z = (z + dims_[2]) % dims_[2];
    else if (z < 0 || z >= dims_[2]) continue;
    for (int oy : offsets_[1]) {
      int y = cy + oy;
      if (periodic_[1]) y = (y + dims_[1]) % dims_[1];
      else if (y < 0 || y >= dims_[1]) continue;
      const int line = dims_[0] * (y + dims_[1] * z);
      if (one_run) {
        visit(cell_start_[line + cx - 1], cell_start_[line + cx + 2]);
        continue;
      }
      for (int ox : offsets_[0]) {
        int x = cx + ox;
        if (periodic_[0]) x = (x + dims_[0]) % dims_[0];
        else if (x < 0 || x >= dims_[0]) continue;
        visit(cell_start_[line + x], cell_start_[line + x + 1]);
      }
    }
  }
}

}  // namespace gouge
