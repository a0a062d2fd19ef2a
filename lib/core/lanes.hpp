// Small SIMD value types for the contact kernel: W doubles side by side, with the few
// operations the kernel needs (the scalar path is the contact law itself, not a lane type).
// Every operation is the IEEE one of the scalar code (add, mul, div, sqrt are correctly
// rounded in both; no FMA, no reciprocal estimates), so a lane computes exactly the bits the
// scalar reference computes for the same contact.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.hpp"

#if defined(__AVX2__) || defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace gouge::lanes {

#ifdef __AVX2__
struct Avx2 {
  struct Real {
    __m256d v;
  };
  struct Mask {
    __m256d m;  // all-ones lanes are set
  };
  using Ids = const std::int32_t*;
  static constexpr int width = 4;
  static Real load(const double* p) { return {_mm256_loadu_pd(p)}; }
  static void store(double* p, Real a) { _mm256_storeu_pd(p, a.v); }
  static Real broadcast(double v) { return {_mm256_set1_pd(v)}; }
  // Four scalar loads joined: AVX2's gather instruction is slower on AMD's cores.
  static Real gather(const double* base, Ids ids, int stride, int field) {
    const auto at = [&](int l) { return base + static_cast<std::ptrdiff_t>(stride) * ids[l] + field; };
    const __m128d low = _mm_loadh_pd(_mm_load_sd(at(0)), at(1)), high = _mm_loadh_pd(_mm_load_sd(at(2)), at(3));
    return {_mm256_insertf128_pd(_mm256_castpd128_pd256(low), high, 1)};
  }
  // The records base + ids[l] * stride (stride 3 or 4 doubles) as 3 or 4 lanes of fields: one
  // load per lane and a 4 x 4 transpose, where gathers would load every field on its own;
  // nothing past a 3-double record is read (nothing past an array's end).
  [[gnu::always_inline]] static void load_records(const double* base, Ids ids, int stride, Real* field, int fields) {
    // A 4-double record in one load; a 3-double one as two (x y, then z): faster on Zen 2 than
    // a masked load (1.04x to 1.08x a dense step).
    const auto row = [&](int l) {
      const double* r = base + static_cast<std::ptrdiff_t>(stride) * ids[l];
      if (fields == 4) return _mm256_loadu_pd(r);
      return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r)), _mm_load_sd(r + 2), 1);
    };
    const __m256d r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // x0 x1 z0 z1, y0 y1 w0 w1
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    field[0] = {_mm256_permute2f128_pd(t0, t2, 0x20)};
    field[1] = {_mm256_permute2f128_pd(t1, t3, 0x20)};
    field[2] = {_mm256_permute2f128_pd(t0, t2, 0x31)};
    if (fields == 4) field[3] = {_mm256_permute2f128_pd(t1, t3, 0x31)};
  }
  // Lanes whose byte at p[l] has one of `bits` set.
  static Mask bytes_have(const std::uint8_t* p, std::uint8_t bits) {
    std::int32_t four;
    std::memcpy(&four, p, sizeof four);
    const __m256i b = _mm256_and_si256(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(four)), _mm256_set1_epi64x(bits));
    return {_mm256_castsi256_pd(_mm256_xor_si256(_mm256_cmpeq_epi64(b, _mm256_setzero_si256()), _mm256_set1_epi64x(-1)))};
  }
  // Four consecutive 3-vectors (12 doubles at p) as their x, y and z lanes, and back. With the
  // 128-bit halves a = [x0 y0 | z0 x1], b = [y1 z1 | x2 y2], c = [z2 x3 | y3 z3]:
  // x = [a0 a3 | b2 c1], y = [a1 b0 | b3 c2], z = [a2 b1 | c0 c3].
  static void load_xyz(const double* p, Real* xyz) {
    const __m256d a = _mm256_loadu_pd(p), b = _mm256_loadu_pd(p + 4), c = _mm256_loadu_pd(p + 8);
    const __m256d ab = _mm256_permute2f128_pd(a, b, 0x21), bc = _mm256_permute2f128_pd(b, c, 0x21);
    const __m256d a_b = _mm256_blend_pd(a, b, 0xc);      // a0 a1 | b2 b3
    const __m256d ab_bc = _mm256_blend_pd(ab, bc, 0xc);  // a2 a3 | c0 c1
    const __m256d b_c = _mm256_blend_pd(b, c, 0xc);      // b0 b1 | c2 c3
    xyz[0] = {_mm256_shuffle_pd(a_b, ab_bc, 0xa)};
    xyz[1] = {_mm256_shuffle_pd(a_b, b_c, 0x5)};
    xyz[2] = {_mm256_shuffle_pd(ab_bc, b_c, 0xa)};
  }
  static void store_xyz(double* p, const Real* xyz) {
    const __m256d x = xyz[0].v, y = xyz[1].v, z = xyz[2].v;
    const __m256d a_b = _mm256_unpacklo_pd(x, y);        // x0 y0 | x2 y2
    const __m256d b_c = _mm256_unpackhi_pd(y, z);        // y1 z1 | y3 z3
    const __m256d ab_bc = _mm256_shuffle_pd(z, x, 0xa);  // z0 x1 | z2 x3
    _mm256_storeu_pd(p, _mm256_permute2f128_pd(a_b, ab_bc, 0x20));
    _mm256_storeu_pd(p + 4, _mm256_permute2f128_pd(b_c, a_b, 0x30));
    _mm256_storeu_pd(p + 8, _mm256_permute2f128_pd(ab_bc, b_c, 0x31));
  }
  // Four consecutive 4-double records (16 doubles at p) as their four fields' lanes, and back
  // (a 4 x 4 transpose either way).
  static void transpose4(const __m256d* in, Real* out) {
    const __m256d t0 = _mm256_unpacklo_pd(in[0], in[1]), t1 = _mm256_unpackhi_pd(in[0], in[1]);
    const __m256d t2 = _mm256_unpacklo_pd(in[2], in[3]), t3 = _mm256_unpackhi_pd(in[2], in[3]);
    out[0] = {_mm256_permute2f128_pd(t0, t2, 0x20)};
    out[1] = {_mm256_permute2f128_pd(t1, t3, 0x20)};
    out[2] = {_mm256_permute2f128_pd(t0, t2, 0x31)};
    out[3] = {_mm256_permute2f128_pd(t1, t3, 0x31)};
  }
  static void load_records4(const double* p, Real* field) {
    const __m256d rows[4] = {_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4), _mm256_loadu_pd(p + 8), _mm256_loadu_pd(p + 12)};
    transpose4(rows, field);
  }
  static void store_records4(double* p, const Real* field) {
    const __m256d fields[4] = {field[0].v, field[1].v, field[2].v, field[3].v};
    Real rows[4];
    transpose4(fields, rows);
    for (int r = 0; r < 4; ++r) _mm256_storeu_pd(p + 4 * r, rows[r].v);
  }
  // Lanes whose low byte is non-zero (a flag byte at the start of an 8-byte word, as loaded).
  static Mask low_byte_set(Real word) {
    const __m256i w = _mm256_castpd_si256(word.v);
    const __m256i zero = _mm256_cmpeq_epi64(_mm256_and_si256(w, _mm256_set1_epi64x(0xff)), _mm256_setzero_si256());
    return {_mm256_castsi256_pd(_mm256_xor_si256(zero, _mm256_set1_epi64x(-1)))};
  }
  static Real sqrt(Real a) { return {_mm256_sqrt_pd(a.v)}; }
  static Real select(Mask m, Real a, Real b) { return {_mm256_blendv_pd(b.v, a.v, m.m)}; }
  static bool any(Mask m) { return _mm256_movemask_pd(m.m) != 0; }
  static Mask every() { return {_mm256_castsi256_pd(_mm256_set1_epi64x(-1))}; }
  static Mask none() { return {_mm256_setzero_pd()}; }
  static unsigned bits(Mask m) { return static_cast<unsigned>(_mm256_movemask_pd(m.m)); }
  static Mask from_bits(unsigned m) {  // lane l set where bit l of m is
    const __m256i lane_bit = _mm256_and_si256(_mm256_set1_epi64x(m), _mm256_setr_epi64x(1, 2, 4, 8));
    return {_mm256_castsi256_pd(_mm256_cmpgt_epi64(lane_bit, _mm256_setzero_si256()))};
  }
};
inline Avx2::Real operator+(Avx2::Real a, Avx2::Real b) { return {_mm256_add_pd(a.v, b.v)}; }
inline Avx2::Real operator-(Avx2::Real a, Avx2::Real b) { return {_mm256_sub_pd(a.v, b.v)}; }
inline Avx2::Real operator*(Avx2::Real a, Avx2::Real b) { return {_mm256_mul_pd(a.v, b.v)}; }
inline Avx2::Real operator/(Avx2::Real a, Avx2::Real b) { return {_mm256_div_pd(a.v, b.v)}; }
inline Avx2::Mask operator<(Avx2::Real a, Avx2::Real b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline Avx2::Mask operator>(Avx2::Real a, Avx2::Real b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline Avx2::Mask operator>=(Avx2::Real a, Avx2::Real b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
inline Avx2::Mask operator!=(Avx2::Real a, Avx2::Real b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_NEQ_UQ)}; }
inline Avx2::Mask operator<=(Avx2::Real a, Avx2::Real b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }

// AVX2 has no compress: for each 4-bit keep mask, the kept lanes in order as indices for
// _mm256_permutevar8x32 (of doubles: two 32-bit halves per lane; of 32-bit ids: one).
struct CompressTables {
  alignas(32) std::int32_t doubles[16][8];
  alignas(32) std::int32_t ids[16][8];
  constexpr CompressTables() : doubles{}, ids{} {
    for (int m = 0; m < 16; ++m)
      for (int l = 0, n = 0; l < 4; ++l)
        if (m >> l & 1) {
          doubles[m][2 * n] = 2 * l, doubles[m][2 * n + 1] = 2 * l + 1, ids[m][n] = l;
          ++n;
        }
  }
};
inline constexpr CompressTables kCompress4{};
// The lanes of v whose bit is set in keep (of 4), packed to the front.
inline __m128i compress_ids4(__m128i v, unsigned keep) {
  const __m256i pick = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress4.ids[keep]));
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castsi128_si256(v), pick));
}
#endif

#ifdef __AVX512F__
struct Avx512 {
  struct Real {
    __m512d v;
  };
  using Mask = __mmask8;
  using Ids = const std::int32_t*;
  static constexpr int width = 8;
  static Real load(const double* p) { return {_mm512_loadu_pd(p)}; }
  static void store(double* p, Real a) { _mm512_storeu_pd(p, a.v); }
  static Real broadcast(double v) { return {_mm512_set1_pd(v)}; }
  static Real gather(const double* base, Ids ids, int stride, int field) {
    const __m256i i = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ids));
    const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(i, _mm256_set1_epi32(stride)), _mm256_set1_epi32(field));
    // The masked forms with an explicit source: GCC 12's plain forms pass an undefined
    // vector through and warn (-Wmaybe-uninitialized) wherever they are inlined.
    return {_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, at, base, 8)};
  }
  // As Avx2::load_records for 8 lanes: lanes l and l + 4 share a register, then two unpacks
  // and a two-source permute per field. Masked-off elements of a load do not fault.
  static void load_records(const double* base, Ids ids, int stride, Real* field, int fields) {
    const __mmask8 mask = fields == 4 ? 0xf : 0x7;
    const auto row = [&](int l) { return _mm256_maskz_loadu_pd(mask, base + static_cast<std::ptrdiff_t>(stride) * ids[l]); };
    // The masked forms with an explicit source, as in gather() (GCC 12's plain ones warn).
    const __m512d zero = _mm512_setzero_pd();
    const auto pair = [&](int l) {
      const __m512d low = _mm512_maskz_loadu_pd(mask, base + static_cast<std::ptrdiff_t>(stride) * ids[l]);
      return _mm512_mask_insertf64x4(zero, 0xff, low, row(l + 4), 1);
    };
    const auto lo = [&](__m512d x, __m512d y) { return _mm512_mask_unpacklo_pd(zero, 0xff, x, y); };
    const auto hi = [&](__m512d x, __m512d y) { return _mm512_mask_unpackhi_pd(zero, 0xff, x, y); };
    const __m512d a = pair(0), b = pair(1), c = pair(2), d = pair(3);
    const __m512d ab_lo = lo(a, b), ab_hi = hi(a, b);  // x0 x1 z0 z1 x4 x5 z4 z5; y0 y1 w0 w1 ...
    const __m512d cd_lo = lo(c, d), cd_hi = hi(c, d);
    const __m512i first = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    field[0] = {_mm512_permutex2var_pd(ab_lo, first, cd_lo)};
    field[1] = {_mm512_permutex2var_pd(ab_hi, first, cd_hi)};
    field[2] = {_mm512_permutex2var_pd(ab_lo, second, cd_lo)};
    if (fields == 4) field[3] = {_mm512_permutex2var_pd(ab_hi, second, cd_hi)};
  }
  static Mask low_byte_set(Real word) {
    return _mm512_test_epi64_mask(_mm512_castpd_si512(word.v), _mm512_set1_epi64(0xff));
  }
  // Lanes whose byte at p[l] has one of `bits` set.
  static Mask bytes_have(const std::uint8_t* p, std::uint8_t bits) {
    const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
    return static_cast<Mask>(_mm_test_epi8_mask(b, _mm_set1_epi8(static_cast<char>(bits))));
  }
  // Eight consecutive 3-vectors (24 doubles at p) as their x, y and z lanes, and back.
  static void load_xyz(const double* p, Real* xyz) {
    const __m512d a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16);
    // x: a0 a3 a6 b1 b4 b7 c2 c5; y: a1 a4 a7 b2 b5 c0 c3 c6; z: a2 a5 b0 b3 b6 c1 c4 c7
    const auto pick = [&](__m512i from_ab, __mmask8 from_c, __m512i index_c) {
      return Real{_mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(a, from_ab, b), from_c, index_c, c)};
    };
    xyz[0] = pick(_mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), 0xc0, _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 2, 5));
    xyz[1] = pick(_mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), 0xe0, _mm512_setr_epi64(0, 0, 0, 0, 0, 0, 3, 6));
    xyz[2] = pick(_mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), 0xe0, _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 4, 7));
  }
  static void store_xyz(double* p, const Real* xyz) {
    const __m512d x = xyz[0].v, y = xyz[1].v, z = xyz[2].v;
    // Each output register takes x and y lanes from (x, y), then its z lanes from z.
    const auto put = [&](double* out, __m512i from_xy, __mmask8 from_z, __m512i index_z) {
      _mm512_storeu_pd(out, _mm512_mask_permutexvar_pd(_mm512_permutex2var_pd(x, from_xy, y), from_z, index_z, z));
    };
    put(p, _mm512_setr_epi64(0, 8, 0, 1, 9, 0, 2, 10), 0x24, _mm512_setr_epi64(0, 0, 0, 0, 0, 1, 0, 0));
    put(p + 8, _mm512_setr_epi64(0, 3, 11, 0, 4, 12, 0, 5), 0x49, _mm512_setr_epi64(2, 0, 0, 3, 0, 0, 4, 0));
    put(p + 16, _mm512_setr_epi64(13, 0, 6, 14, 0, 7, 15, 0), 0x92, _mm512_setr_epi64(0, 5, 0, 0, 6, 0, 0, 7));
  }
  // Eight consecutive 4-double records (32 doubles at p) as their four fields' lanes, and back.
  static void load_records4(const double* p, Real* field) {
    const __m512d zero = _mm512_setzero_pd();
    const auto lo = [&](__m512d a, __m512d b) { return _mm512_mask_unpacklo_pd(zero, 0xff, a, b); };
    const auto hi = [&](__m512d a, __m512d b) { return _mm512_mask_unpackhi_pd(zero, 0xff, a, b); };
    // a: records 0, 1; b: 2, 3; c: 4, 5; d: 6, 7 (x y z w each).
    const __m512d a = _mm512_loadu_pd(p), b = _mm512_loadu_pd(p + 8), c = _mm512_loadu_pd(p + 16),
                  d = _mm512_loadu_pd(p + 24);
    // Records 0, 2, 4, 6 and 1, 3, 5, 7, each as its 256-bit halves: xy | zw.
    const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), odd = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    const __m512d ab_even = _mm512_permutex2var_pd(a, even, b);  // x0 y0 x2 y2 z0 w0 z2 w2
    const __m512d ab_odd = _mm512_permutex2var_pd(a, odd, b);    // x1 y1 x3 y3 z1 w1 z3 w3
    const __m512d cd_even = _mm512_permutex2var_pd(c, even, d);
    const __m512d cd_odd = _mm512_permutex2var_pd(c, odd, d);
    // x0 x1 x2 x3 | ...: unpack the even and odd records, then join the two halves of the box.
    const __m512d xz_ab = lo(ab_even, ab_odd), yw_ab = hi(ab_even, ab_odd);  // x0 x1 x2 x3 z0 z1 z2 z3; y.. w..
    const __m512d xz_cd = lo(cd_even, cd_odd), yw_cd = hi(cd_even, cd_odd);
    const __m512i front = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), back = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    field[0] = {_mm512_permutex2var_pd(xz_ab, front, xz_cd)};
    field[1] = {_mm512_permutex2var_pd(yw_ab, front, yw_cd)};
    field[2] = {_mm512_permutex2var_pd(xz_ab, back, xz_cd)};
    field[3] = {_mm512_permutex2var_pd(yw_ab, back, yw_cd)};
  }
  static void store_records4(double* p, const Real* field) {
    // The masked forms with an explicit source, as in gather() (GCC 12's plain ones warn).
    const __m512d zero = _mm512_setzero_pd();
    const auto lo = [&](__m512d a, __m512d b) { return _mm512_mask_unpacklo_pd(zero, 0xff, a, b); };
    const auto hi = [&](__m512d a, __m512d b) { return _mm512_mask_unpackhi_pd(zero, 0xff, a, b); };
    const __m512d xy_lo = lo(field[0].v, field[1].v), xy_hi = hi(field[0].v, field[1].v);
    const __m512d zr_lo = lo(field[2].v, field[3].v), zr_hi = hi(field[2].v, field[3].v);
    // xy_lo: x0y0 x2y2 x4y4 x6y6 (pairs of doubles); xy_hi: x1y1 x3y3 ...; the same for z, r.
    const __m512d even_front = _mm512_mask_shuffle_f64x2(zero, 0xff, xy_lo, zr_lo, 0x44);
    const __m512d odd_front = _mm512_mask_shuffle_f64x2(zero, 0xff, xy_hi, zr_hi, 0x44);
    const __m512d even_back = _mm512_mask_shuffle_f64x2(zero, 0xff, xy_lo, zr_lo, 0xee);
    const __m512d odd_back = _mm512_mask_shuffle_f64x2(zero, 0xff, xy_hi, zr_hi, 0xee);
    const __m512i first = _mm512_setr_epi64(0, 1, 4, 5, 8, 9, 12, 13), second = _mm512_setr_epi64(2, 3, 6, 7, 10, 11, 14, 15);
    _mm512_storeu_pd(p, _mm512_permutex2var_pd(even_front, first, odd_front));
    _mm512_storeu_pd(p + 8, _mm512_permutex2var_pd(even_front, second, odd_front));
    _mm512_storeu_pd(p + 16, _mm512_permutex2var_pd(even_back, first, odd_back));
    _mm512_storeu_pd(p + 24, _mm512_permutex2var_pd(even_back, second, odd_back));
  }
  static Real sqrt(Real a) { return {_mm512_mask_sqrt_pd(a.v, 0xff, a.v)}; }
  static Real select(Mask m, Real a, Real b) { return {_mm512_mask_blend_pd(m, b.v, a.v)}; }
  static bool any(Mask m) { return m != 0; }
  static Mask every() { return 0xff; }
  static Mask none() { return 0; }
  static unsigned bits(Mask m) { return m; }
};
inline Avx512::Real operator+(Avx512::Real a, Avx512::Real b) { return {_mm512_add_pd(a.v, b.v)}; }
inline Avx512::Real operator-(Avx512::Real a, Avx512::Real b) { return {_mm512_sub_pd(a.v, b.v)}; }
inline Avx512::Real operator*(Avx512::Real a, Avx512::Real b) { return {_mm512_mul_pd(a.v, b.v)}; }
inline Avx512::Real operator/(Avx512::Real a, Avx512::Real b) { return {_mm512_div_pd(a.v, b.v)}; }
// __mmask8 is an integer: && and ! on it would not work lane-wise, hence both() and negate().
inline __mmask8 operator<(Avx512::Real a, Avx512::Real b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ); }
inline __mmask8 operator>(Avx512::Real a, Avx512::Real b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ); }
inline __mmask8 operator>=(Avx512::Real a, Avx512::Real b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ); }
inline __mmask8 operator!=(Avx512::Real a, Avx512::Real b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_NEQ_UQ); }
inline __mmask8 operator<=(Avx512::Real a, Avx512::Real b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ); }
#endif

// Lane-wise and / or / not, spelled the same for both lane types. The bool forms let the lane
// templates (qualified calls, looked up where they are defined) parse on a build with no lanes.
inline bool both(bool a, bool b) { return a && b; }
inline bool either(bool a, bool b) { return a || b; }
inline bool negate(bool a) { return !a; }
#ifdef __AVX2__
inline Avx2::Mask both(Avx2::Mask a, Avx2::Mask b) { return {_mm256_and_pd(a.m, b.m)}; }
inline Avx2::Mask either(Avx2::Mask a, Avx2::Mask b) { return {_mm256_or_pd(a.m, b.m)}; }
inline Avx2::Mask negate(Avx2::Mask a) { return {_mm256_xor_pd(a.m, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))}; }
#endif
#ifdef __AVX512F__
inline __mmask8 both(__mmask8 a, __mmask8 b) { return a & b; }
inline __mmask8 either(__mmask8 a, __mmask8 b) { return a | b; }
inline __mmask8 negate(__mmask8 a) { return static_cast<__mmask8>(~a); }
#endif

// Box::min_image on one periodic axis of edge `edge`, lane by lane with the same selects (the
// same bits): d - edge above edge / 2, d + edge below -edge / 2.
template <class L>
typename L::Real min_image(typename L::Real d, double edge) {
  const typename L::Real half = L::broadcast(0.5 * edge), e = L::broadcast(edge);
  return L::select(d > half, d - e, L::select(d < L::broadcast(-(0.5 * edge)), d + e, d));
}

// sin_cos (core/small_angle.hpp) lane by lane for the lanes in `active`: the same series below
// |a| = 1e-2 and libm above (rarely taken), so every lane gets the scalar function's bits.
template <class L>
[[gnu::always_inline]] inline void sin_cos(typename L::Real a, typename L::Mask active, typename L::Real& sn,
                                           typename L::Real& cs) {
  using R = typename L::Real;
  constexpr int W = L::width;
  const auto k = [](double v) { return L::broadcast(v); };
  const R a2 = a * a;
  sn = a * (k(1.0) - a2 / k(6.0) * (k(1.0) - a2 / k(20.0)));
  // a2 / 2 as a2 * 0.5: halving is exact, so the bits are the scalar division's, and the
  // divider (the lanes' scarcest unit) does one pass fewer.
  cs = k(1.0) - a2 * k(0.5) * (k(1.0) - a2 / k(12.0));
  const R abs_a = L::select(a < k(0.0), k(0.0) - a, a);
  const auto big = both(active, negate(abs_a < k(1e-2)));
  if (!L::any(big)) return;
  alignas(64) double t[W], sv[W], cv[W];
  L::store(t, a);
  L::store(sv, sn);
  L::store(cv, cs);
  const unsigned m = L::bits(big);
  for (int l = 0; l < W; ++l)
    if (m >> l & 1u) {
      sv[l] = std::sin(t[l]);
      cv[l] = std::cos(t[l]);
    }
  sn = L::load(sv);
  cs = L::load(cv);
}

}  // namespace gouge::lanes

namespace gouge {

// Which code runs a vectorised loop: the scalar reference, or 4 (AVX2) or 8 (AVX-512) lanes.
// All give the same bits.
enum class SimdPath { scalar, avx2, avx512 };

// The path a setting (run.kernel: auto, avx512, avx2, scalar) names on this build and CPU;
// a path the build or the CPU lacks is a UsageError.
inline SimdPath choose_simd_path(const std::string& setting) {
#ifdef __AVX512F__
  const bool avx512 = __builtin_cpu_supports("avx512f");
#else
  const bool avx512 = false;
#endif
#ifdef __AVX2__
  const bool avx2 = __builtin_cpu_supports("avx2");
#else
  const bool avx2 = false;
#endif
  if (setting == "scalar") return SimdPath::scalar;
  if (setting == "avx512" || (setting == "auto" && avx512)) {
    if (!avx512) throw UsageError("run.kernel = avx512: this build or CPU has no AVX-512 (build with -march=native)");
    return SimdPath::avx512;
  }
  if (setting == "avx2" || (setting == "auto" && avx2)) {
    if (!avx2) throw UsageError("run.kernel = avx2: this build or CPU has no AVX2");
    return SimdPath::avx2;
  }
  if (setting != "auto") throw UsageError("run.kernel '" + setting + "' is none of auto, avx512, avx2, scalar");
  return SimdPath::scalar;
}

}  // namespace gouge
