#include "neighbor/pair_list.hpp"

#include <algorithm>
#include <cstdint>

namespace gouge {

void PairList::build(const Particles& p, const Box& box, double skin, const ExcludeFn& excluded, int threads) {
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

  // The rows are independent: each member of the team lists the partners of a contiguous
  // share of the rows, and the shares are joined in row order, so the list is the same for
  // any team.
  std::vector<Index> new_start(n + 1, 0), new_partner;
  const int team = std::max(1, threads);
  std::vector<std::vector<Index>> share(team);
  const auto list_rows = [&](int member) {
    std::vector<Index>& out = share[member];
    out.clear();
    out.reserve(8 * members.size() / team);
    std::vector<Index> row;
    const Index a = static_cast<Index>(static_cast<std::int64_t>(n) * member / team);
    const Index b = static_cast<Index>(static_cast<std::int64_t>(n) * (member + 1) / team);
    Index member_k = static_cast<Index>(std::lower_bound(members.begin(), members.end(), a) - members.begin());
    for (Index i = a; i < b; ++i) {
      new_start[i + 1] = static_cast<Index>(out.size());  // end of row i within the share, for now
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
      out.insert(out.end(), row.begin(), row.end());
      new_start[i + 1] = static_cast<Index>(out.size());
    }
  };
  if (team > 1) {
#pragma omp parallel for schedule(static, 1) num_threads(team)
    for (int member = 0; member < team; ++member) list_rows(member);
  } else {
    list_rows(0);
  }
  // Row ends within each share become offsets into the joined list.
  for (int member = 0, offset = 0; member < team; ++member) {
    const Index a = static_cast<Index>(static_cast<std::int64_t>(n) * member / team);
    const Index b = static_cast<Index>(static_cast<std::int64_t>(n) * (member + 1) / team);
    for (Index i = a; i < b; ++i) new_start[i + 1] += offset;
    offset += static_cast<Index>(share[member].size());
    new_partner.insert(new_partner.end(), share[member].begin(), share[member].end());
  }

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
  // No need to clear them: a pass reads a pair's buffer only if it touches, and then the same
  // pass wrote it (clearing 72 bytes per pair was 1.5 % of a dense run, all of it serial).
  force_on_i.resize(m);
  torque_on_i.resize(m);
  torque_on_j.resize(m);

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
