#include "neighbor/pair_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/lanes.hpp"
#include "core/resize_with_room.hpp"

namespace gouge {

namespace {

Index first_row_of(Index n, int member, int team) {
  return static_cast<Index>(static_cast<std::int64_t>(n) * member / team);
}

// The binned spheres s in [first, end) that are partners of row i in the Verlet list (a later
// row whose surface is closer than the skin), written to out in bin order; returns how many.
// Every candidate is written to the next free slot, which advances only if it is kept: no
// branch on the test (about one candidate in ten is kept, a coin toss to the predictor).
// The lanes keep exactly the scalar loop's candidates (Box::min_image as selects, |d|^2 as
// (d0^2 + d1^2) + d2^2, the cut as (r_i + r_j) + skin), eight at a time; out has room for
// end - first + 8 rows.
Index near_in_run(const BinnedSpheres& g, Index first, Index end, const Box& box, Index i, const Vec3& xi, double ri,
                  double skin, Index* out) {
  Index kept = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
  using L = lanes::Avx512;
  using R = L::Real;
  const R x0 = L::broadcast(xi[0]), x1 = L::broadcast(xi[1]), x2 = L::broadcast(xi[2]);
  const R radius_i = L::broadcast(ri), skin_lanes = L::broadcast(skin);
  const __m256i row_i = _mm256_set1_epi32(i);
  for (Index s = first; s < end; s += 8) {
    const __mmask8 valid = static_cast<__mmask8>(end - s >= 8 ? 0xff : (1u << (end - s)) - 1u);
    const auto column = [&](const std::vector<double>& c) { return R{_mm512_maskz_loadu_pd(valid, c.data() + s)}; };
    R d[3] = {column(g.x) - x0, column(g.y) - x1, column(g.z) - x2};
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) d[a] = lanes::min_image<L>(d[a], box.edges[a]);
    const R d2 = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    const R cut = (radius_i + column(g.radius)) + skin_lanes;
    const __m256i rows = _mm256_maskz_loadu_epi32(valid, g.row.data() + s);
    const __mmask8 keep = valid & _mm256_cmpgt_epi32_mask(rows, row_i) & static_cast<__mmask8>(~(d2 >= cut * cut));
    // The register form of compress and a plain store: the memory form is microcoded on AMD.
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + kept), _mm256_maskz_compress_epi32(keep, rows));
    kept += __builtin_popcount(keep);
  }
#else
  Index s = first;
#ifdef __AVX2__
  // Four at a time, with the kept rows packed by a permute (AVX2 has no compress); the last
  // few candidates of a run by the scalar loop below.
  using L = lanes::Avx2;
  using R = L::Real;
  const R x0 = L::broadcast(xi[0]), x1 = L::broadcast(xi[1]), x2 = L::broadcast(xi[2]);
  const R radius_i = L::broadcast(ri), skin_lanes = L::broadcast(skin);
  const __m128i row_i = _mm_set1_epi32(i);
  for (; s + 4 <= end; s += 4) {
    R d[3] = {L::load(g.x.data() + s) - x0, L::load(g.y.data() + s) - x1, L::load(g.z.data() + s) - x2};
    for (int a = 0; a < 3; ++a)
      if (box.periodic[a]) d[a] = lanes::min_image<L>(d[a], box.edges[a]);
    const R d2 = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
    const R cut = (radius_i + L::load(g.radius.data() + s)) + skin_lanes;
    const __m128i rows = _mm_loadu_si128(reinterpret_cast<const __m128i*>(g.row.data() + s));
    const unsigned later = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(rows, row_i))));
    const unsigned keep = later & L::bits(lanes::negate(d2 >= cut * cut));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + kept), lanes::compress_ids4(rows, keep));
    kept += __builtin_popcount(keep);
  }
#endif
  for (; s < end; ++s) {
    const double cut = ri + g.radius[s] + skin;
    const double d2 = box.min_image(Vec3(g.x[s], g.y[s], g.z[s]) - xi).squaredNorm();
    out[kept] = g.row[s];
    kept += (g.row[s] > i) & !(d2 >= cut * cut);
  }
#endif
  return kept;
}

}  // namespace

PairList::TeamRun PairList::shares(int team, const TeamRun& on_team) {
  return [team, on_team](const std::function<void(int, int)>& pass) {
    if (team > 1 && on_team)
      on_team(pass);
    else
      for (int member = 0; member < team; ++member) pass(member, team);
  };
}

void PairList::build(const Particles& p, const Box& box, double skin, const ExcludeFn& excluded, int threads,
                     const TeamRun& on_team, double inner_skin) {
  const Index n = static_cast<Index>(p.size());
  std::vector<Index> members;
  members.reserve(n);
  double rmax = 0.0;
  for (Index i = 0; i < n; ++i) {
    if (p.flags[i] & kBondOnly) continue;
    members.push_back(i);
    rmax = std::max(rmax, p.radius[i]);
  }
  grid_.bin(box, p.position, p.radius, members, 2.0 * rmax + skin);
  skin_ = skin;
  inner_skin_ = inner_skin;

  // The rows are independent: each member of the team lists the partners of a contiguous
  // share of the rows, and the shares are joined in row order, so the list is the same for
  // any team. The arrays are kept from build to build: fresh ones cost a page fault per 4 kB
  // written, 4 of the 11 ms of a dense build on one thread.
  const int team = std::max(1, threads);
  const TeamRun each_member = shares(team, on_team);
  verlet_start_.resize(n + 1);
  verlet_start_[0] = 0;
  share_.resize(team);
  each_member([&](int member, int) {
    std::vector<Index>& out = share_[member];
    out.clear();
    std::vector<Index> near;
    const Index a = first_row_of(n, member, team), b = first_row_of(n, member + 1, team);
    Index member_k = static_cast<Index>(std::lower_bound(members.begin(), members.end(), a) - members.begin());
    for (Index i = a; i < b; ++i) {
      verlet_start_[i + 1] = static_cast<Index>(out.size());  // end of row i within the share, for now
      if (member_k >= static_cast<Index>(members.size()) || members[member_k] != i) continue;
      ++member_k;
      const Vec3& xi = p.position[i];
      Index kept = 0;
      grid_.for_each_near_run(grid_.cell_of(xi), [&](Index first, Index end) {
        // Room for the whole run, and for the lanes' last full-width store.
        const std::size_t room = static_cast<std::size_t>(kept + end - first) + 8;
        if (near.size() < room) near.resize(2 * room);
        kept += near_in_run(grid_.binned(), first, end, box, i, xi, p.radius[i], skin, near.data() + kept);
      });
      std::sort(near.begin(), near.begin() + kept);
      for (Index q = 0; q < kept; ++q)
        if (!excluded || !excluded(i, near[q])) out.push_back(near[q]);
      verlet_start_[i + 1] = static_cast<Index>(out.size());
    }
  });
  std::vector<Index> offset(team + 1, 0);
  for (int member = 0; member < team; ++member)
    offset[member + 1] = offset[member] + static_cast<Index>(share_[member].size());
  resize_with_room(verlet_partner_, static_cast<std::size_t>(offset[team]));
  each_member([&](int member, int) {
    const Index a = first_row_of(n, member, team), b = first_row_of(n, member + 1, team);
    for (Index i = a; i < b; ++i) verlet_start_[i + 1] += offset[member];
    std::copy(share_[member].begin(), share_[member].end(), verlet_partner_.begin() + offset[member]);
  });
  verlet_drift_ = 0.0;
  position_at_verlet_build_ = p.position;
  activate(p, box, team, each_member);
}

void PairList::refresh(const Particles& p, const Box& box, double inner_skin, int threads, const TeamRun& on_team) {
  if (verlet_start_.size() != p.size() + 1 || position_at_verlet_build_.size() != p.size())
    throw std::logic_error("PairList::refresh without a Verlet list of these particles");
  double drift2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    drift2 = std::max(drift2, box.min_image(p.position[i] - position_at_verlet_build_[i]).squaredNorm());
  verlet_drift_ = std::sqrt(drift2);
  inner_skin_ = inner_skin;
  const int team = std::max(1, threads);
  activate(p, box, team, shares(team, on_team));
}

void PairList::activate(const Particles& p, const Box& box, int team, const TeamRun& each_member) {
  const Index n = static_cast<Index>(p.size());
  const bool every_pair = !has_inner_level();
  const bool carry = start.size() == static_cast<std::size_t>(n) + 1;
  std::vector<Index>& new_start = spare_start_;
  std::vector<Index>& new_partner = spare_partner_;
  new_start.resize(n + 1);
  new_start[0] = 0;
  share_.resize(team);
  // A Verlet pair is active if its surfaces are closer than the inner skin or it carries a
  // history (touching, or a spring kept from a checkpoint): none is dropped that a single
  // level would have kept with a state of its own.
  each_member([&](int member, int) {
    std::vector<Index>& out = share_[member];
    out.clear();
    const Index a = first_row_of(n, member, team), b = first_row_of(n, member + 1, team);
    for (Index i = a; i < b; ++i) {
      const Index first = verlet_start_[i], end = verlet_start_[i + 1];
      if (every_pair) {
        out.insert(out.end(), verlet_partner_.begin() + first, verlet_partner_.begin() + end);
      } else {
        Index old = carry ? start[i] : 0;
        const Index old_end = carry ? start[i + 1] : 0;
        const Vec3& xi = p.position[i];
        const double ri = p.radius[i];
        for (Index q = first; q < end; ++q) {
          const Index j = verlet_partner_[q];
          while (old < old_end && partner[old] < j) ++old;
          const bool kept = old < old_end && partner[old] == j && history.carries(old);
          const double cut = ri + p.radius[j] + inner_skin_;
          if (kept || box.min_image(p.position[j] - xi).squaredNorm() < cut * cut) out.push_back(j);
        }
      }
      new_start[i + 1] = static_cast<Index>(out.size());  // end of row i within the share, for now
    }
  });
  std::vector<Index> offset(team + 1, 0);
  for (int member = 0; member < team; ++member)
    offset[member + 1] = offset[member] + static_cast<Index>(share_[member].size());
  const std::size_t m = static_cast<std::size_t>(offset[team]);
  resize_with_room(new_partner, m);
  history.begin_rebuild(m);
  resize_with_room(spare_row_, m);
  // Each member joins its share at its offset and carries the history of its rows' pairs
  // that are in both lists (rows are sorted: a merge per row); every other pair starts afresh.
  // The touching flag travels with the history: a carried contact that separates must still
  // be reset.
  each_member([&](int member, int) {
    const Index a = first_row_of(n, member, team), b = first_row_of(n, member + 1, team);
    for (Index i = a; i < b; ++i) new_start[i + 1] += offset[member];
    std::copy(share_[member].begin(), share_[member].end(), new_partner.begin() + offset[member]);
    // The share's first row starts at its offset: new_start[a] is the previous member's to
    // write (the end of its last row), possibly at this moment.
    Index row_begin = offset[member];
    for (Index i = a; i < b; ++i) {
      Index old = carry ? start[i] : 0;
      const Index old_end = carry ? start[i + 1] : 0;
      const Index row_end = new_start[i + 1];
      std::fill(spare_row_.begin() + row_begin, spare_row_.begin() + row_end, i);
      for (Index k = row_begin; k < row_end; ++k) {
        while (old < old_end && partner[old] < new_partner[k]) ++old;
        if (old < old_end && partner[old] == new_partner[k])
          history.carry(k, old);
        else
          history.fresh(k);
      }
      row_begin = row_end;
    }
  });
  start.swap(new_start);
  partner.swap(new_partner);
  history.end_rebuild();
  row.swap(spare_row_);

  // No need to clear them: a pass reads a pair's buffer only if it touches, and then the same
  // pass wrote it (clearing 72 bytes per pair was 1.5 % of a dense run, all of it serial).
  resize_with_room(force_on_i, m);
  resize_with_room(torque_on_i, m);
  resize_with_room(torque_on_j, m);

  position_at_build_ = p.position;
}

void PairList::renumber(const std::vector<Index>& new_of_old) {
  const Index n = static_cast<Index>(new_of_old.size());
  if (start.size() != static_cast<std::size_t>(n) + 1) return;  // never built
  verlet_start_.clear();  // in the old numbering: build() must follow
  position_at_verlet_build_.clear();
  struct Kept {
    Index i, j;
    HistoryStore<ContactHistory>::Move move;
  };
  std::vector<Kept> kept;
  for (Index i = 0; i < n; ++i)
    for (Index k = start[i]; k < start[i + 1]; ++k) {
      if (!history.carries(k)) continue;  // as a fresh pair
      const Index a = new_of_old[i], b = new_of_old[partner[k]];
      // A pair whose ends swap is seen from the other end (its spring negated).
      kept.push_back({std::min(a, b), std::max(a, b), {static_cast<std::size_t>(k), a > b}});
    }
  std::sort(kept.begin(), kept.end(), [](const Kept& x, const Kept& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  start.assign(n + 1, 0);
  for (const Kept& c : kept) ++start[c.i + 1];
  for (Index i = 0; i < n; ++i) start[i + 1] += start[i];
  partner.resize(kept.size());
  std::vector<HistoryStore<ContactHistory>::Move> moves(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    partner[k] = kept[k].j;
    moves[k] = kept[k].move;
  }
  history.permute(moves);
}


}  // namespace gouge
