// The pair contact law W touching pairs at a time (AVX-512: 8, AVX2: 4). The lane code spells
// out, operation by operation and in the same order, what pair_contact() and
// ContactLaw::evaluate() compute through Eigen (dot products as (x0 y0 + x1 y1) + x2 y2, no
// FMA: the build has -ffp-contract=off), with masked selects where the scalar code branches.
// Every lane therefore gives the scalar reference's bits; tests/test_contact_kernel.cpp checks
// that on frictional packings with sliding contacts.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact/contact_law.hpp"
#include "core/lanes.hpp"

namespace gouge {

// Up to W touching pairs in walk order, as the filter found them: the pair, its rows, the
// branch vector, its squared length and the radii (the lanes gather the springs by pair). A slot marked `buffered`
// is a pair already evaluated in the pass's cross-block phase: its lanes are computed and
// dropped, and the scatter adds the buffered result in its place in the walk order.
// The arrays have room for 2 W slots: the vector filter appends up to W pairs at once to a
// chunk that holds fewer than W, and the lanes take the first W.
template <int W>
struct ContactChunk {
  alignas(64) std::int32_t i[2 * W], j[2 * W], pair[2 * W], buffered[2 * W];
  alignas(64) double dx[2 * W], dy[2 * W], dz[2 * W], dist2[2 * W], ri[2 * W], rj[2 * W];  // r: radii
  int count = 0;

  // Moves the slots [W, count) to the front (all W of the upper half: a fixed-size copy).
  void drop_front() {
    for (int c = 0; c < W; ++c) {
      i[c] = i[W + c], j[c] = j[W + c], pair[c] = pair[W + c], buffered[c] = buffered[W + c];
      dx[c] = dx[W + c], dy[c] = dy[W + c], dz[c] = dz[W + c], dist2[c] = dist2[W + c];
      ri[c] = ri[W + c], rj[c] = rj[W + c];
    }
    count -= W;
  }
  // Fills the slots from count on with copies of the last pair, so that every lane gathers
  // from valid rows; their results are never used.
  void pad() {
    for (int c = count; c < W; ++c) {
      const int l = count - 1;
      i[c] = i[l], j[c] = j[l], pair[c] = pair[l];
      dx[c] = dx[l], dy[c] = dy[l], dz[c] = dz[l], dist2[c] = dist2[l], ri[c] = ri[l], rj[c] = rj[l];
    }
  }
};

// Results for W pairs, one array per component.
template <int W>
struct LaneResults {
  alignas(64) double fx[W], fy[W], fz[W];  // force on i
  alignas(64) double tix[W], tiy[W], tiz[W];  // torque on i
  alignas(64) double tjx[W], tjy[W], tjz[W];  // torque on j
  alignas(64) double sx[W], sy[W], sz[W], sliding[W];  // the advanced spring
  alignas(64) double normal_force[W];                  // ContactForce::normal_force
  alignas(64) double overlap[W], min_radius[W];  // the overlap fraction's terms (LargestOverlap::offer_overlap)
};

// Where the lanes gather the particles' data (the engine's own arrays, Vec3 as 3 doubles).
struct LaneSources {
  const double *velocity, *spin;
  const double* history;  // the pair list's ContactHistory records: spring x, y, z, then the sliding byte
  // Only for a damped law: the velocities at the step (StepDashpot) and 1 / m (0: kinematic).
  const double *step_velocity = nullptr, *inverse_mass = nullptr;
};
static_assert(sizeof(ContactHistory) == 4 * sizeof(double), "the lanes gather histories as 4 doubles");

// The parameters of the two shipped laws, flat. Hertz selects HertzNormal + MindlinShear,
// otherwise LinearNormal + LinearShear; both with TangentialSpring, and with or without the
// normal dashpot of the default scheme (StepDashpot).
struct LaneLaw {
  bool hertz = false;
  double kn = 0, kt = 0;  // linear
  bool scale_by_radius = false;
  double four_thirds_e = 0, eight_g = 0, two_e = 0;  // Hertz-Mindlin, folded as the scalar code folds them
  double mu_static = 0, mu_dynamic = 0;
  // RestitutionDamping::coefficient() is factor * beta * sqrt(k m*): factor * beta here (the
  // scalar code multiplies left to right, so the product is the same double).
  bool damped = false;
  double factor_beta = 0;
};
// The lane form has the normal spring with the velocity dashpot (StepDashpot; its force after
// a contact ends is the engine's, scalar) and the plain tangential spring: the overlap dashpot
// and the tangential dashpot run the scalar law.
template <class Law>
bool lane_form_covers(const Law& law) {
  return (law.damping.beta == 0.0 || !law.damping.by_overlap) && law.tangential.damping_ratio == 0.0;
}
template <class Law>
void lane_damping(const Law& law, LaneLaw& out) {
  out.damped = law.damping.beta != 0.0;
  out.factor_beta = law.damping.factor * law.damping.beta;
}
// Only the shipped laws have a lane form (false: run the scalar reference for this law).
inline bool lane_law(const LinearLaw& law, LaneLaw& out) {
  if (!lane_form_covers(law)) return false;
  out.hertz = false;
  out.kn = law.normal.kn;
  out.kt = law.tangential.stiffness.kt;
  // One flag in the lane form: both parts must agree (make_contact_model sets both from one key).
  if (law.normal.scale_by_radius != law.tangential.stiffness.scale_by_radius) return false;
  out.scale_by_radius = law.normal.scale_by_radius;
  out.mu_static = law.tangential.mu_static;
  out.mu_dynamic = law.tangential.mu_dynamic;
  lane_damping(law, out);
  return true;
}
inline bool lane_law(const HertzMindlinLaw& law, LaneLaw& out) {
  if (!lane_form_covers(law)) return false;
  out.hertz = true;
  out.four_thirds_e = 4.0 / 3.0 * law.normal.effective_modulus;
  out.eight_g = 8.0 * law.tangential.stiffness.effective_shear_modulus;
  out.two_e = 2.0 * law.normal.effective_modulus;
  out.mu_static = law.tangential.mu_static;
  out.mu_dynamic = law.tangential.mu_dynamic;
  lane_damping(law, out);
  return true;
}
template <class Law>
bool lane_law(const Law&, LaneLaw&) {
  return false;
}

// StepDashpot::force() of RestitutionDamping for W touching contacts: the dashpot force
// (positive: repulsive) from the centred velocity at the step (its normal part step_vn), with
// the touch step's share.
template <class L>
[[gnu::always_inline]] inline typename L::Real step_dashpot(const LaneLaw& law, double dt, typename L::Real overlap,
                                                           typename L::Real vn, typename L::Real stiffness,
                                                           typename L::Real inverse_mass_sum,
                                                           typename L::Real step_vn) {
  using R = typename L::Real;
  const auto k = [](double v) { return L::broadcast(v); };
  const R c = k(law.factor_beta) * L::sqrt(stiffness / inverse_mass_sum);
  if (dt == 0.0) return k(-1.0) * c * vn;  // no step: the instantaneous -c d' (RestitutionDamping::force)
  const R before = overlap + vn * k(dt);
  const R rise = overlap - L::select(before < k(0.0), k(0.0), before);  // d - std::max(before, 0)
  const R v = step_vn + k(0.5 * dt) * inverse_mass_sum * stiffness * rise;
  const R deep = k(-1.0) * c * v;  // (-c) v: negation is exact
  // The touch step's form only where a lane needs it (a contact that began this step; rare):
  // its division is one of the few the divider has to do per chunk.
  const auto began = lanes::negate(before >= k(0.0));
  if (!L::any(began)) return deep;
  const R touch = c * overlap / k(dt) - k(0.5) * c * v;
  return L::select(began, touch, deep);
}

#ifdef __AVX2__
#define GOUGE_VECTOR_FILTER 1
// What the lane pass's filter reads and writes, flat.
struct FilterSources {
  const double* position_radius;  // x, y, z, r per sphere (32-byte records)
  const std::int32_t *partner, *row;  // per candidate pair
  std::uint8_t* touching;             // per candidate pair
  const std::uint8_t* released;       // per candidate pair, or null (no dashpot)
  double edge[3];
  bool periodic[3];
};

// filter_candidates(L, f, k0, count, row_end, chunk): the filter for the candidate pairs
// k0 .. k0 + count - 1 (count <= W, ascending, of one block whose rows end before row_end), W
// at a time, with the scalar filter's arithmetic (Box::min_image as selects, |d|^2 as
// (d0^2 + d1^2) + d2^2, the test |d|^2 < (r_i + r_j)^2).
// A pair whose partner lies at row_end or beyond was evaluated in the cross-block phase: it
// is kept as buffered if it touches or has just released. The kept pairs are appended to the
// chunk in pair order and the touching flags of the block's own pairs updated. Returns false,
// and changes nothing, when one of the block's own pairs has just separated: its spring is
// to be forgotten and perhaps a release force added in its place, which the caller's scalar
// filter does pair by pair.


// The filter's geometry of W candidates (rows i_ids, partners j_ids): both records, the branch
// vector d (min image), |d|^2 and r_i + r_j.
template <class L>
[[gnu::always_inline]] inline void filter_geometry(const FilterSources& f, const std::int32_t* i_ids,
                                                   const std::int32_t* j_ids, typename L::Real* xi,
                                                   typename L::Real* xj, typename L::Real* d, typename L::Real& dist2,
                                                   typename L::Real& rs) {
  L::load_records(f.position_radius, j_ids, 4, xj, 4);
  L::load_records(f.position_radius, i_ids, 4, xi, 4);
  for (int a = 0; a < 3; ++a) {
    d[a] = xj[a] - xi[a];
    if (f.periodic[a]) d[a] = lanes::min_image<L>(d[a], f.edge[a]);
  }
  dist2 = (d[0] * d[0] + d[1] * d[1]) + d[2] * d[2];
  rs = xi[3] + xj[3];
}

// Appends the kept candidates' fields to the chunk through put (W doubles) and put_ids (W ids),
// which compress them; a buffered slot's lanes are computed and dropped, so it gets a harmless
// geometry (as in the scalar filter).
template <class L, class Put, class PutIds, class IdLanes, int W>
[[gnu::always_inline]] inline void append_kept(ContactChunk<W>& chunk, const Put& put, const PutIds& put_ids,
                                               typename L::Mask buffered, IdLanes i, IdLanes j, IdLanes pair,
                                               IdLanes buffered_ids, const typename L::Real* d, typename L::Real dist2,
                                               typename L::Real ri, typename L::Real rj) {
  const auto one = L::broadcast(1.0), zero = L::broadcast(0.0);
  put_ids(chunk.i, i);
  put_ids(chunk.j, j);
  put_ids(chunk.pair, pair);
  put_ids(chunk.buffered, buffered_ids);
  put(chunk.dx, L::select(buffered, one, d[0]));
  put(chunk.dy, L::select(buffered, zero, d[1]));
  put(chunk.dz, L::select(buffered, zero, d[2]));
  put(chunk.dist2, L::select(buffered, one, dist2));
  put(chunk.ri, ri);
  put(chunk.rj, rj);
}

[[gnu::always_inline]] inline bool filter_candidates(lanes::Avx2, const FilterSources& f, std::int32_t k0, int count,
                                                     std::int32_t row_end, ContactChunk<4>& chunk) {
  using L = lanes::Avx2;
  using R = L::Real;
  // Ids beyond count repeat the last one, so that every lane loads a valid record.
  const std::int32_t *j_ids = f.partner + k0, *i_ids = f.row + k0;
  alignas(16) std::int32_t j_last[4], i_last[4];
  if (count < 4) {
    for (int l = 0; l < 4; ++l) j_last[l] = j_ids[std::min(l, count - 1)], i_last[l] = i_ids[std::min(l, count - 1)];
    j_ids = j_last, i_ids = i_last;
  }
  const __m128i j = _mm_loadu_si128(reinterpret_cast<const __m128i*>(j_ids));
  const __m128i i = _mm_loadu_si128(reinterpret_cast<const __m128i*>(i_ids));
  R xj[4], xi[4], d[3], dist2, rs;
  filter_geometry<L>(f, i_ids, j_ids, xi, xj, d, dist2, rs);
  const unsigned valid = (1u << count) - 1u;
  const unsigned own =
      valid & static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmplt_epi32(j, _mm_set1_epi32(row_end)))));
  const unsigned beyond = valid & ~own;
  const unsigned touch = own & L::bits(dist2 < rs * rs);
  unsigned touched = 0;
  for (int l = 0; l < count; ++l) touched |= static_cast<unsigned>(f.touching[k0 + l] != 0) << l;
  if (own & touched & ~touch) return false;
  for (int l = 0; l < count; ++l)
    if (own >> l & 1u) f.touching[k0 + l] = static_cast<std::uint8_t>(touch >> l & 1u);
  unsigned released = 0;
  if (f.released)
    for (int l = 0; l < count; ++l) released |= static_cast<unsigned>(f.released[k0 + l] != 0) << l;
  const unsigned keep = touch | (beyond & (touched | released));
  if (!keep) return true;
  const int c = chunk.count;
  const __m256i pick_doubles = _mm256_load_si256(reinterpret_cast<const __m256i*>(lanes::kCompress4.doubles[keep]));
  const auto put_ids = [&](std::int32_t* out, __m128i v) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + c), lanes::compress_ids4(v, keep));
  };
  const auto put = [&](double* out, R v) {
    _mm256_storeu_pd(out + c, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v.v), pick_doubles)));
  };
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i buffered_ids = _mm_and_si128(_mm_srlv_epi32(_mm_set1_epi32(static_cast<int>(beyond)), lane), _mm_set1_epi32(1));
  append_kept<L>(chunk, put, put_ids, L::from_bits(beyond), i, j, _mm_add_epi32(_mm_set1_epi32(k0), lane), buffered_ids,
                 d, dist2, xi[3], xj[3]);
  chunk.count = c + __builtin_popcount(keep);
  return true;
}
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
#define GOUGE_AVX512_LANES 1
[[gnu::always_inline]] inline bool filter_candidates(lanes::Avx512, const FilterSources& f, std::int32_t k0, int count,
                                                     std::int32_t row_end, ContactChunk<8>& chunk) {
  const __mmask8 valid = static_cast<__mmask8>(count >= 8 ? 0xff : (1u << count) - 1u);
  // Ids beyond count repeat the last one, so that every lane loads a valid record.
  alignas(32) std::int32_t j_ids[8], i_ids[8];
  const __m256i last = _mm256_set1_epi32(count - 1);
  const __m256i lane = _mm256_min_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), last);
  const __m256i j = _mm256_permutexvar_epi32(lane, _mm256_maskz_loadu_epi32(valid, f.partner + k0));
  const __m256i i = _mm256_permutexvar_epi32(lane, _mm256_maskz_loadu_epi32(valid, f.row + k0));
  _mm256_store_si256(reinterpret_cast<__m256i*>(j_ids), j);
  _mm256_store_si256(reinterpret_cast<__m256i*>(i_ids), i);
  using L = lanes::Avx512;
  using R = L::Real;
  R xj[4], xi[4], d[3], dist2, rs;
  filter_geometry<L>(f, i_ids, j_ids, xi, xj, d, dist2, rs);
  const __mmask8 own = valid & _mm256_cmplt_epi32_mask(j, _mm256_set1_epi32(row_end));
  const __mmask8 beyond = valid & static_cast<__mmask8>(~own);
  const __mmask8 touch = own & (dist2 < rs * rs);
  const __m128i was = _mm_maskz_loadu_epi8(valid, f.touching + k0);
  const __mmask8 touched = static_cast<__mmask8>(_mm_test_epi8_mask(was, was));
  if (own & touched & static_cast<__mmask8>(~touch)) return false;
  _mm_mask_storeu_epi8(f.touching + k0, own, _mm_maskz_set1_epi8(touch, 1));
  __mmask8 released = 0;
  if (f.released) {
    const __m128i r = _mm_maskz_loadu_epi8(beyond, f.released + k0);
    released = static_cast<__mmask8>(_mm_test_epi8_mask(r, r));
  }
  const __mmask8 keep = touch | (beyond & (touched | released));
  if (!keep) return true;
  const int c = chunk.count;
  // The register form of compress and a plain store: the memory form is microcoded on AMD.
  const auto put_ids = [&](std::int32_t* out, __m256i v) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + c), _mm256_maskz_compress_epi32(keep, v));
  };
  const auto put = [&](double* out, R v) { _mm512_storeu_pd(out + c, _mm512_maskz_compress_pd(keep, v.v)); };
  append_kept<L>(chunk, put, put_ids, beyond, i, j,
                 _mm256_add_epi32(_mm256_set1_epi32(k0), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)),
                 _mm256_maskz_set1_epi32(beyond, 1), d, dist2, xi[3], xj[3]);
  chunk.count = c + __builtin_popcount(keep);
  return true;
}
#endif

// What the law reads of W touching contacts, from a pair's geometry or a wall's (ContactGeometry).
template <class L>
struct LaneGeometry {
  using R = typename L::Real;
  R n0, n1, n2, overlap, arm_i, arm_j;
  R vn, vt0, vt1, vt2, twist;
  R radius_sum;        // r_i + r_j: the linear law's stiffness scaled by radius (a wall: 2 r_i)
  R effective_radius;  // r_i r_j / (r_i + r_j): Hertz (a wall: r_i)
  R inverse_mass_sum, step_vn;  // only for a damped law (StepDashpot)
  R min_radius;        // the overlap fraction's denominator (LargestOverlap::offer_overlap)
};

// ContactLaw::evaluate() for W contacts of geometry g, whose histories are the 4-double records
// history[ids[l]] (advanced springs and sliding flags into out, not stored back).
template <class L>
[[gnu::always_inline]] inline void law_lanes(const LaneLaw& law, const LaneGeometry<L>& g, const double* history_records,
                                             const std::int32_t* ids, double spring_dt, LaneResults<L::width>& out) {
  using R = typename L::Real;
  const auto k = [](double v) { return L::broadcast(v); };
  const auto dot = [](R a0, R a1, R a2, R b0, R b1, R b2) { return (a0 * b0 + a1 * b1) + a2 * b2; };
  const R n0 = g.n0, n1 = g.n1, n2 = g.n2, overlap = g.overlap;

  // Normal part (ContactLaw::evaluate)
  R force, kt, normal_stiffness;
  if (law.hertz) {
    const R root = L::sqrt(g.effective_radius * overlap);
    force = k(law.four_thirds_e) * root * overlap;
    kt = k(law.eight_g) * root;
    normal_stiffness = k(law.two_e) * root;
  } else {
    const R stiffness = law.scale_by_radius ? k(law.kn) * g.radius_sum * k(0.25) : k(law.kn);
    force = stiffness * overlap;
    kt = law.scale_by_radius ? k(law.kt) * g.radius_sum * k(0.25) : k(law.kt);
    normal_stiffness = stiffness;
  }
  R fn = force;
  if (law.damped)
    fn = fn + step_dashpot<L>(law, spring_dt, overlap, g.vn, normal_stiffness, g.inverse_mass_sum, g.step_vn);
  const R fn_cap = L::select(fn < k(0.0), k(0.0), fn);  // std::max(fn, 0.0)

  // TangentialSpring::evaluate: keep the spring in the tangent plane, restore its length, turn it.
  R history[4];  // spring x, y, z and the word that starts with the sliding byte
  L::load_records(history_records, ids, 4, history, 4);
  R s0 = history[0], s1 = history[1], s2 = history[2];
  const R len2 = dot(s0, s1, s2, s0, s1, s2);
  const auto loaded = len2 > k(0.0);
  if (L::any(loaded)) {
    const R along = dot(n0, n1, n2, s0, s1, s2);
    R p0 = s0 - n0 * along, p1 = s1 - n1 * along, p2 = s2 - n2 * along;
    const R x = along * along / len2;
    const R series = k(1.0) + x * (k(0.5) + k(0.375) * x);
    // The exact restore only when a loaded lane needs it (the contact turned a lot this step).
    const auto needs_exact = lanes::both(loaded, lanes::negate(x < k(1e-4)));
    R scale = series;
    if (L::any(needs_exact)) {
      const R proj2 = dot(p0, p1, p2, p0, p1, p2);
      const R exact = L::select(proj2 > k(0.0), L::sqrt(len2 / proj2), k(1.0));
      scale = L::select(needs_exact, exact, series);
    }
    p0 = p0 * scale;
    p1 = p1 * scale;
    p2 = p2 * scale;
    R sn, cs;
    lanes::sin_cos<L>(g.twist, loaded, sn, cs);
    const auto turns = lanes::both(loaded, g.twist != k(0.0));
    const R q0 = p0 * cs + (n1 * p2 - n2 * p1) * sn;
    const R q1 = p1 * cs + (n2 * p0 - n0 * p2) * sn;
    const R q2 = p2 * cs + (n0 * p1 - n1 * p0) * sn;
    s0 = L::select(loaded, L::select(turns, q0, p0), s0);
    s1 = L::select(loaded, L::select(turns, q1, p1), s1);
    s2 = L::select(loaded, L::select(turns, q2, p2), s2);
  }
  s0 = s0 + g.vt0 * k(spring_dt);
  s1 = s1 + g.vt1 * k(spring_dt);
  s2 = s2 + g.vt2 * k(spring_dt);

  // Coulomb cap
  R f0 = kt * s0, f1 = kt * s1, f2 = kt * s2;
  const auto was_sliding = L::low_byte_set(history[3]);
  const R limit = L::select(was_sliding, k(law.mu_dynamic), k(law.mu_static)) * fn_cap;
  const R f_sq = dot(f0, f1, f2, f0, f1, f2);
  const auto slides = f_sq > limit * limit;
  if (L::any(slides)) {
    const R cap = k(law.mu_dynamic) * fn_cap / L::sqrt(f_sq);
    const R c0 = f0 * cap, c1 = f1 * cap, c2 = f2 * cap;
    const auto stiff = kt > k(0.0);
    s0 = L::select(slides, L::select(stiff, c0 / kt, k(0.0)), s0);
    s1 = L::select(slides, L::select(stiff, c1 / kt, k(0.0)), s1);
    s2 = L::select(slides, L::select(stiff, c2 / kt, k(0.0)), s2);
    f0 = L::select(slides, c0, f0);
    f1 = L::select(slides, c1, f1);
    f2 = L::select(slides, c2, f2);
  }

  // force on i = F_t - fn n; torques from the tangential force alone
  L::store(out.fx, f0 - fn * n0);
  L::store(out.fy, f1 - fn * n1);
  L::store(out.fz, f2 - fn * n2);
  const R a0 = n1 * f2 - n2 * f1, a1 = n2 * f0 - n0 * f2, a2x = n0 * f1 - n1 * f0;
  L::store(out.tix, g.arm_i * a0);
  L::store(out.tiy, g.arm_i * a1);
  L::store(out.tiz, g.arm_i * a2x);
  L::store(out.tjx, g.arm_j * a0);
  L::store(out.tjy, g.arm_j * a1);
  L::store(out.tjz, g.arm_j * a2x);
  L::store(out.sx, s0);
  L::store(out.sy, s1);
  L::store(out.sz, s2);
  L::store(out.sliding, L::select(slides, k(1.0), k(0.0)));
  L::store(out.normal_force, fn);
  L::store(out.overlap, overlap);
  L::store(out.min_radius, g.min_radius);
}

// The law for the W pairs of chunk b: pair_contact()'s geometry, then law_lanes().
template <class L>
[[gnu::always_inline]] inline void contact_lanes(const LaneLaw& law, const ContactChunk<L::width>& b,
                                                 const LaneSources& src, double spring_dt,
                                                 LaneResults<L::width>& out) {
  using R = typename L::Real;
  const auto k = [](double v) { return L::broadcast(v); };
  const auto dot = [](R a0, R a1, R a2, R b0, R b1, R b2) { return (a0 * b0 + a1 * b1) + a2 * b2; };

  const R d0 = L::load(b.dx), d1 = L::load(b.dy), d2 = L::load(b.dz);
  const R ri = L::load(b.ri), rj = L::load(b.rj);
  R vi[3], vj[3], wi[3], wj[3];
  L::load_records(src.velocity, b.i, 3, vi, 3);
  L::load_records(src.velocity, b.j, 3, vj, 3);
  L::load_records(src.spin, b.i, 3, wi, 3);
  L::load_records(src.spin, b.j, 3, wj, 3);
  const R vi0 = vi[0], vi1 = vi[1], vi2 = vi[2], vj0 = vj[0], vj1 = vj[1], vj2 = vj[2];
  const R wi0 = wi[0], wi1 = wi[1], wi2 = wi[2], wj0 = wj[0], wj1 = wj[1], wj2 = wj[2];

  // pair_contact()
  LaneGeometry<L> g;
  const R dist = L::sqrt(L::load(b.dist2));
  const R rs = ri + rj;
  const R inv_dist = k(1.0) / dist;
  const R n0 = d0 * inv_dist, n1 = d1 * inv_dist, n2 = d2 * inv_dist;
  g.n0 = n0, g.n1 = n1, g.n2 = n2;
  g.overlap = rs - dist;
  g.arm_i = ri - k(0.5) * g.overlap, g.arm_j = rj - k(0.5) * g.overlap;
  // vrel = (v_j - a_j w_j x n) - (v_i + a_i w_i x n)
  const R vr0 = (vj0 - g.arm_j * (wj1 * n2 - wj2 * n1)) - (vi0 + g.arm_i * (wi1 * n2 - wi2 * n1));
  const R vr1 = (vj1 - g.arm_j * (wj2 * n0 - wj0 * n2)) - (vi1 + g.arm_i * (wi2 * n0 - wi0 * n2));
  const R vr2 = (vj2 - g.arm_j * (wj0 * n1 - wj1 * n0)) - (vi2 + g.arm_i * (wi0 * n1 - wi1 * n0));
  g.vn = dot(vr0, vr1, vr2, n0, n1, n2);
  g.vt0 = vr0 - g.vn * n0, g.vt1 = vr1 - g.vn * n1, g.vt2 = vr2 - g.vn * n2;
  g.twist = k(0.5) * dot(wi0 + wj0, wi1 + wj1, wi2 + wj2, n0, n1, n2) * k(spring_dt);
  g.radius_sum = rs;
  g.effective_radius = law.hertz ? ri * rj / rs : k(0.0);
  g.inverse_mass_sum = g.step_vn = k(0.0);  // read only by a damped law
  if (law.damped) {
    g.inverse_mass_sum = L::gather(src.inverse_mass, b.i, 1, 0) + L::gather(src.inverse_mass, b.j, 1, 0);
    // g.step_normal_velocity = (u_j - u_i) . n
    R ui[3], uj[3];
    L::load_records(src.step_velocity, b.i, 3, ui, 3);
    L::load_records(src.step_velocity, b.j, 3, uj, 3);
    g.step_vn = ((uj[0] - ui[0]) * n0 + (uj[1] - ui[1]) * n1) + (uj[2] - ui[2]) * n2;
  }
  g.min_radius = L::select(rj < ri, rj, ri);  // std::min(ri, rj)
  law_lanes<L>(law, g, src.history, b.pair, spring_dt, out);
}

// Up to W touching wall contacts in contact order: the contact, its sphere and radius, the
// gap from the sphere's centre to the plane, and the wall's inward normal and velocity.
template <int W>
struct WallChunk {
  alignas(64) std::int32_t contact[W], i[W];
  alignas(64) double radius[W], gap[W], nx[W], ny[W], nz[W], ux[W], uy[W], uz[W];  // u: the wall's velocity
  int count = 0;
  // Fills the slots from count on with copies of the last contact (results unused).
  void pad() {
    for (int c = count; c < W; ++c) {
      const int l = count - 1;
      contact[c] = contact[l], i[c] = i[l], radius[c] = radius[l], gap[c] = gap[l];
      nx[c] = nx[l], ny[c] = ny[l], nz[c] = nz[l], ux[c] = ux[l], uy[c] = uy[l], uz[c] = uz[l];
    }
  }
};

// The law for the W wall contacts of chunk b, with wall_block()'s geometry (the contact normal
// -n_wall, the contact point on the plane, the wall moving and not turning), whose histories
// are the 4-double records history[contact].
template <class L>
[[gnu::always_inline]] inline void wall_lanes(const LaneLaw& law, const WallChunk<L::width>& b, const LaneSources& src,
                                              double spring_dt, LaneResults<L::width>& out) {
  using R = typename L::Real;
  const auto k = [](double v) { return L::broadcast(v); };
  const auto dot = [](R a0, R a1, R a2, R b0, R b1, R b2) { return (a0 * b0 + a1 * b1) + a2 * b2; };
  R v[3], w[3];
  L::load_records(src.velocity, b.i, 3, v, 3);
  L::load_records(src.spin, b.i, 3, w, 3);
  const R ri = L::load(b.radius), gap = L::load(b.gap);
  const R zero = k(0.0), minus_zero = k(-0.0);
  LaneGeometry<L> g;
  // -n_wall as the scalar negation, signed zeros included: -0 - x is -x for every x.
  const R n0 = minus_zero - L::load(b.nx), n1 = minus_zero - L::load(b.ny), n2 = minus_zero - L::load(b.nz);
  const R u0 = L::load(b.ux), u1 = L::load(b.uy), u2 = L::load(b.uz);
  g.n0 = n0, g.n1 = n1, g.n2 = n2;
  g.overlap = ri - gap;
  g.arm_i = gap, g.arm_j = gap;  // arm_j unused: the wall takes no torque
  // vrel = u_wall - (v + gap w x n)
  const R vr0 = u0 - (v[0] + gap * (w[1] * n2 - w[2] * n1));
  const R vr1 = u1 - (v[1] + gap * (w[2] * n0 - w[0] * n2));
  const R vr2 = u2 - (v[2] + gap * (w[0] * n1 - w[1] * n0));
  g.vn = dot(vr0, vr1, vr2, n0, n1, n2);
  g.vt0 = vr0 - g.vn * n0, g.vt1 = vr1 - g.vn * n1, g.vt2 = vr2 - g.vn * n2;
  g.twist = zero;
  g.radius_sum = ri + ri;
  g.effective_radius = ri;
  g.inverse_mass_sum = g.step_vn = zero;  // read only by a damped law
  if (law.damped) {
    g.inverse_mass_sum = L::gather(src.inverse_mass, b.i, 1, 0);
    R s[3];
    L::load_records(src.step_velocity, b.i, 3, s, 3);
    g.step_vn = dot(u0 - s[0], u1 - s[1], u2 - s[2], n0, n1, n2);
  }
  g.min_radius = ri;
  law_lanes<L>(law, g, src.history, b.contact, spring_dt, out);
}

}  // namespace gouge
