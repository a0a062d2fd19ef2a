#include "neighbor/pair_list.hpp"

#include <algorithm>

namespace gouge {

void PairList::build(const Particles& p, const Box& box, double skin, const ExcludeFn& excluded) {
  const Index n = static_cast<Index>(p.size());
  std::vector<Index> members;
  members.reserve(n);
  double rmax = 0.0;
  for (Index i = 0; i < n; ++i) {
    if (p.flags[i] & kBondOnly) continue;
    members.push_back(i);
    rmax = std::max(rmax, p.radius[i]);
  }
  grid_.bin(box, p.position, members, 2.0 * rmax + skin);

  std::vector<Index> new_start(n + 1, 0), new_partner;
  new_partner.reserve(8 * members.size());
  std::vector<Index> row;
  Index member_k = 0;
  for (Index i = 0; i < n; ++i) {
    new_start[i] = static_cast<Index>(new_partner.size());
    if (member_k >= static_cast<Index>(members.size()) || members[member_k] != i) continue;
    ++member_k;
    row.clear();
    const Vec3& xi = p.position[i];
    const double ri = p.radius[i];
    grid_.for_each_near(grid_.cell_of(xi), [&](Index j) {
      if (j <= i) return;
      const double cut = ri + p.radius[j] + skin;
      if (box.min_image(p.position[j] - xi).squaredNorm() >= cut * cut) return;
      if (excluded && excluded(i, j)) return;
      row.push_back(j);
    });
    std::sort(row.begin(), row.end());
    new_partner.insert(new_partner.end(), row.begin(), row.end());
  }
  new_start[n] = static_cast<Index>(new_partner.size());

  // Carry the history of pairs present in both lists (rows are sorted: merge per row).
  // The touching flag travels with it: a carried contact that separates must still be reset.
  std::vector<TangentialHistory> new_history(new_partner.size());
  std::vector<std::uint8_t> new_touching(new_partner.size(), 0);
  if (start.size() == static_cast<std::size_t>(n) + 1) {
    for (Index i = 0; i < n; ++i) {
      Index a = start[i], b = new_start[i];
      while (a < start[i + 1] && b < new_start[i + 1]) {
        if (partner[a] < new_partner[b]) {
          ++a;
        } else if (partner[a] > new_partner[b]) {
          ++b;
        } else {
          new_touching[b] = touching[a];
          new_history[b++] = history[a++];
        }
      }
    }
  }
  start.swap(new_start);
  partner.swap(new_partner);
  history.swap(new_history);
  touching.swap(new_touching);

  const std::size_t m = partner.size();
  force_on_i.assign(m, Vec3::Zero());
  torque_on_i.assign(m, Vec3::Zero());
  torque_on_j.assign(m, Vec3::Zero());

  reverse_start.assign(n + 1, 0);
  for (Index j : partner) ++reverse_start[j + 1];
  for (Index i = 0; i < n; ++i) reverse_start[i + 1] += reverse_start[i];
  reverse_pair.resize(m);
  std::vector<Index> fill(reverse_start.begin(), reverse_start.end() - 1);
  for (Index i = 0; i < n; ++i)
    for (Index k = start[i]; k < start[i + 1]; ++k) reverse_pair[fill[partner[k]]++] = k;

  position_at_build_ = p.position;
}


}  // namespace gouge
