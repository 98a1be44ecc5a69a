#include "rfm/model/image_to_ground.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "model/simd.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

const char* to_string(InverseStatus status) {
  switch (status) {
    case InverseStatus::Converged:
      return "converged";
    case InverseStatus::InvalidInput:
      return "non-finite input coordinate or height";
    case InverseStatus::ZeroDenominator:
      return "a denominator of the model is zero (no finite image position)";
    case InverseStatus::SingularJacobian:
      return "singular Jacobian d(col,row)/d(lon,lat)";
    case InverseStatus::LeftDomain:
      return "the iteration left the model's domain far away";
    case InverseStatus::Diverged:
      return "diverged: no step reduced the image residual";
    case InverseStatus::MaxIterations:
      return "tolerance not reached within the maximum number of iterations";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Image coordinates (GDAL convention) -> RPC-normalized sample and line.
inline double norm_u(const Normalization& n, double col) {
  return (col - kRpcToGdalPixelShift - n.samp_off) / n.samp_scale;
}
inline double norm_v(const Normalization& n, double row) {
  return (row - kRpcToGdalPixelShift - n.line_off) / n.line_scale;
}

// Longitude into [-180, 180] when an iterate wandered across the antimeridian.
inline double wrap_longitude(double lon) {
  if (lon > 180.0) return lon - 360.0;
  if (lon < -180.0) return lon + 360.0;
  return lon;
}

// The RFM and its partial derivatives at normalized (l, p, h): u, v are the
// normalized sample and line. False when a denominator is zero or a value is
// not finite.
struct NormalizedEval {
  double u, v, du_dl, du_dp, dv_dl, dv_dp;
};

bool evaluate_normalized(const RfmModel& m, double l, double p, double h, NormalizedEval& e) {
  const Terms t = rpc00b_terms(l, p, h);
  Terms tl, tp, th;
  rpc00b_term_derivatives(l, p, h, tl, tp, th);
  const double sd = dot_terms(m.samp_den, t), ld = dot_terms(m.line_den, t);
  if (sd == 0.0 || ld == 0.0) return false;
  // Quotient rule for num/den.
  e.u = dot_terms(m.samp_num, t) / sd;
  e.v = dot_terms(m.line_num, t) / ld;
  e.du_dl = (dot_terms(m.samp_num, tl) - e.u * dot_terms(m.samp_den, tl)) / sd;
  e.du_dp = (dot_terms(m.samp_num, tp) - e.u * dot_terms(m.samp_den, tp)) / sd;
  e.dv_dl = (dot_terms(m.line_num, tl) - e.v * dot_terms(m.line_den, tl)) / ld;
  e.dv_dp = (dot_terms(m.line_num, tp) - e.v * dot_terms(m.line_den, tp)) / ld;
  return std::isfinite(e.u) && std::isfinite(e.v) && std::isfinite(e.du_dl) &&
         std::isfinite(e.du_dp) && std::isfinite(e.dv_dl) && std::isfinite(e.dv_dp);
}

}  // namespace

ImageToGround::ImageToGround(const RfmModel& model, InverseOptions options)
    : model_(model), options_(options) {
  if (!(options_.pixel_tolerance > 0.0))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("InverseOptions.pixel_tolerance"),
                "must be > 0, found " + std::to_string(options_.pixel_tolerance));
  if (options_.max_iterations < 1)
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("InverseOptions.max_iterations"),
                "must be >= 1, found " + std::to_string(options_.max_iterations));
  const Normalization& n = model_.norm;
  const GroundBox dom = model_.ground_domain();
  // A cubic least-squares fit of the inverse (u, v, h) -> (l, p) on a grid over
  // the ground domain: it is the starting point of Newton's iteration. RFMs are
  // close to affine over a scene, so the cubic fit is typically within a
  // small fraction of a pixel and Newton needs one or two steps. 9 x 9 x 4
  // samples determine the 20 terms 16 times over and keep the set-up short
  // (it is paid by every transformer and every clone).
  const int nl = 9, np = 9, nh = 4, grid = nl * np * nh;
  const double l0 = (dom.min_lon - n.lon_off) / n.lon_scale;
  const double l1 = (dom.max_lon - n.lon_off) / n.lon_scale;
  const double p0 = (dom.min_lat - n.lat_off) / n.lat_scale;
  const double p1 = (dom.max_lat - n.lat_off) / n.lat_scale;
  const double h0 = (dom.min_height - n.height_off) / n.height_scale;
  const double h1 = (dom.max_height - n.height_off) / n.height_scale;
  // The grid in degrees, imaged by the batch forward model (SIMD).
  std::array<double, grid> lon, lat, hgt, col, row;
  for (int i = 0, s = 0; i < nl; ++i)
    for (int j = 0; j < np; ++j)
      for (int k = 0; k < nh; ++k, ++s) {
        lon[s] = n.lon_off + (l0 + (l1 - l0) * i / (nl - 1)) * n.lon_scale;
        lat[s] = n.lat_off + (p0 + (p1 - p0) * j / (np - 1)) * n.lat_scale;
        hgt[s] = n.height_off + (h0 + (h1 - h0) * k / (nh - 1)) * n.height_scale;
      }
  ground_to_image(model_, grid, lon.data(), lat.data(), hgt.data(), col.data(), row.data());
  std::vector<std::array<double, 6>> samples;  // u, v, h, l, p, grid index
  samples.reserve(grid);
  for (int s = 0; s < grid; ++s) {
    if (!std::isfinite(col[s]) || !std::isfinite(row[s])) continue;
    samples.push_back({norm_u(n, col[s]), norm_v(n, row[s]),
                       (hgt[s] - n.height_off) / n.height_scale, (lon[s] - n.lon_off) / n.lon_scale,
                       (lat[s] - n.lat_off) / n.lat_scale, static_cast<double>(s)});
  }
  // Fewer samples than terms leaves the fit undetermined: fall back to the
  // domain centre (Newton still works from there for tame models).
  if (samples.size() < 2 * kTermCount) {
    fit_l_[0] = 0.5 * (l0 + l1);
    fit_p_[0] = 0.5 * (p0 + p1);
    fit_residual_px_ = kNaN;
    return;
  }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(samples.size()), kTermCount);
  Eigen::VectorXd bl(a.rows()), bp(a.rows());
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    const auto& s = samples[static_cast<std::size_t>(r)];
    const Terms t = rpc00b_terms(s[0], s[1], s[2]);
    for (int c = 0; c < kTermCount; ++c) a(r, c) = t[c];
    bl(r) = s[3];
    bp(r) = s[4];
  }
  // Normal equations (a 20 x 20 Cholesky) when they are well conditioned: the
  // terms are monomials of coordinates within [-1, 1], so they usually are,
  // at a fraction of a QR's cost. Otherwise rank-revealing QR: a degenerate
  // grid (e.g. an image axis that does not depend on height) simply drops the
  // unused terms.
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(kTermCount, kTermCount);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(a.transpose());
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(gram);
  Eigen::VectorXd cl, cp;
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-10) {
    cl = ldlt.solve(a.transpose() * bl);
    cp = ldlt.solve(a.transpose() * bp);
  } else {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    cl = qr.solve(bl);
    cp = qr.solve(bp);
  }
  for (int c = 0; c < kTermCount; ++c) {
    fit_l_[c] = std::isfinite(cl(c)) ? cl(c) : 0.0;
    fit_p_[c] = std::isfinite(cp(c)) ? cp(c) : 0.0;
  }
  // The worst residual in pixels: the forward model at the fitted start
  // against each grid point's image.
  const Eigen::VectorXd fl = a * Eigen::Map<const Eigen::VectorXd>(fit_l_.data(), kTermCount);
  const Eigen::VectorXd fp = a * Eigen::Map<const Eigen::VectorXd>(fit_p_.data(), kTermCount);
  const std::size_t m = samples.size();
  for (std::size_t r = 0; r < m; ++r) {
    lon[r] = n.lon_off + fl(static_cast<Eigen::Index>(r)) * n.lon_scale;
    lat[r] = n.lat_off + fp(static_cast<Eigen::Index>(r)) * n.lat_scale;
    hgt[r] = n.height_off + samples[r][2] * n.height_scale;
  }
  std::array<double, grid> fcol, frow;
  ground_to_image(model_, m, lon.data(), lat.data(), hgt.data(), fcol.data(), frow.data());
  double worst2 = 0.0;
  for (std::size_t r = 0; r < m; ++r) {
    const auto s = static_cast<std::size_t>(samples[r][5]);
    const double dc = fcol[r] - col[s], dr = frow[r] - row[s];
    const double d2 = dc * dc + dr * dr;
    worst2 = d2 > worst2 || !(d2 == d2) ? d2 : worst2;  // NaN wins
  }
  fit_residual_px_ = std::sqrt(worst2);
}

GroundPoint ImageToGround::initial_guess(const ImagePoint& image, double height) const {
  const Normalization& n = model_.norm;
  const Terms t = rpc00b_terms(norm_u(n, image.col), norm_v(n, image.row),
                               (height - n.height_off) / n.height_scale);
  return {n.lon_off + dot_terms(fit_l_, t) * n.lon_scale,
          n.lat_off + dot_terms(fit_p_, t) * n.lat_scale, height};
}

InverseResult ImageToGround::solve(const ImagePoint& image, double height) const {
  return solve_from(image, height, initial_guess(image, height));
}

InverseResult ImageToGround::solve_from(const ImagePoint& image, double height,
                                        const GroundPoint& guess) const {
  InverseResult res;
  res.ground = {kNaN, kNaN, height};
  if (!std::isfinite(image.col) || !std::isfinite(image.row) || !std::isfinite(height)) {
    res.status = InverseStatus::InvalidInput;
    return res;
  }
  const Normalization& n = model_.norm;
  // Iterate on the normalized (l, p): offset-relative, so the iterate keeps
  // ~1e-16 of the domain instead of one ulp of an absolute longitude (which
  // near 125 deg is 1.4e-14 deg, 2e-9 px at 0.5 m GSD).
  const double tu = norm_u(n, image.col), tv = norm_v(n, image.row);
  const double h = (height - n.height_off) / n.height_scale;
  const double max_x = options_.max_domain_excursion;
  auto outside = [&](double l, double p) {
    return !(std::fabs(l) <= max_x) || !(std::fabs(p) <= max_x);
  };
  double l = wrapped_longitude_difference(guess.lon, n.lon_off) / n.lon_scale;
  double p = (guess.lat - n.lat_off) / n.lat_scale;
  if (!std::isfinite(l) || !std::isfinite(p) || outside(l, p)) l = p = 0.0;

  NormalizedEval e;
  if (!evaluate_normalized(model_, l, p, h, e)) {
    res.status = InverseStatus::ZeroDenominator;
    return res;
  }
  // Residual and Jacobian in pixels (per normalized unit).
  const double ss = n.samp_scale, ls = n.line_scale;
  double rc = (e.u - tu) * ss, rr = (e.v - tv) * ls;
  double err = std::hypot(rc, rr);
  const double tol = options_.pixel_tolerance;
  int it = 0;
  for (;; ++it) {
    if (err <= tol) {
      res.status = InverseStatus::Converged;
      break;
    }
    if (it >= options_.max_iterations) {
      res.status = InverseStatus::MaxIterations;
      break;
    }
    // Newton step: solve J d = -r for the 2x2 Jacobian.
    const double a = e.du_dl * ss, b = e.du_dp * ss, c = e.dv_dl * ls, d = e.dv_dp * ls;
    const double det = a * d - b * c;
    if (!(std::fabs(det) > 1e-14 * (std::fabs(a * d) + std::fabs(b * c)))) {
      res.status = InverseStatus::SingularJacobian;
      break;
    }
    const double dl = -(d * rc - b * rr) / det;
    const double dp = -(a * rr - c * rc) / det;
    // Damped: halve the step until the residual decreases (Newton's full step
    // is accepted at once near the solution).
    bool accepted = false, left = false, zero_den = false;
    double lambda = 1.0;
    for (int halving = 0; halving < 30; ++halving, lambda *= 0.5) {
      const double ln = l + lambda * dl, pn = p + lambda * dp;
      if (outside(ln, pn)) {
        left = true;
        continue;
      }
      NormalizedEval en;
      if (!evaluate_normalized(model_, ln, pn, h, en)) {
        zero_den = true;
        continue;
      }
      const double rcn = (en.u - tu) * ss, rrn = (en.v - tv) * ls;
      const double errn = std::hypot(rcn, rrn);
      if (errn < err) {
        l = ln;
        p = pn;
        e = en;
        rc = rcn;
        rr = rrn;
        err = errn;
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      res.status = left       ? InverseStatus::LeftDomain
                   : zero_den ? InverseStatus::ZeroDenominator
                              : InverseStatus::Diverged;
      break;
    }
  }
  res.iterations = it;
  res.residual_px = err;
  if (res.status != InverseStatus::Converged) return res;

  GroundPoint g{wrap_longitude(n.lon_off + l * n.lon_scale), n.lat_off + p * n.lat_scale, height};
  res.residual_px = polish(image, g);
  res.ground = g;
  return res;
}

double ImageToGround::polish(const ImagePoint& image, GroundPoint& g) const {
  // Degrees: rounding to the nearest double may cost up to half an ulp of
  // lon/lat; when that exceeds the tolerance, pick the best of the 3x3
  // neighbouring doubles by the public forward model.
  auto forward_px = [&](const GroundPoint& q) {
    const ImagePoint f = ground_to_image(model_, q);
    return std::hypot(f.col - image.col, f.row - image.row);
  };
  double best = forward_px(g);
  if (best > options_.pixel_tolerance) {
    const GroundPoint centre = g;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) continue;
        GroundPoint q = centre;
        if (i) q.lon = std::nextafter(q.lon, i > 0 ? INFINITY : -INFINITY);
        if (j) q.lat = std::nextafter(q.lat, j > 0 ? INFINITY : -INFINITY);
        const double r = forward_px(q);
        if (r < best) {
          best = r;
          g = q;
        }
      }
  }
  return best;
}

namespace {

// ---- Batch inverse: Newton in SIMD lanes --------------------------------
// W points per block, one native SIMD register each (simd.hpp): W = 8 with
// AVX-512, 4 with AVX2 + FMA, 2 on baseline x86-64, chosen at run time. Lanes
// never branch: converged lanes are blended out of the Newton update
// (simd::select), and only whole-block decisions (is any lane pending?) look
// at a lane bit mask (simd::lane_bits).

using simd::Mask;
using simd::Vec;

template <int W>
RFM_INLINE Vec<W> vabs(Vec<W> x) {
  return reinterpret_cast<Vec<W>>(reinterpret_cast<Mask<W>>(x) & 0x7fffffffffffffffLL);
}

// At a fixed height an RPC00B cubic is a cubic in (l, p) with ten
// coefficients; collapsing the height once per point makes each Newton
// iteration (values and gradients of cubics in two variables) cheap.
template <int W>
struct Bivariate {
  Vec<W> c0, cl, cp, clp, cll, cpp, cllp, clpp, clll, cppp;
};

template <int W, class C>
RFM_INLINE Bivariate<W> collapse(const C* c, Vec<W> h) {
  Bivariate<W> b;
  b.c0 = c[0] + h * (c[3] + h * (c[9] + h * c[19]));
  b.cl = c[1] + h * (c[5] + h * c[13]);
  b.cp = c[2] + h * (c[6] + h * c[16]);
  b.clp = c[4] + c[10] * h;
  b.cll = c[7] + c[17] * h;
  b.cpp = c[8] + c[18] * h;
  b.cllp = c[14] + (h - h);
  b.clpp = c[12] + (h - h);
  b.clll = c[11] + (h - h);
  b.cppp = c[15] + (h - h);
  return b;
}

// num - t den, coefficient by coefficient: the cubic whose root is num/den = t.
template <int W>
RFM_INLINE Bivariate<W> minus_times(const Bivariate<W>& num, Vec<W> t, const Bivariate<W>& den) {
  Bivariate<W> b;
  b.c0 = num.c0 - t * den.c0;
  b.cl = num.cl - t * den.cl;
  b.cp = num.cp - t * den.cp;
  b.clp = num.clp - t * den.clp;
  b.cll = num.cll - t * den.cll;
  b.cpp = num.cpp - t * den.cpp;
  b.cllp = num.cllp - t * den.cllp;
  b.clpp = num.clpp - t * den.clpp;
  b.clll = num.clll - t * den.clll;
  b.cppp = num.cppp - t * den.cppp;
  return b;
}

template <int W>
RFM_INLINE Vec<W> value(const Bivariate<W>& b, Vec<W> l, Vec<W> p) {
  return b.c0 + l * (b.cl + l * (b.cll + l * b.clll)) + p * (b.cp + p * (b.cpp + p * b.cppp)) +
         (l * p) * (b.clp + l * b.cllp + p * b.clpp);
}

template <int W>
RFM_INLINE void gradient(const Bivariate<W>& b, Vec<W> l, Vec<W> p, Vec<W>& dl, Vec<W>& dp) {
  dl =
      b.cl + l * (2.0 * b.cll + (3.0 * l) * b.clll) + p * (b.clp + (2.0 * l) * b.cllp + p * b.clpp);
  dp =
      b.cp + p * (2.0 * b.cpp + (3.0 * p) * b.cppp) + l * (b.clp + l * b.cllp + (2.0 * p) * b.clpp);
}

// Lane outcome of the fast path.
enum : std::uint8_t { kLaneDone = 0, kLanePolish = 1, kLaneScalar = 2 };

struct FastInverse {
  const RfmModel* model;
  const double* fit_l;
  const double* fit_p;
  double tol, max_x;
  int max_iterations;
  double ulp_l, ulp_p;  // bounds of one ulp of lon/lat, in normalized units
};

// The forward model on degrees, as ground_to_image's batch evaluates it, for
// the rounding check.
template <int W>
RFM_INLINE void forward_degrees(const RfmModel& m, const double* lon, const double* lat,
                                const double* height, Vec<W>& col, Vec<W>& row) {
  const Normalization& nm = m.norm;
  const Vec<W> l = simd::wrap_difference<W>(simd::load<W>(lon) - nm.lon_off) * (1.0 / nm.lon_scale);
  const Vec<W> p = (simd::load<W>(lat) - nm.lat_off) * (1.0 / nm.lat_scale);
  const Vec<W> h = (simd::load<W>(height) - nm.height_off) * (1.0 / nm.height_scale);
  col = simd::cubic20<W, double>(m.samp_num.data(), l, p, h) /
            simd::cubic20<W, double>(m.samp_den.data(), l, p, h) * nm.samp_scale +
        nm.samp_off + kRpcToGdalPixelShift;
  row = simd::cubic20<W, double>(m.line_num.data(), l, p, h) /
            simd::cubic20<W, double>(m.line_den.data(), l, p, h) * nm.line_scale +
        nm.line_off + kRpcToGdalPixelShift;
}

// W points: Newton on gu = samp_num - u samp_den = 0, gv = line_num - v
// line_den = 0 (Gong & Zhang 2003, eq. 1-2 with the denominators multiplied
// out: the same roots where the denominators do not vanish, and no division
// per evaluation) until every lane meets the tolerance (or max_iterations).
// The pixel residual |gu / sd| ss, |gv / ld| ls is tested as
// (gu ss ld)^2 + (gv ls sd)^2 <= tol^2 (sd ld)^2. A lane that ends
// unconverged, non-finite or outside the domain is handed to the scalar
// solver, which has the damping and the diagnostics; a converged lane is a
// root of the same equations.
// The six cubics of the kernel with each coefficient in every lane: a
// multiply-add then takes its coefficient as a memory operand instead of a
// broadcast first. Built once per call of the kernel.
template <int W>
struct LaneCoefficients {
  Vec<W> samp_num[kTermCount], samp_den[kTermCount], line_num[kTermCount], line_den[kTermCount],
      fit_l[kTermCount], fit_p[kTermCount];

  explicit LaneCoefficients(const FastInverse& f) {
    const RfmModel& m = *f.model;
    for (int j = 0; j < kTermCount; ++j) {
      samp_num[j] = simd::splat<W>(m.samp_num[j]);
      samp_den[j] = simd::splat<W>(m.samp_den[j]);
      line_num[j] = simd::splat<W>(m.line_num[j]);
      line_den[j] = simd::splat<W>(m.line_den[j]);
      fit_l[j] = simd::splat<W>(f.fit_l[j]);
      fit_p[j] = simd::splat<W>(f.fit_p[j]);
    }
  }
};

template <int W>
RFM_INLINE void inverse_block(const FastInverse& f, const LaneCoefficients<W>& lc,
                              const double* col, const double* row, const double* height,
                              double* lon, double* lat, std::uint8_t* lane) {
  const RfmModel& m = *f.model;
  const Normalization& n = m.norm;
  const double ss = n.samp_scale, ls = n.line_scale;
  const Vec<W> tu = (simd::load<W>(col) - kRpcToGdalPixelShift - n.samp_off) * (1.0 / ss);
  const Vec<W> tv = (simd::load<W>(row) - kRpcToGdalPixelShift - n.line_off) * (1.0 / ls);
  const Vec<W> h = (simd::load<W>(height) - n.height_off) * (1.0 / n.height_scale);
  // Start: the fitted inverse polynomial in (u, v, h).
  Vec<W> l = simd::cubic20<W, Vec<W>>(lc.fit_l, tu, tv, h),
         p = simd::cubic20<W, Vec<W>>(lc.fit_p, tu, tv, h);
  const Bivariate<W> sd = collapse<W>(lc.samp_den, h), ld = collapse<W>(lc.line_den, h);
  const Bivariate<W> gu = minus_times<W>(collapse<W>(lc.samp_num, h), tu, sd);
  const Bivariate<W> gv = minus_times<W>(collapse<W>(lc.line_num, h), tv, ld);
  const double tol2 = f.tol * f.tol;
  // Every lane takes the first Newton step: the start is tenths of a pixel
  // off, far from any useful tolerance, so the residual at the start (which
  // needs the denominators too) is not worth testing.
  Vec<W> fu = value<W>(gu, l, p), fv = value<W>(gv, l, p);
  Vec<W> gu_l, gu_p, gv_l, gv_p, idet, sdv, ldv, e2;
  gradient<W>(gu, l, p, gu_l, gu_p);
  gradient<W>(gv, l, p, gv_l, gv_p);
  Mask<W> conv{}, pending{};
  for (int it = 1;; ++it) {
    // A singular Jacobian gives non-finite values, which end in the scalar path.
    if (it != 2) idet = simd::reciprocal<W>(gu_l * gv_p - gu_p * gv_l);
    const Vec<W> dl = (gu_p * fv - gv_p * fu) * idet, dp = (gv_l * fu - gu_l * fv) * idet;
    l = it == 1 ? l + dl : simd::select<W>(pending, l + dl, l);
    p = it == 1 ? p + dp : simd::select<W>(pending, p + dp, p);
    fu = value<W>(gu, l, p);
    fv = value<W>(gv, l, p);
    sdv = value<W>(sd, l, p);
    ldv = value<W>(ld, l, p);
    const Vec<W> eu = fu * (ss * ldv), ev = fv * (ls * sdv), s = sdv * ldv;
    e2 = eu * eu + ev * ev;
    const Vec<W> limit2 = tol2 * (s * s);
    conv = simd::le<W>(e2, limit2);
    pending = simd::gt<W>(e2, limit2);  // NaN is neither: the scalar path
    if (simd::lane_bits<W>(pending) == 0 || it >= f.max_iterations) break;
    // The second step reuses the first Jacobian (a chord step): after one
    // Newton step from the start the residual is ~1e-8 px, and over a step of
    // tenths of a pixel the Jacobian changes by millionths of itself, so the
    // chord step lands as close as Newton's would, without the gradients and
    // the division. Later steps (rare) are Newton steps again.
    if (it >= 2) {
      gradient<W>(gu, l, p, gu_l, gu_p);
      gradient<W>(gv, l, p, gv_l, gv_p);
    }
  }
  Vec<W> glon = n.lon_off + l * n.lon_scale;
  glon = simd::select<W>(glon > 180.0, glon - 360.0, glon);
  glon = simd::select<W>(glon < -180.0, glon + 360.0, glon);
  simd::store<W>(lon, glon);
  simd::store<W>(lat, n.lat_off + p * n.lat_scale);
  // Rounding to degrees could push the residual over the tolerance. Half an
  // ulp of lon/lat through the Jacobian (in pixels, times |sd ld| like the
  // residual) bounds what it may add; the Jacobian is that of an earlier
  // iterate, hence the factor 2. For lanes without that margin the forward
  // model on the rounded degrees decides, and the scalar 3x3 search runs only
  // where it is still over.
  const Vec<W> as = vabs<W>(ss * ldv), al = vabs<W>(ls * sdv);
  const Vec<W> bound = (vabs<W>(gu_l) * as + vabs<W>(gv_l) * al) * f.ulp_l +
                       (vabs<W>(gu_p) * as + vabs<W>(gv_p) * al) * f.ulp_p;
  const Vec<W> room = f.tol * vabs<W>(sdv * ldv) - bound;
  const Vec<W> max_x = simd::splat<W>(f.max_x);
  const Mask<W> ok = conv & simd::le<W>(vabs<W>(l), max_x) & simd::le<W>(vabs<W>(p), max_x);
  Mask<W> risky = ok & ~(simd::gt<W>(room, simd::splat<W>(0.0)) & simd::le<W>(e2, room * room));
  if (simd::lane_bits<W>(risky) != 0) {
    Vec<W> fc, fr;
    forward_degrees<W>(m, lon, lat, height, fc, fr);
    const Vec<W> dc = fc - simd::load<W>(col), dr = fr - simd::load<W>(row);
    risky &= ~simd::le<W>(dc * dc + dr * dr, simd::splat<W>(tol2));
  }
  const unsigned ok_bits = simd::lane_bits<W>(ok), risky_bits = simd::lane_bits<W>(risky);
  for (int k = 0; k < W; ++k)
    lane[k] = !((ok_bits >> k) & 1u)     ? kLaneScalar
              : ((risky_bits >> k) & 1u) ? kLanePolish
                                         : kLaneDone;
}

template <int W>
RFM_INLINE void inverse_loop(const FastInverse& f, std::size_t n, const double* col,
                             const double* row, const double* height, double* lon, double* lat,
                             std::uint8_t* lane) {
  const LaneCoefficients<W> lc(f);
  std::size_t start = 0;
  for (; start + W <= n; start += W)
    inverse_block<W>(f, lc, col + start, row + start, height + start, lon + start, lat + start,
                     lane + start);
  if (start < n) {
    double bc[W], br[W], bh[W], bl[W], bp[W];
    std::uint8_t bf[W];
    for (std::size_t k = 0; k < W; ++k) {
      const std::size_t i = std::min(start + k, n - 1);
      bc[k] = col[i];
      br[k] = row[i];
      bh[k] = height[i];
    }
    inverse_block<W>(f, lc, bc, br, bh, bl, bp, bf);
    for (std::size_t k = 0; start + k < n; ++k) {
      lon[start + k] = bl[k];
      lat[start + k] = bp[k];
      lane[start + k] = bf[k];
    }
  }
}

RFM_TARGET_AVX512 void inverse_avx512(const FastInverse& f, std::size_t n, const double* col,
                                      const double* row, const double* height, double* lon,
                                      double* lat, std::uint8_t* lane) {
  inverse_loop<8>(f, n, col, row, height, lon, lat, lane);
}
RFM_TARGET_AVX2 void inverse_avx2(const FastInverse& f, std::size_t n, const double* col,
                                  const double* row, const double* height, double* lon, double* lat,
                                  std::uint8_t* lane) {
  inverse_loop<4>(f, n, col, row, height, lon, lat, lane);
}
void inverse_baseline(const FastInverse& f, std::size_t n, const double* col, const double* row,
                      const double* height, double* lon, double* lat, std::uint8_t* lane) {
  inverse_loop<2>(f, n, col, row, height, lon, lat, lane);
}

void inverse_batch(const FastInverse& f, std::size_t n, const double* col, const double* row,
                   const double* height, double* lon, double* lat, std::uint8_t* lane) {
  switch (simd::level()) {
    case simd::Level::Avx512:
      return inverse_avx512(f, n, col, row, height, lon, lat, lane);
    case simd::Level::Avx2:
      return inverse_avx2(f, n, col, row, height, lon, lat, lane);
    case simd::Level::Baseline:
      break;
  }
  inverse_baseline(f, n, col, row, height, lon, lat, lane);
}

// One ulp of the largest |x| within `reach` of `centre`.
double ulp_bound(double centre, double reach) {
  const double x = std::fabs(centre) + std::fabs(reach);
  return std::nextafter(x, INFINITY) - x;
}

}  // namespace

void ImageToGround::solve(std::size_t count, const double* col, const double* row,
                          const double* height, double* lon, double* lat,
                          InverseStatus* status) const {
  const Normalization& n = model_.norm;
  FastInverse f;
  f.model = &model_;
  f.fit_l = fit_l_.data();
  f.fit_p = fit_p_.data();
  f.tol = options_.pixel_tolerance;
  f.max_x = options_.max_domain_excursion;
  f.max_iterations = options_.max_iterations;
  const double lon_reach = std::min(180.0, std::fabs(n.lon_scale) * f.max_x);
  f.ulp_l =
      ulp_bound(std::min(180.0, std::fabs(n.lon_off) + lon_reach), 0.0) / std::fabs(n.lon_scale);
  f.ulp_p =
      ulp_bound(std::min(90.0, std::fabs(n.lat_off) + std::fabs(n.lat_scale) * f.max_x), 0.0) /
      std::fabs(n.lat_scale);
  // Chunks keep the lane flags on the stack.
  constexpr std::size_t kChunk = 256;
  std::uint8_t lane[kChunk];
  for (std::size_t start = 0; start < count; start += kChunk) {
    const std::size_t m = std::min(kChunk, count - start);
    inverse_batch(f, m, col + start, row + start, height + start, lon + start, lat + start, lane);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = start + k;
      if (lane[k] == kLaneDone) {
        if (status) status[i] = InverseStatus::Converged;
      } else if (lane[k] == kLanePolish) {
        GroundPoint g{lon[i], lat[i], height[i]};
        polish({col[i], row[i]}, g);
        lon[i] = g.lon;
        lat[i] = g.lat;
        if (status) status[i] = InverseStatus::Converged;
      } else {
        const InverseResult r = solve({col[i], row[i]}, height[i]);
        lon[i] = r.ground.lon;
        lat[i] = r.ground.lat;
        if (status) status[i] = r.status;
      }
    }
  }
}

double degree_rounding_limit_px(const RfmModel& model, const GroundPoint& ground) {
  ImageJacobian j;
  ground_to_image(model, ground, j);
  const double ulp_lon = std::nextafter(std::fabs(ground.lon), INFINITY) - std::fabs(ground.lon);
  const double ulp_lat = std::nextafter(std::fabs(ground.lat), INFINITY) - std::fabs(ground.lat);
  const double ac = j.dcol_dlon * ulp_lon, ar = j.drow_dlon * ulp_lon;
  const double bc = j.dcol_dlat * ulp_lat, br = j.drow_dlat * ulp_lat;
  return 0.5 * std::max(std::hypot(ac + bc, ar + br), std::hypot(ac - bc, ar - br));
}

InverseResult image_to_ground(const RfmModel& model, const ImagePoint& image, double height,
                              const InverseOptions& options) {
  return ImageToGround(model, options).solve(image, height);
}

}  // namespace rfm
