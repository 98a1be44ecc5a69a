#include "rfm/model/ground_to_image.hpp"

#include <algorithm>
#include <cstring>

#include "model/simd.hpp"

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

using simd::Vec;

// One block of W points (one SIMD register): per point four cubics nested in
// l, p and h (simd::cubic20, 76 multiply-adds). Same wrap rule as the
// single-point version (and GDAL); the normalization multiplies by the
// reciprocal scales instead of dividing (divisions dominate the cost), which
// moves the result by an ulp of the normalized coordinate, ~1e-12 px.
template <int W>
RFM_INLINE void forward_block(const Normalization& nm, const Vec<W> (&c)[4][kTermCount],
                              const double* lon, const double* lat, const double* height,
                              double* col, double* row) {
  const Vec<W> l = simd::wrap_difference<W>(simd::load<W>(lon) - nm.lon_off) * (1.0 / nm.lon_scale);
  const Vec<W> p = (simd::load<W>(lat) - nm.lat_off) * (1.0 / nm.lat_scale);
  const Vec<W> h = (simd::load<W>(height) - nm.height_off) * (1.0 / nm.height_scale);
  Vec<W> acc[4];
  for (int q = 0; q < 4; ++q) acc[q] = simd::cubic20<W, Vec<W>>(c[q], l, p, h);
  simd::store<W>(col, acc[2] / acc[3] * nm.samp_scale + nm.samp_off + kRpcToGdalPixelShift);
  simd::store<W>(row, acc[0] / acc[1] * nm.line_scale + nm.line_off + kRpcToGdalPixelShift);
}

template <int W>
RFM_INLINE void forward_loop(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                             const double* height, double* col, double* row) {
  const Normalization nm = m.norm;
  Vec<W> c[4][kTermCount];
  for (int j = 0; j < kTermCount; ++j) {
    c[0][j] = simd::splat<W>(m.line_num[j]);
    c[1][j] = simd::splat<W>(m.line_den[j]);
    c[2][j] = simd::splat<W>(m.samp_num[j]);
    c[3][j] = simd::splat<W>(m.samp_den[j]);
  }
  std::size_t start = 0;
  for (; start + W <= n; start += W)
    forward_block<W>(nm, c, lon + start, lat + start, height + start, col + start, row + start);
  if (start < n) {
    // The tail through a padded block (padding repeats the last point).
    double bl[W], bp[W], bh[W], bc[W], br[W];
    for (std::size_t k = 0; k < W; ++k) {
      const std::size_t i = std::min(start + k, n - 1);
      bl[k] = lon[i];
      bp[k] = lat[i];
      bh[k] = height[i];
    }
    forward_block<W>(nm, c, bl, bp, bh, bc, br);
    for (std::size_t k = 0; start + k < n; ++k) {
      col[start + k] = bc[k];
      row[start + k] = br[k];
    }
  }
}

// One instantiation per instruction set (simd.hpp); the vector is one
// register of each.
RFM_TARGET_AVX512 void forward_avx512(const RfmModel& m, std::size_t n, const double* lon,
                                      const double* lat, const double* height, double* col,
                                      double* row) {
  forward_loop<8>(m, n, lon, lat, height, col, row);
}
RFM_TARGET_AVX2 void forward_avx2(const RfmModel& m, std::size_t n, const double* lon,
                                  const double* lat, const double* height, double* col,
                                  double* row) {
  forward_loop<4>(m, n, lon, lat, height, col, row);
}
void forward_baseline(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                      const double* height, double* col, double* row) {
  forward_loop<2>(m, n, lon, lat, height, col, row);
}

}  // namespace

void ground_to_image(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                     const double* height, double* col, double* row) {
  switch (simd::level()) {
    case simd::Level::Avx512:
      return forward_avx512(m, n, lon, lat, height, col, row);
    case simd::Level::Avx2:
      return forward_avx2(m, n, lon, lat, height, col, row);
    case simd::Level::Baseline:
      break;
  }
  forward_baseline(m, n, lon, lat, height, col, row);
}

void denominators_at(const RfmModel& m, const GroundPoint& g, double& line_den, double& samp_den) {
  const Normalized x = normalize(m.norm, g);
  const Terms t = rpc00b_terms(x.l, x.p, x.h);
  line_den = dot_terms(m.line_den, t);
  samp_den = dot_terms(m.samp_den, t);
}

}  // namespace rfm
