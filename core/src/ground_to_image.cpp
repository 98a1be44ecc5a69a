#include "rfm/ground_to_image.hpp"

#include <algorithm>
#include <cstring>

namespace rfm {

double wrapped_longitude_difference(double lon, double lon_off) {
  // The same rule as GDAL's RPCTransformPoint ("avoid dateline issues").
  double d = lon - lon_off;
  if (d < -270.0)
    d += 360.0;
  else if (d > 270.0)
    d -= 360.0;
  return d;
}

namespace {

struct Normalized {
  double l, p, h;
};

inline Normalized normalize(const Normalization& n, const GroundPoint& g) {
  return {wrapped_longitude_difference(g.lon, n.lon_off) / n.lon_scale,
          (g.lat - n.lat_off) / n.lat_scale, (g.height - n.height_off) / n.height_scale};
}

}  // namespace

ImagePoint ground_to_image(const RfmModel& m, const GroundPoint& g) {
  const Normalized x = normalize(m.norm, g);
  const Terms t = rpc00b_terms(x.l, x.p, x.h);
  const double c = dot_terms(m.samp_num, t) / dot_terms(m.samp_den, t);
  const double r = dot_terms(m.line_num, t) / dot_terms(m.line_den, t);
  return {c * m.norm.samp_scale + m.norm.samp_off + kRpcToGdalPixelShift,
          r * m.norm.line_scale + m.norm.line_off + kRpcToGdalPixelShift};
}

ImagePoint ground_to_image(const RfmModel& m, const GroundPoint& g, ImageJacobian& jac) {
  const Normalized x = normalize(m.norm, g);
  const Terms t = rpc00b_terms(x.l, x.p, x.h);
  Terms tl, tp, th;
  rpc00b_term_derivatives(x.l, x.p, x.h, tl, tp, th);

  // Quotient rule for n/d, then the chain rule through the normalization.
  auto quotient = [&](const Coefficients& num, const Coefficients& den, double scale, double& value,
                      double& dl, double& dp, double& dh) {
    const double n = dot_terms(num, t);
    const double d = dot_terms(den, t);
    const double inv_d = 1.0 / d;
    value = n * inv_d;
    dl = scale * (dot_terms(num, tl) - value * dot_terms(den, tl)) * inv_d;
    dp = scale * (dot_terms(num, tp) - value * dot_terms(den, tp)) * inv_d;
    dh = scale * (dot_terms(num, th) - value * dot_terms(den, th)) * inv_d;
  };
  double c = 0, r = 0, cl = 0, cp = 0, ch = 0, rl = 0, rp = 0, rh = 0;
  quotient(m.samp_num, m.samp_den, m.norm.samp_scale, c, cl, cp, ch);
  quotient(m.line_num, m.line_den, m.norm.line_scale, r, rl, rp, rh);
  jac.dcol_dlon = cl / m.norm.lon_scale;
  jac.dcol_dlat = cp / m.norm.lat_scale;
  jac.dcol_dh = ch / m.norm.height_scale;
  jac.drow_dlon = rl / m.norm.lon_scale;
  jac.drow_dlat = rp / m.norm.lat_scale;
  jac.drow_dh = rh / m.norm.height_scale;
  return {c * m.norm.samp_scale + m.norm.samp_off + kRpcToGdalPixelShift,
          r * m.norm.line_scale + m.norm.line_off + kRpcToGdalPixelShift};
}

namespace {

// Function multiversioning: clones for x86-64-v4 (AVX-512), x86-64-v3
// (AVX2 + FMA) and baseline x86-64, chosen at load time from the CPU's
// features (no -march=native in the build; the binary runs everywhere).
#if defined(__x86_64__) && defined(__ELF__) && (defined(__GNUC__) || defined(__clang__))
#define RFM_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define RFM_MULTIVERSION
#endif

// Eight doubles per vector (GCC/Clang vector extensions): one AVX-512
// register in the x86-64-v4 clone, two AVX2 registers in the v3 clone, four
// SSE2 registers in the baseline one. The helpers are always inlined, so no
// vector crosses a function boundary (hence -Wpsabi off).
#pragma GCC diagnostic ignored "-Wpsabi"
typedef double vec __attribute__((vector_size(64)));
#define RFM_INLINE inline __attribute__((always_inline))
constexpr std::size_t kBlock = 8;

// Fused multiply-adds where the clone has them (x86-64-v3/v4); the baseline
// clone has no FMA and is unaffected. Results stay within 1e-12 px of the
// single-point evaluation.
#if defined(__clang__)
#pragma clang fp contract(fast)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=fast")
#endif

RFM_INLINE vec load_vec(const double* p) {
  vec v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RFM_INLINE void store_vec(double* p, vec v) {
  std::memcpy(p, &v, sizeof v);
}
// One block of eight points: per point 20 terms and 80 multiply-adds shared by
// the four polynomials, all in SIMD lanes.
RFM_INLINE void forward_block(const Normalization& nm, const double (&c)[4][kTermCount],
                              const double* lon, const double* lat, const double* height,
                              double* col, double* row) {
  // Same wrap rule and same divisions as the single-point version (and GDAL).
  // The wrap in a plain loop: GCC scalarizes comparisons of vectors wider
  // than the clone's registers, but vectorizes this loop at native width.
  double wrapped[kBlock];
  for (std::size_t k = 0; k < kBlock; ++k) {
    const double d = lon[k] - nm.lon_off;
    const double d1 = d < -270.0 ? d + 360.0 : d;
    wrapped[k] = d1 > 270.0 ? d1 - 360.0 : d1;
  }
  const vec l = load_vec(wrapped) / nm.lon_scale;
  const vec p = (load_vec(lat) - nm.lat_off) / nm.lat_scale;
  const vec h = (load_vec(height) - nm.height_off) / nm.height_scale;
  const vec lp = l * p, lh = l * h, ph = p * h, ll = l * l, pp = p * p, hh = h * h;
  const vec t[kTermCount] = {l - l + 1.0, l,      p,      h,      lp,     lh,     ph,
                             ll,          pp,     hh,     lp * h, ll * l, l * pp, l * hh,
                             ll * p,      pp * p, p * hh, ll * h, pp * h, hh * h};
  vec acc[4];
  for (int q = 0; q < 4; ++q) {
    vec s0 = c[q][0] * t[0], s1 = c[q][1] * t[1];
    for (int j = 2; j < kTermCount; j += 2) {
      s0 += c[q][j] * t[j];
      s1 += c[q][j + 1] * t[j + 1];
    }
    acc[q] = s0 + s1;
  }
  store_vec(col, acc[2] / acc[3] * nm.samp_scale + nm.samp_off + kRpcToGdalPixelShift);
  store_vec(row, acc[0] / acc[1] * nm.line_scale + nm.line_off + kRpcToGdalPixelShift);
}

RFM_MULTIVERSION
void forward_batch(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                   const double* height, double* col, double* row) {
  const Normalization nm = m.norm;
  double c[4][kTermCount];
  for (int j = 0; j < kTermCount; ++j) {
    c[0][j] = m.line_num[j];
    c[1][j] = m.line_den[j];
    c[2][j] = m.samp_num[j];
    c[3][j] = m.samp_den[j];
  }
  std::size_t start = 0;
  for (; start + kBlock <= n; start += kBlock)
    forward_block(nm, c, lon + start, lat + start, height + start, col + start, row + start);
  if (start < n) {
    // The tail through a padded block (padding repeats the last point).
    double bl[kBlock], bp[kBlock], bh[kBlock], bc[kBlock], br[kBlock];
    for (std::size_t k = 0; k < kBlock; ++k) {
      const std::size_t i = std::min(start + k, n - 1);
      bl[k] = lon[i];
      bp[k] = lat[i];
      bh[k] = height[i];
    }
    forward_block(nm, c, bl, bp, bh, bc, br);
    for (std::size_t k = 0; start + k < n; ++k) {
      col[start + k] = bc[k];
      row[start + k] = br[k];
    }
  }
}

}  // namespace

void ground_to_image(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                     const double* height, double* col, double* row) {
  forward_batch(m, n, lon, lat, height, col, row);
}

void denominators_at(const RfmModel& m, const GroundPoint& g, double& line_den, double& samp_den) {
  const Normalized x = normalize(m.norm, g);
  const Terms t = rpc00b_terms(x.l, x.p, x.h);
  line_den = dot_terms(m.line_den, t);
  samp_den = dot_terms(m.samp_den, t);
}

}  // namespace rfm
