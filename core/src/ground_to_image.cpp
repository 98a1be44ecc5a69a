#include "rfm/ground_to_image.hpp"

#include <algorithm>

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
  auto quotient = [&](const Coefficients& num, const Coefficients& den, double scale,
                      double& value, double& dl, double& dp, double& dh) {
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

void ground_to_image(const RfmModel& m, std::size_t n, const double* lon, const double* lat,
                     const double* height, double* col, double* row) {
  // Blocks of points in structure-of-arrays form so that the compiler keeps
  // several points per SIMD register; each point costs 20 terms and 80
  // multiply-adds, shared by the four polynomials.
  constexpr std::size_t kBlock = 8;
  const Normalization& nm = m.norm;
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t count = std::min(kBlock, n - start);
    double t[kTermCount][kBlock];
    for (std::size_t k = 0; k < kBlock; ++k) {
      const std::size_t i = start + (k < count ? k : 0);
      // Divide by the scale (not multiply by its reciprocal), as GDAL does.
      const double l = wrapped_longitude_difference(lon[i], nm.lon_off) / nm.lon_scale;
      const double p = (lat[i] - nm.lat_off) / nm.lat_scale;
      const double h = (height[i] - nm.height_off) / nm.height_scale;
      t[0][k] = 1.0;
      t[1][k] = l;
      t[2][k] = p;
      t[3][k] = h;
      t[4][k] = l * p;
      t[5][k] = l * h;
      t[6][k] = p * h;
      t[7][k] = l * l;
      t[8][k] = p * p;
      t[9][k] = h * h;
      t[10][k] = p * l * h;
      t[11][k] = l * l * l;
      t[12][k] = l * p * p;
      t[13][k] = l * h * h;
      t[14][k] = l * l * p;
      t[15][k] = p * p * p;
      t[16][k] = p * h * h;
      t[17][k] = l * l * h;
      t[18][k] = p * p * h;
      t[19][k] = h * h * h;
    }
    double ln[kBlock] = {}, ld[kBlock] = {}, sn[kBlock] = {}, sd[kBlock] = {};
    for (int j = 0; j < kTermCount; ++j) {
      const double a = m.line_num[j], b = m.line_den[j], c = m.samp_num[j], d = m.samp_den[j];
      for (std::size_t k = 0; k < kBlock; ++k) {
        ln[k] += a * t[j][k];
        ld[k] += b * t[j][k];
        sn[k] += c * t[j][k];
        sd[k] += d * t[j][k];
      }
    }
    for (std::size_t k = 0; k < count; ++k) {
      col[start + k] = sn[k] / sd[k] * nm.samp_scale + nm.samp_off + kRpcToGdalPixelShift;
      row[start + k] = ln[k] / ld[k] * nm.line_scale + nm.line_off + kRpcToGdalPixelShift;
    }
  }
}

void denominators_at(const RfmModel& m, const GroundPoint& g, double& line_den,
                     double& samp_den) {
  const Normalized x = normalize(m.norm, g);
  const Terms t = rpc00b_terms(x.l, x.p, x.h);
  line_den = dot_terms(m.line_den, t);
  samp_den = dot_terms(m.samp_den, t);
}

}  // namespace rfm
