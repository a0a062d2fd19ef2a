#include "neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace gouge {

void CellGrid::bin(const Box& box, const std::vector<Vec3>& position, const std::vector<double>& radius,
                   const std::vector<Index>& members, double min_cell_edge) {
  for (int a = 0; a < 3; ++a) {
    periodic_[a] = box.periodic[a];
    dims_[a] = std::max(1, cell_index(box.edges[a] / min_cell_edge, kMaxCellsPerAxis + 1));
    inv_edge_[a] = dims_[a] / box.edges[a];
    offsets_[a].clear();
    // On a periodic axis with fewer than three cells the -1 and +1 neighbours coincide.
    if (dims_[a] == 1)
      offsets_[a] = {0};
    else if (dims_[a] == 2 && periodic_[a])
      offsets_[a] = {0, 1};
    else
      offsets_[a] = {-1, 0, 1};
  }
  const int ncell = cell_count();
  cell_start_.assign(ncell + 1, 0);
  std::vector<int> cell(members.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    cell[k] = cell_of(position[members[k]]);
    ++cell_start_[cell[k] + 1];
  }
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  for (auto* column : {&binned_.x, &binned_.y, &binned_.z, &binned_.radius}) column->resize(members.size());
  binned_.row.resize(members.size());
  std::vector<Index> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Index i = members[k], s = fill[cell[k]]++;
    binned_.x[s] = position[i][0], binned_.y[s] = position[i][1], binned_.z[s] = position[i][2];
    binned_.radius[s] = radius[i];
    binned_.row[s] = i;
  }
}

int CellGrid::cell_of(const Vec3& x) const {
  int c[3];
  for (int a = 0; a < 3; ++a) c[a] = cell_index(x[a] * inv_edge_[a], dims_[a]);
  return c[0] + dims_[0] * (c[1] + dims_[1] * c[2]);
}

}  // namespace gouge
