// Private to the batch kernels of ground_to_image.cpp and image_to_ground.cpp:
// SIMD vectors of W doubles (GCC/Clang vector extensions) and the choice of
// the instruction set at run time.
//
// Each kernel is a template on W, instantiated in three functions compiled
// for AVX-512 (W = 8), AVX2 + FMA (W = 4) and baseline x86-64 (W = 2), so
// that a vector is always one native register (wider generic vectors make
// GCC 12 scalarize comparisons and spill). level() picks the widest one the
// CPU supports, once; RFM_SIMD_LEVEL=baseline|avx2|avx512 forces a lower one
// (benchmarks, tests of every path on one machine); -DRFM_NO_MULTIVERSION
// compiles the baseline only (valgrind, non-x86 targets). No -march=native is
// needed: the binary runs everywhere.
#pragma once

#include <cstdlib>
#include <cstring>

// The kernels are always inlined, so no vector crosses a function boundary
// and the ABI note about passing AVX vectors does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#define RFM_INLINE inline __attribute__((always_inline))
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
#define RFM_HAVE_X86_DISPATCH 1
#define RFM_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma")))
#define RFM_TARGET_AVX2 __attribute__((target("avx2,fma")))
#else
#define RFM_HAVE_X86_DISPATCH 0
#define RFM_TARGET_AVX512
#define RFM_TARGET_AVX2
#endif
#if RFM_HAVE_X86_DISPATCH
#include <immintrin.h>
#endif
// Intrinsic specializations of the lane helpers below (le, gt, reciprocal,
// lane_bits). GCC checks their target only once they are inlined into a
// kernel of that target; clang checks it in the always_inline kernel template
// itself and refuses, so clang (the fuzz build) uses the generic lane code.
#if RFM_HAVE_X86_DISPATCH && !defined(__clang__)
#define RFM_HAVE_TARGET_SPECIALIZATIONS 1
#else
#define RFM_HAVE_TARGET_SPECIALIZATIONS 0
#endif

namespace rfm::simd {

template <int W>
struct VectorOf {
  typedef double type __attribute__((vector_size(8 * W)));
  typedef long long mask __attribute__((vector_size(8 * W)));
};
template <int W>
using Vec = typename VectorOf<W>::type;
template <int W>
using Mask = typename VectorOf<W>::mask;

template <int W>
RFM_INLINE Vec<W> load(const double* p) {
  Vec<W> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <int W>
RFM_INLINE void store(double* p, Vec<W> v) {
  std::memcpy(p, &v, sizeof v);
}

/// Lanes where `mask` is set take `yes`, the others `no`.
template <int W>
RFM_INLINE Vec<W> select(Mask<W> mask, Vec<W> yes, Vec<W> no) {
  return reinterpret_cast<Vec<W>>((reinterpret_cast<Mask<W>>(yes) & mask) |
                                  (reinterpret_cast<Mask<W>>(no) & ~mask));
}

template <int W>
RFM_INLINE Vec<W> splat(double x) {
  return Vec<W>{} + x;
}

/// a <= b and a > b on W lanes (false where a lane is NaN), for masks that
/// are combined or tested. GCC 12 lowers such comparisons on 8 doubles lane
/// by lane (vcomisd + vpinsrq); the AVX-512 versions compare into a mask
/// register and widen it (vcmppd + vpmovm2q). A comparison that only feeds
/// select() is best written plainly (`d < x`): GCC turns that into a compare
/// and a masked move. Plain `inline` like lane_bits below.
template <int W>
RFM_INLINE Mask<W> le(Vec<W> a, Vec<W> b) {
  return a <= b;
}
template <int W>
RFM_INLINE Mask<W> gt(Vec<W> a, Vec<W> b) {
  return a > b;
}
#if RFM_HAVE_TARGET_SPECIALIZATIONS
template <>
RFM_TARGET_AVX512 inline Mask<8> le<8>(Vec<8> a, Vec<8> b) {
  return reinterpret_cast<Mask<8>>(_mm512_movm_epi64(_mm512_cmp_pd_mask(a, b, _CMP_LE_OQ)));
}
template <>
RFM_TARGET_AVX512 inline Mask<8> gt<8>(Vec<8> a, Vec<8> b) {
  return reinterpret_cast<Mask<8>>(_mm512_movm_epi64(_mm512_cmp_pd_mask(a, b, _CMP_GT_OQ)));
}
#endif

/// 1 / x on W lanes. On AVX-512 a 14-bit estimate (vrcp14pd) refined by two
/// Newton steps (to within an ulp or two) instead of the division, whose
/// throughput on 8 lanes is one per 16 cycles. Non-finite where 1 / x is.
template <int W>
RFM_INLINE Vec<W> reciprocal(Vec<W> x) {
  return 1.0 / x;
}
#if RFM_HAVE_TARGET_SPECIALIZATIONS
template <>
RFM_TARGET_AVX512 inline Vec<8> reciprocal<8>(Vec<8> x) {
  Vec<8> r = _mm512_maskz_rcp14_pd(0xff, x);
  r = r + r * (1.0 - x * r);
  return r + r * (1.0 - x * r);
}
#endif

/// Bit k set when lane k of `mask` is set (a lane is all ones or all zeros):
/// one instruction per width instead of W lane extractions. The x86 versions
/// are plain `inline`: they can be inlined only once the kernel around them
/// sits in a function of their target, which GCC then does.
template <int W>
RFM_INLINE unsigned lane_bits(Mask<W> mask) {
  unsigned bits = 0;
  for (int k = 0; k < W; ++k) bits |= static_cast<unsigned>(mask[k] != 0) << k;
  return bits;
}
#if RFM_HAVE_TARGET_SPECIALIZATIONS
template <>
RFM_TARGET_AVX512 inline unsigned lane_bits<8>(Mask<8> mask) {
  return _mm512_movepi64_mask(reinterpret_cast<__m512i>(mask));
}
template <>
RFM_TARGET_AVX2 inline unsigned lane_bits<4>(Mask<4> mask) {
  return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(mask)));
}
template <>
inline unsigned lane_bits<2>(Mask<2> mask) {
  return static_cast<unsigned>(_mm_movemask_pd(reinterpret_cast<__m128d>(mask)));
}
#endif

/// GDAL's longitude wrap (wrapped_longitude_difference) on W lanes.
template <int W>
RFM_INLINE Vec<W> wrap_difference(Vec<W> d) {
  d = select<W>(d < -270.0, d + 360.0, d);
  return select<W>(d > 270.0, d - 360.0, d);
}

/// The RPC00B cubic with coefficients c (term order of rpc00b_terms) at
/// (l, p, h), nested in l, then p, then h: 19 multiply-adds and no term
/// products (the sum of the 20 terms needs 19 products more, and GCC 12
/// spilled the terms to the stack). Rounds differently from the sum of
/// terms, by ulps of the value. C is double, or Vec<W> holding each
/// coefficient in every lane (one memory operand of a multiply-add each,
/// instead of a broadcast and a multiply-add): the same results either way.
template <int W, class C>
RFM_INLINE Vec<W> cubic20(const C* c, Vec<W> l, Vec<W> p, Vec<W> h) {
  // Terms without l: 1 p h ph pp hh ppp phh pph hhh (0 2 3 6 8 9 15 16 18 19).
  const Vec<W> a0 = c[0] + h * (c[3] + h * (c[9] + h * c[19]));
  const Vec<W> a1 = c[2] + h * (c[6] + h * c[16]);
  const Vec<W> a2 = c[8] + h * c[18] + p * c[15];
  const Vec<W> a = a0 + p * (a1 + p * a2);
  // Times l: 1 p h ph pp hh (1 4 5 10 12 13); times l^2: 1 p h (7 14 17); l^3 (11).
  const Vec<W> b = c[1] + h * (c[5] + h * c[13]) + p * (c[4] + h * c[10] + p * c[12]);
  const Vec<W> d = c[7] + p * c[14] + h * c[17];
  return a + l * (b + l * (d + l * c[11]));
}

enum class Level { Baseline = 0, Avx2 = 1, Avx512 = 2 };

inline Level detect_level() {
  Level best = Level::Baseline;
#if RFM_HAVE_X86_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = Level::Avx2;
  if (best == Level::Avx2 && __builtin_cpu_supports("avx512f") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    best = Level::Avx512;
#endif
  if (const char* forced = std::getenv("RFM_SIMD_LEVEL")) {
    Level want = best;
    if (std::strcmp(forced, "baseline") == 0) want = Level::Baseline;
    if (std::strcmp(forced, "avx2") == 0) want = Level::Avx2;
    if (std::strcmp(forced, "avx512") == 0) want = Level::Avx512;
    if (static_cast<int>(want) < static_cast<int>(best)) best = want;  // never above the CPU
  }
  return best;
}

/// The instruction set of the batch kernels, decided once per process.
inline Level level() {
  static const Level l = detect_level();
  return l;
}

}  // namespace rfm::simd
