// RPC refinement with the affine-corrected RFM (rpc_refinement.hpp).
#include "rfm/fit/rpc_refinement.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "fit/outlier_rejection.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_correction.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {
namespace {

// A point in RPC00B pixels: measured (true) and predicted by the source RPC.
struct Obs {
  double r = 0.0, c = 0.0;    // true, RPC00B
  double rr = 0.0, rc = 0.0;  // RFM, RPC00B
  double w = 1.0;             // 1 / sigma^2
};

// Through SOURCE's whole model: a correction it has is refined on top of.
Obs observe(const RfmModel& m, const FitPoint& p) {
  const ImagePoint q = ground_to_corrected_image(m, GroundPoint{p.lon, p.lat, p.height});
  Obs o;
  o.r = p.row - kRpcToGdalPixelShift;
  o.c = p.col - kRpcToGdalPixelShift;
  o.rr = q.row - kRpcToGdalPixelShift;
  o.rc = q.col - kRpcToGdalPixelShift;
  o.w = 1.0 / (p.sigma_px * p.sigma_px);
  return o;
}

// The radial kinds' frame: the image centre and half diagonal, RPC00B px.
struct RadialFrame {
  double row = 0.0, col = 0.0, radius = 1.0;
};

RadialFrame radial_frame(const RfmModel& source) {
  const ImageBox b = source.image_domain();
  RadialFrame f;
  f.row = 0.5 * (b.min_row + b.max_row) - kRpcToGdalPixelShift;
  f.col = 0.5 * (b.min_col + b.max_col) - kRpcToGdalPixelShift;
  f.radius = std::max(0.5 * std::hypot(b.max_row - b.min_row, b.max_col - b.min_col), 1.0);
  return f;
}

// A correction: affine(true) = D(RFM), D the radial part (identity when
// k1 = k2 = 0).
struct Correction {
  AffineCorrection a;
  RadialFrame frame;
  double k1 = 0.0, k2 = 0.0;

  bool radial() const { return k1 != 0.0 || k2 != 0.0; }
  void distort(double rr, double rc, double& dr, double& dc) const {
    const double y = (rr - frame.row) / frame.radius, x = (rc - frame.col) / frame.radius;
    const double r2 = x * x + y * y, f = k1 * r2 + k2 * r2 * r2;
    dr = rr + (rr - frame.row) * f;
    dc = rc + (rc - frame.col) * f;
  }
  bool to_image(double rr, double rc, double& r, double& c) const {
    double dr = rr, dc = rc;
    if (radial()) distort(rr, rc, dr, dc);
    return a.to_image(dr, dc, r, c);
  }
  double determinant() const { return a.determinant(); }
  /// The same distortion as BrownConradyDistortion (scale = R).
  BrownConradyDistortion brown_conrady() const {
    BrownConradyDistortion d;
    d.principal_row = frame.row;
    d.principal_col = frame.col;
    d.scale_row = d.scale_col = frame.radius;
    d.k1 = k1;
    d.k2 = k2;
    return d;
  }
};

// The radial kinds: one weighted least squares for both axes (k1, k2 are
// shared), unknowns u1 v1 w1 u2 v2 w2 R*k1 [R*k2]:
//   u1 r + v1 c + w1 - R y (k1 rho^2 + k2 rho^4) = rr,  y = (rr - pr) / R,
// likewise for the column with x = (rc - pc) / R.
Correction estimate_radial(const std::vector<Obs>& obs, bool with_k2, const RadialFrame& f,
                           double mr, double mc) {
  const int k = with_k2 ? 8 : 7;
  const auto n = static_cast<Eigen::Index>(obs.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, k);
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Obs& o = obs[static_cast<std::size_t>(i)];
    const double sq = std::sqrt(o.w);
    const double y = (o.rr - f.row) / f.radius, x = (o.rc - f.col) / f.radius;
    const double r2 = x * x + y * y;
    A(2 * i, 0) = o.r - mr;
    A(2 * i, 1) = o.c - mc;
    A(2 * i, 2) = 1.0;
    A(2 * i, 6) = -y * r2;
    A(2 * i + 1, 3) = o.r - mr;
    A(2 * i + 1, 4) = o.c - mc;
    A(2 * i + 1, 5) = 1.0;
    A(2 * i + 1, 6) = -x * r2;
    if (with_k2) {
      A(2 * i, 7) = -y * r2 * r2;
      A(2 * i + 1, 7) = -x * r2 * r2;
    }
    b(2 * i) = o.rr;
    b(2 * i + 1) = o.rc;
    A.row(2 * i) *= sq;
    A.row(2 * i + 1) *= sq;
    b(2 * i) *= sq;
    b(2 * i + 1) *= sq;
  }
  const Eigen::VectorXd p = A.colPivHouseholderQr().solve(b);
  Correction c;
  c.frame = f;
  // The columns carry y rho^2 = (rr - pr) rho^2 / R: k1 = p6 / R.
  c.k1 = p(6) / f.radius;
  c.k2 = with_k2 ? p(7) / f.radius : 0.0;
  c.a.row = {p(0), p(1), p(2) - p(0) * mr - p(1) * mc};
  c.a.col = {p(3), p(4), p(5) - p(3) * mr - p(4) * mc};
  return c;
}

// Weighted least squares of the correction (true -> RFM). The design is
// centred on the points' mean for conditioning.
Correction estimate(const std::vector<Obs>& obs, CorrectionKind kind, const RadialFrame& frame) {
  double sw = 0.0, mr = 0.0, mc = 0.0;
  for (const Obs& o : obs) {
    sw += o.w;
    mr += o.w * o.r;
    mc += o.w * o.c;
  }
  mr /= sw;
  mc /= sw;
  if (is_radial(kind)) return estimate_radial(obs, kind == CorrectionKind::RadialK2, frame, mr, mc);
  Correction result;
  result.frame = frame;
  AffineCorrection& a = result.a;
  const auto n = static_cast<Eigen::Index>(obs.size());
  auto solve = [&](int cols, auto design, auto target) {
    Eigen::MatrixXd A(n, cols);
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Obs& o = obs[static_cast<std::size_t>(i)];
      const double sq = std::sqrt(o.w);
      design(o, A.row(i));
      A.row(i) *= sq;
      b(i) = sq * target(o);
    }
    return Eigen::VectorXd(A.colPivHouseholderQr().solve(b));
  };
  switch (kind) {
    case CorrectionKind::Shift: {
      double dr = 0.0, dc = 0.0;
      for (const Obs& o : obs) {
        dr += o.w * (o.rr - o.r);
        dc += o.w * (o.rc - o.c);
      }
      a.row = {1.0, 0.0, dr / sw};
      a.col = {0.0, 1.0, dc / sw};
      break;
    }
    case CorrectionKind::ShiftDrift: {
      // RFM row - row = a + b (row - mr); RFM col - col = d + e (row - mr).
      auto design = [&](const Obs& o, auto row) {
        row(0) = 1.0;
        row(1) = o.r - mr;
      };
      const Eigen::VectorXd x = solve(2, design, [](const Obs& o) { return o.rr - o.r; });
      const Eigen::VectorXd y = solve(2, design, [](const Obs& o) { return o.rc - o.c; });
      a.row = {1.0 + x(1), 0.0, x(0) - x(1) * mr};
      a.col = {y(1), 1.0, y(0) - y(1) * mr};
      break;
    }
    case CorrectionKind::Affine: {
      auto design = [&](const Obs& o, auto row) {
        row(0) = o.r - mr;
        row(1) = o.c - mc;
        row(2) = 1.0;
      };
      const Eigen::VectorXd x = solve(3, design, [](const Obs& o) { return o.rr; });
      const Eigen::VectorXd y = solve(3, design, [](const Obs& o) { return o.rc; });
      a.row = {x(0), x(1), x(2) - x(0) * mr - x(1) * mc};
      a.col = {y(0), y(1), y(2) - y(0) * mr - y(1) * mc};
      break;
    }
    case CorrectionKind::Radial:
    case CorrectionKind::RadialK2:
      break;
  }
  return result;
}

// Corrected - measured (px) of one observation.
void after(const Correction& a, const Obs& o, double& dr, double& dc) {
  double r = 0.0, c = 0.0;
  a.to_image(o.rr, o.rc, r, c);
  dr = r - o.r;
  dc = c - o.c;
}

struct SummaryBuilder {
  std::vector<double> r, c;
  void add(double dr, double dc) {
    if (!std::isfinite(dr) || !std::isfinite(dc)) return;
    r.push_back(dr);
    c.push_back(dc);
  }
  ResidualSummary get() const {
    ResidualSummary s;
    s.points = r.size();
    if (r.empty()) return s;
    double s2 = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      s2 += r[i] * r[i] + c[i] * c[i];
      s.max_px = std::max(s.max_px, std::hypot(r[i], c[i]));
      s.mean_row_px += r[i];
      s.mean_col_px += c[i];
    }
    const double n = static_cast<double>(r.size());
    s.rms_px = std::sqrt(s2 / (2.0 * n));
    s.mean_row_px /= n;
    s.mean_col_px /= n;
    for (std::size_t i = 0; i < r.size(); ++i) {
      s.std_row_px += (r[i] - s.mean_row_px) * (r[i] - s.mean_row_px);
      s.std_col_px += (c[i] - s.mean_col_px) * (c[i] - s.mean_col_px);
    }
    s.std_row_px = std::sqrt(s.std_row_px / n);
    s.std_col_px = std::sqrt(s.std_col_px / n);
    return s;
  }
};

// The inverse of the correction: true = M (rfm) + t, RPC00B pixels.
void inverse(const AffineCorrection& a, double m[2][2], double t[2]) {
  const double det = a.determinant();
  m[0][0] = a.col[1] / det;
  m[0][1] = -a.row[1] / det;
  m[1][0] = -a.col[0] / det;
  m[1][1] = a.row[0] / det;
  t[0] = -(m[0][0] * a.row[2] + m[0][1] * a.col[2]);
  t[1] = -(m[1][0] * a.row[2] + m[1][1] * a.col[2]);
}

// Largest |standard - corrected| over a grid offset from any fitting grid;
// `corrected(g)` is the corrected model's image point (GDAL convention).
template <class Corrected>
double max_error(const RfmModel& standard, const RfmModel& source, Corrected&& corrected) {
  const GroundBox b = source.ground_domain();
  const int n = 37, layers = 9;
  double worst = 0.0;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * (j + 0.5) / n,
                            b.min_lat + (b.max_lat - b.min_lat) * (i + 0.5) / n,
                            b.min_height + (b.max_height - b.min_height) * (k + 0.5) / layers};
        const ImagePoint p = ground_to_image(standard, g);
        const ImagePoint q = corrected(g);
        const double e = std::hypot(p.col - q.col, p.row - q.row);
        if (std::isfinite(e)) worst = std::max(worst, e);
      }
  return worst;
}

// No exact form: an order-3 RFM with separate denominators fitted to the
// corrected model (`corrected(g)`, GDAL convention) on a dense grid of the
// source's domain.
template <class Corrected>
RfmModel refit_over_domain(const RfmModel& source, Corrected&& corrected) {
  const GroundBox b = source.ground_domain();
  FitPoints pts;
  const int g = 21, layers = 11;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < g; ++i)
      for (int j = 0; j < g; ++j) {
        FitPoint p;
        p.lon = b.min_lon + (b.max_lon - b.min_lon) * j / (g - 1);
        p.lat = b.min_lat + (b.max_lat - b.min_lat) * i / (g - 1);
        p.height = b.min_height + (b.max_height - b.min_height) * k / (layers - 1);
        const ImagePoint q = corrected(GroundPoint{p.lon, p.lat, p.height});
        p.col = q.col;
        p.row = q.row;
        if (std::isfinite(p.col) && std::isfinite(p.row)) pts.push_back(p);
      }
  FitOptions fo;
  fo.order = 3;
  fo.denominator = Denominator::Separate;
  fo.regularization = Regularization::none();
  return fit_rfm(pts, fo).model;
}

void require_enough_points(CorrectionKind kind, std::size_t points) {
  const int need = correction_minimum_points(kind);
  if (static_cast<int>(points) < need)
    throw Error(ErrorKind::InvalidContent,
                points >= 1 ? ErrorLocation().with_remedy("RefineOptions.kind") : ErrorLocation(),
                std::string("GCPs: the ") + to_string(kind) + " correction (" +
                    std::to_string(correction_parameters(kind)) +
                    " parameters) needs >= " + std::to_string(need) + " control points, got " +
                    std::to_string(points) + (points >= 1 ? "; use the shift correction" : ""));
}

// Why the control points cannot determine a correction of this kind ("" when
// they can): on one straight line of the image the affine correction is
// singular (nothing says how the image shears across the line), on one image
// row the drift along rows is; a fit would give no model at all. "One line"
// is within 1/1000 of the points' extent along it: the correction across the
// line would be extrapolated a thousandfold.
std::string undetermined_correction(const std::vector<Obs>& obs, CorrectionKind kind) {
  if (kind == CorrectionKind::Shift || obs.size() < 2) return "";
  const double n = static_cast<double>(obs.size());
  double mr = 0.0, mc = 0.0;
  for (const Obs& o : obs) mr += o.r / n, mc += o.c / n;
  double srr = 0.0, scc = 0.0, src = 0.0;
  for (const Obs& o : obs) {
    srr += (o.r - mr) * (o.r - mr) / n;
    scc += (o.c - mc) * (o.c - mc) / n;
    src += (o.r - mr) * (o.c - mc) / n;
  }
  // The spreads (RMS, px) along and across the points' principal line.
  const double half = 0.5 * (srr + scc),
               d = std::sqrt(0.25 * (srr - scc) * (srr - scc) + src * src);
  const double along = std::sqrt(half + d), across = std::sqrt(std::max(half - d, 0.0));
  const double rows = std::sqrt(srr), limit = 1e-3 * std::max(along, 1.0);
  const std::string points = "the " + std::to_string(obs.size()) + " control points";
  auto px = [](double v) { return format_double(std::round(v * 1000) / 1000); };
  if (kind == CorrectionKind::ShiftDrift && rows <= limit)
    return points + " lie on one image row (rows spread " + px(rows) + " px RMS, columns " +
           px(along) + " px), so the drift along rows is undetermined";
  if ((kind == CorrectionKind::Affine || is_radial(kind)) && across <= limit)
    return points + " are collinear: they lie on one straight line of the image (" + px(across) +
           " px RMS across it, " + px(along) +
           " px along it), so the affine correction is "
           "undetermined";
  return "";
}

// Corrected - measured (Euclidean px) of every observation.
std::vector<double> residual_norms(const Correction& a, const std::vector<Obs>& obs) {
  std::vector<double> r(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    double dr = 0.0, dc = 0.0;
    after(a, obs[i], dr, dc);
    r[i] = std::isfinite(dr) && std::isfinite(dc) ? std::hypot(dr, dc) : INFINITY;
  }
  return r;
}

double kth(std::vector<double> v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The high-breakdown screen of the fit (gross_error_screen.hpp) for a
// correction: least median of squares over minimal sets of the correction,
// then the set the correction explains within max(threshold, 3.72 x the
// robust noise), refitted until stable. Returns the outlier mask.
std::vector<bool> screen_correction(const std::vector<Obs>& obs, CorrectionKind kind,
                                    const RadialFrame& frame, double threshold_px,
                                    double& screen_threshold) {
  const std::size_t n = obs.size();
  const std::size_t m = static_cast<std::size_t>(correction_minimum_points(kind));
  std::vector<bool> outlier(n, false);
  screen_threshold = threshold_px;
  if (n < m + 3 || threshold_px <= 0.0) return outlier;
  const std::size_t h = (n + m + 1) / 2;
  std::mt19937 rng(20030101u);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  double best = INFINITY;
  std::vector<double> best_r;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::size_t> s;
    while (s.size() < m) {
      const std::size_t i = pick(rng);
      if (std::find(s.begin(), s.end(), i) == s.end()) s.push_back(i);
    }
    std::vector<Obs> subset;
    for (std::size_t i : s) subset.push_back(obs[i]);
    const Correction a = estimate(subset, kind, frame);
    if (!std::isfinite(a.determinant()) || std::fabs(a.determinant()) < 1e-6) continue;
    std::vector<double> r = residual_norms(a, obs);
    const double med = kth(r, h - 1);
    if (med < best) {
      best = med;
      best_r = std::move(r);
    }
  }
  if (best_r.empty()) return outlier;
  std::vector<bool> kept(n);
  for (std::size_t i = 0; i < n; ++i) kept[i] = best_r[i] <= best;
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::vector<Obs> subset;
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i]) subset.push_back(obs[i]);
    const std::vector<double> r = residual_norms(estimate(subset, kind, frame), obs);
    std::vector<double> kr;
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i]) kr.push_back(r[i]);
    screen_threshold = std::max(threshold_px, 3.72 * kth(kr, kr.size() / 2) / 1.1774);
    std::vector<bool> next(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = r[i] <= screen_threshold;
    if (next == kept) break;
    kept = next;
  }
  for (std::size_t i = 0; i < n; ++i) outlier[i] = !kept[i];
  return outlier;
}

// The correction from the control points: the screen, then the iterative
// residual test (outlier_rejection.hpp) started from its outliers, no cap.
// Returns the outlier mask; the correction goes to `a`.
// The radial kinds are screened with the affine's minimal sets; the residual
// test re-admits what the radial terms explain.
std::vector<bool> estimate_without_outliers(const std::vector<Obs>& obs, CorrectionKind kind,
                                            const RadialFrame& frame, const RefineOptions& opt,
                                            Correction& a) {
  double screen_threshold = 0.0;
  std::vector<bool> screened = screen_correction(
      obs, CorrectionKind::Affine == kind || obs.size() < 6 ? kind : CorrectionKind::Affine, frame,
      opt.outlier_threshold_px, screen_threshold);
  OutlierTestOptions test;
  test.threshold_px = opt.outlier_threshold_px;
  test.max_outliers = obs.size();
  test.min_kept = static_cast<std::size_t>(correction_minimum_points(kind));
  return reject_outliers(
      obs.size(), test,
      [&](const std::vector<bool>& keep) {
        std::vector<Obs> subset;
        for (std::size_t i = 0; i < obs.size(); ++i)
          if (keep[i]) subset.push_back(obs[i]);
        a = estimate(subset, kind, frame);
      },
      [&](std::size_t i, double& dr, double& dc) { after(a, obs[i], dr, dc); }, screened);
}

// Leave-one-out RMS per axis (px) of a correction (fitted on its inliers
// less the point) over the points `scored`.
double leave_one_out_rms(const std::vector<Obs>& obs, const std::vector<bool>& outlier,
                         const std::vector<bool>& scored, CorrectionKind kind,
                         const RadialFrame& frame) {
  double s2 = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!scored[i]) continue;
    std::vector<Obs> others;
    for (std::size_t j = 0; j < obs.size(); ++j)
      if (j != i && !outlier[j]) others.push_back(obs[j]);
    if (static_cast<int>(others.size()) < correction_minimum_points(kind)) return NAN;
    double dr = 0.0, dc = 0.0;
    after(estimate(others, kind, frame), obs[i], dr, dc);
    if (!std::isfinite(dr) || !std::isfinite(dc)) continue;
    s2 += dr * dr + dc * dc;
    count += 2;
  }
  return count ? std::sqrt(s2 / static_cast<double>(count)) : NAN;
}

// More outliers than the method can separate: refused with the numbers.
void refuse_if_inseparable(const std::vector<Obs>& obs, const std::vector<bool>& outlier,
                           const Correction& a, const RefineOptions& opt, const std::string& hint) {
  std::vector<double> bad;
  const std::vector<double> r = residual_norms(a, obs);
  for (std::size_t i = 0; i < obs.size(); ++i)
    if (outlier[i]) bad.push_back(r[i]);
  if (static_cast<double>(bad.size()) <= opt.max_outlier_fraction * static_cast<double>(obs.size()))
    return;
  std::sort(bad.begin(), bad.end());
  throw Error(ErrorKind::InvalidContent, {},
              "GCPs: " + std::to_string(bad.size()) + " of " + std::to_string(obs.size()) +
                  " points disagree with the correction the others support by more than " +
                  format_double(opt.outlier_threshold_px) + " px (median " +
                  format_double(std::round(bad[bad.size() / 2] * 10) / 10) + " px, largest " +
                  format_double(std::round(bad.back() * 10) / 10) + " px); more than " +
                  format_double(opt.max_outlier_fraction * 100) +
                  "% cannot be told apart from the good points, so no model is written; check "
                  "the GCP file (point ids, pixel convention, ground CRS, lon/lat order)" +
                  hint);
}

// GCPs far outside the RPC's ground domain: the usual cause is swapped
// longitude and latitude or the wrong CRS; refused with that hint.
void require_inside_domain(const RfmModel& source, const FitPoints& pts, double tolerance) {
  const GroundBox b = source.ground_domain();
  const double wl = std::max(b.max_lon - b.min_lon, 1e-9),
               wp = std::max(b.max_lat - b.min_lat, 1e-9);
  auto outside = [&](double lon, double lat) {
    const double dl = std::max({b.min_lon - lon, lon - b.max_lon, 0.0}) / wl;
    const double dp = std::max({b.min_lat - lat, lat - b.max_lat, 0.0}) / wp;
    return std::max(dl, dp);
  };
  std::size_t far = 0, swapped_inside = 0;
  double worst = 0.0;
  const FitPoint* example = nullptr;
  for (const FitPoint& p : pts) {
    const double o = outside(p.lon, p.lat);
    if (o > tolerance) {
      ++far;
      if (o > worst) {
        worst = o;
        example = &p;
      }
      if (outside(p.lat, p.lon) <= tolerance) ++swapped_inside;
    }
  }
  if (far == 0) return;
  const bool swapped = swapped_inside * 2 > far;
  throw Error(ErrorKind::InvalidContent, {},
              "GCPs: " + std::to_string(far) + " of " + std::to_string(pts.size()) +
                  " GCPs lie more than " + format_double(tolerance * 100) +
                  "% of the RPC's ground domain beyond it (lon " + format_double(b.min_lon) +
                  " to " + format_double(b.max_lon) + ", lat " + format_double(b.min_lat) + " to " +
                  format_double(b.max_lat) + "; e.g. " + example->id + " at lon " +
                  format_double(example->lon) + ", lat " + format_double(example->lat) + ", " +
                  format_double(std::round(worst * 10) / 10) + " domain widths out): " +
                  (swapped ? "with longitude and latitude swapped they would lie inside: the "
                             "GCP file has lat,lon where lon,lat is expected (or the CRS's axis "
                             "order is wrong)"
                           : "the ground coordinates are probably in another CRS than the one "
                             "assumed (give --gcp-srs) or belong to another image"));
}

// Residuals of the control points before and after the correction, and held
// out one at a time (the correction refitted without the point).
void add_control_residuals(const std::vector<Obs>& obs, const FitPoints& control,
                           const std::vector<bool>& outlier, CorrectionKind kind,
                           const Correction& fit, RefineResult& res) {
  const int need = correction_minimum_points(kind);
  SummaryBuilder cb, ca, lb, la;
  for (std::size_t i = 0; i < control.size(); ++i) {
    RefinedPoint rp;
    rp.id = control[i].id;
    rp.outlier = outlier[i];
    const Obs& o = obs[i];
    rp.before_row = o.rr - o.r;
    rp.before_col = o.rc - o.c;
    after(fit, o, rp.after_row, rp.after_col);
    rp.loo_row = rp.loo_col = std::numeric_limits<double>::quiet_NaN();
    if (!outlier[i]) {
      cb.add(rp.before_row, rp.before_col);
      ca.add(rp.after_row, rp.after_col);
      std::vector<Obs> others;
      for (std::size_t j = 0; j < obs.size(); ++j)
        if (j != i && !outlier[j]) others.push_back(obs[j]);
      if (static_cast<int>(others.size()) >= need) {
        after(estimate(others, kind, fit.frame), o, rp.loo_row, rp.loo_col);
        lb.add(rp.before_row, rp.before_col);
        la.add(rp.loo_row, rp.loo_col);
      }
    }
    res.points.push_back(rp);
  }
  res.control_before = cb.get();
  res.control_after = ca.get();
  res.loo_before = lb.get();
  res.loo_after = la.get();
}

void add_check_residuals(const RfmModel& source, const FitPoints& check, const Correction& fit,
                         RefineResult& res) {
  SummaryBuilder kb, ka;
  for (const FitPoint& p : check) {
    const Obs o = observe(source, p);
    RefinedPoint rp;
    rp.id = p.id;
    rp.check = true;
    rp.before_row = o.rr - o.r;
    rp.before_col = o.rc - o.c;
    after(fit, o, rp.after_row, rp.after_col);
    rp.loo_row = rp.loo_col = std::numeric_limits<double>::quiet_NaN();
    kb.add(rp.before_row, rp.before_col);
    ka.add(rp.after_row, rp.after_col);
    res.points.push_back(rp);
  }
  res.check_before = kb.get();
  res.check_after = ka.get();
}

// The corrected and the standard model, with ERR_BIAS / ERR_RAND (RPC00B:
// metres per horizontal axis) from the independent residuals: check points,
// else leave-one-out, else control.
// outer(inner(x)): the source's affine correction after the new one.
AffineCorrection compose(const AffineCorrection& outer, const AffineCorrection& inner) {
  AffineCorrection c;
  for (int i = 0; i < 3; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    c.row[k] = outer.row[0] * inner.row[k] + outer.row[1] * inner.col[k];
    c.col[k] = outer.col[0] * inner.row[k] + outer.col[1] * inner.col[k];
  }
  c.row[2] += outer.row[2];
  c.col[2] += outer.col[2];
  return c;
}

void finish_refinement(const RfmModel& source, RefineResult& res) {
  res.gsd_m = ground_sample_distance_m(source);
  const ResidualSummary& e = res.check_after.points > 0 ? res.check_after
                             : res.loo_after.points > 0 ? res.loo_after
                                                        : res.control_after;
  res.error_source = res.check_after.points > 0 ? "check points"
                     : res.loo_after.points > 0 ? "leave-one-out residuals of the control points"
                                                : "control points (no independent points)";
  const double bias_px =
      std::sqrt((e.mean_row_px * e.mean_row_px + e.mean_col_px * e.mean_col_px) / 2.0);
  const double rand_px =
      std::sqrt((e.std_row_px * e.std_row_px + e.std_col_px * e.std_col_px) / 2.0);
  FittedModelFinish finish = finish_like(source);
  finish.err_bias = bias_px * res.gsd_m;
  finish.err_rand = rand_px * res.gsd_m;

  // affine_0(affine_new(true)) = grid(distortion(RFM)): the source's chain
  // with the new affine correction before its own one.
  res.corrected = source;
  res.corrected.affine_correction = source.affine_correction
                                        ? compose(*source.affine_correction, res.correction)
                                        : res.correction;
  if (res.distortion) res.corrected.distortion = res.distortion;
  finish_fitted_model(res.corrected, finish);
  const bool only_affine = !res.corrected.distortion && !res.corrected.correction_grid;
  res.standard = only_affine ? fold_affine_correction(without_image_correction(source),
                                                      *res.corrected.affine_correction)
                             : refit_image_correction(res.corrected);
  finish_fitted_model(res.standard.model, finish);
  if (res.standard.method == FoldMethod::Refit)
    res.notes.push_back(std::string(!only_affine
                                        ? (res.distortion ? "the radial correction"
                                                          : "the model's lens distortion or grid")
                                        : "with separate line and sample denominators the affine "
                                          "correction") +
                        " has no exact RPC form; the standard RPC is a refit over the domain, max "
                        "approximation error " +
                        format_double(res.standard.max_error_px) + " px");
}

}  // namespace

const char* to_string(CorrectionKind k) {
  switch (k) {
    case CorrectionKind::Shift:
      return "shift";
    case CorrectionKind::ShiftDrift:
      return "shift-drift";
    case CorrectionKind::Affine:
      return "affine";
    case CorrectionKind::Radial:
      return "radial";
    case CorrectionKind::RadialK2:
      return "radial-k2";
  }
  return "?";
}

CorrectionKind correction_from_string(const std::string& s) {
  if (s == "shift") return CorrectionKind::Shift;
  if (s == "shift-drift" || s == "shift_drift") return CorrectionKind::ShiftDrift;
  if (s == "affine") return CorrectionKind::Affine;
  if (s == "radial") return CorrectionKind::Radial;
  if (s == "radial-k2" || s == "radial_k2") return CorrectionKind::RadialK2;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("RefineOptions.kind"),
              "expected shift, shift-drift, affine, radial or radial-k2, found '" + s + "'");
}

int correction_parameters(CorrectionKind k) {
  switch (k) {
    case CorrectionKind::Shift:
      return 2;
    case CorrectionKind::ShiftDrift:
      return 4;
    case CorrectionKind::Affine:
      return 6;
    case CorrectionKind::Radial:
      return 7;
    case CorrectionKind::RadialK2:
      return 8;
  }
  return 6;
}
int correction_minimum_points(CorrectionKind k) {
  return (correction_parameters(k) + 1) / 2;
}
bool is_radial(CorrectionKind k) {
  return k == CorrectionKind::Radial || k == CorrectionKind::RadialK2;
}

std::string RadialSpread::describe() const {
  return std::to_string(points) + " control points: " + std::to_string(inner) +
         " within half the image radius, " + std::to_string(outer) + " beyond it in " +
         std::to_string(outer_quadrants) + " of 4 quadrants (farthest at " +
         format_double(std::round(max_rho * 100) / 100) + " of the radius)";
}

RadialSpread radial_spread(const RfmModel& source, const FitPoints& control) {
  const RadialFrame f = radial_frame(source);
  RadialSpread s;
  s.points = control.size();
  bool quadrant[4] = {false, false, false, false};
  for (const FitPoint& p : control) {
    const double dr = p.row - kRpcToGdalPixelShift - f.row,
                 dc = p.col - kRpcToGdalPixelShift - f.col;
    const double rho = std::hypot(dr, dc) / f.radius;
    s.max_rho = std::max(s.max_rho, rho);
    if (rho < 0.5) {
      ++s.inner;
    } else {
      ++s.outer;
      quadrant[(dr < 0 ? 0 : 2) + (dc < 0 ? 0 : 1)] = true;
    }
  }
  for (bool q : quadrant) s.outer_quadrants += q ? 1 : 0;
  return s;
}

const char* to_string(FoldMethod m) {
  switch (m) {
    case FoldMethod::Offsets:
      return "exact: shift folded into LINE_OFF/SAMP_OFF";
    case FoldMethod::OffsetsAndScales:
      return "exact: folded into the offsets and scales";
    case FoldMethod::CommonDenominator:
      return "exact: numerators recombined over the shared denominator";
    case FoldMethod::Refit:
      return "refitted (separate denominators): order 3 fit over the domain";
  }
  return "?";
}

ImagePoint corrected_ground_to_image(const RfmModel& model, const AffineCorrection& c,
                                     const GroundPoint& g) {
  const ImagePoint q = ground_to_image(model, g);
  double r = 0.0, col = 0.0;
  if (!c.to_image(q.row - kRpcToGdalPixelShift, q.col - kRpcToGdalPixelShift, r, col))
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  return {col + kRpcToGdalPixelShift, r + kRpcToGdalPixelShift};
}

double ground_sample_distance_m(const RfmModel& model) {
  const Normalization& n = model.norm;
  ImageJacobian j;
  ground_to_image(model, GroundPoint{n.lon_off, n.lat_off, n.height_off}, j);
  const MetresPerDegree mpd = metres_per_degree(n.lat_off);
  const double east = mpd.east, north = mpd.north;
  // Pixels per metre, then the area of a pixel on the ground.
  const double det =
      (j.dcol_dlon / east) * (j.drow_dlat / north) - (j.dcol_dlat / north) * (j.drow_dlon / east);
  return 1.0 / std::sqrt(std::fabs(det));
}

FoldedModel fold_affine_correction(const RfmModel& source, const AffineCorrection& a) {
  FoldedModel out;
  double m[2][2], t[2];
  inverse(a, m, t);
  RfmModel s = source;
  s.affine_correction.reset();
  Normalization& n = s.norm;
  const bool no_cross = m[0][1] == 0.0 && m[1][0] == 0.0;
  if (no_cross) {
    // true row = m00 (LINE_OFF + LINE_SCALE p1/p2) + t0: offsets and scales.
    n.line_off = m[0][0] * source.norm.line_off + t[0];
    n.samp_off = m[1][1] * source.norm.samp_off + t[1];
    n.line_scale = m[0][0] * source.norm.line_scale;
    n.samp_scale = m[1][1] * source.norm.samp_scale;
    out.method =
        m[0][0] == 1.0 && m[1][1] == 1.0 ? FoldMethod::Offsets : FoldMethod::OffsetsAndScales;
  } else if (source.line_den == source.samp_den) {
    // true row = m00 r' + m01 c' + t0 with r' = LO + LS Nl/D, c' = SO + SS Ns/D:
    // (row - LO) / LS = [k D + m00 Nl + m01 SS/LS Ns] / D, k the constant part.
    const Normalization& o = source.norm;
    const double kr =
        (m[0][0] * o.line_off + m[0][1] * o.samp_off + t[0] - o.line_off) / o.line_scale;
    const double kc =
        (m[1][0] * o.line_off + m[1][1] * o.samp_off + t[1] - o.samp_off) / o.samp_scale;
    for (int i = 0; i < kTermCount; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double d = source.line_den[k], nl = source.line_num[k], ns = source.samp_num[k];
      s.line_num[k] = kr * d + m[0][0] * nl + m[0][1] * o.samp_scale / o.line_scale * ns;
      s.samp_num[k] = kc * d + m[1][0] * o.line_scale / o.samp_scale * nl + m[1][1] * ns;
    }
    out.method = FoldMethod::CommonDenominator;
  } else {
    s = refit_over_domain(
        source, [&](const GroundPoint& g) { return corrected_ground_to_image(source, a, g); });
    out.method = FoldMethod::Refit;
  }
  finish_fitted_model(s, finish_like(source));
  out.model = s;
  out.max_error_px = max_error(
      s, source, [&](const GroundPoint& g) { return corrected_ground_to_image(source, a, g); });
  return out;
}

FoldedModel refit_image_correction(const RfmModel& corrected) {
  FoldedModel out;
  // Only where the corrected model images the ground into the image (2%
  // margin): beyond it, at the corners of the ground box, a lens polynomial
  // has no meaning and may fold.
  const ImageBox box = corrected.image_domain();
  const double mc = 0.02 * (box.max_col - box.min_col), mr = 0.02 * (box.max_row - box.min_row);
  auto image = [&](const GroundPoint& g) {
    const ImagePoint p = ground_to_corrected_image(corrected, g);
    if (!(p.col >= box.min_col - mc && p.col <= box.max_col + mc && p.row >= box.min_row - mr &&
          p.row <= box.max_row + mr))
      return ImagePoint{NAN, NAN};
    return p;
  };
  out.model = refit_over_domain(corrected, image);
  out.method = FoldMethod::Refit;
  finish_fitted_model(out.model, finish_like(corrected));
  out.max_error_px = max_error(out.model, corrected, image);
  return out;
}

// Why the radial kinds cannot be offered for SOURCE and CONTROL ("" when
// they can); `k2` for radial-k2.
std::string radial_refusal(const RfmModel& source, const FitPoints& control,
                           const RefineOptions& opt, bool k2) {
  if (has_image_correction(source))
    return "the model already has an image correction (" +
           std::string(source.distortion        ? "a lens distortion"
                       : source.correction_grid ? "a correction grid"
                                                : "an affine correction") +
           "); a radial term cannot be composed with it (refine the plain RFM, or use an affine "
           "kind)";
  const std::size_t need = k2 ? opt.radial_k2_min_points : opt.radial_min_points;
  const RadialSpread spread = radial_spread(source, control);
  if (control.size() < need)
    return "needs >= " + std::to_string(need) + " control points, got " +
           std::to_string(control.size());
  if (!spread.well_spread())
    return "the GCPs do not cover the image radius (needs >= 3 within half the radius and >= 3 "
           "beyond it in >= 3 quadrants; " +
           spread.describe() + ")";
  return "";
}

RefineResult refine_rpc(const RfmModel& source, const FitPoints& control, const FitPoints& check,
                        const RefineOptions& opt) {
  RefineResult res;
  require_inside_domain(source, control, opt.domain_tolerance);
  require_inside_domain(source, check, opt.domain_tolerance);
  const RadialFrame frame = radial_frame(source);
  std::vector<Obs> obs;
  for (const FitPoint& p : control) obs.push_back(observe(source, p));
  std::vector<CorrectionKind> kinds{opt.kind};
  if (opt.auto_kind) {
    require_enough_points(CorrectionKind::Shift, control.size());
    kinds = {CorrectionKind::Shift, CorrectionKind::ShiftDrift, CorrectionKind::Affine,
             CorrectionKind::Radial, CorrectionKind::RadialK2};
  } else {
    require_enough_points(opt.kind, control.size());
    const std::string why = undetermined_correction(obs, opt.kind);
    if (!why.empty())
      throw Error(ErrorKind::InvalidContent, ErrorLocation().with_remedy("RefineOptions.kind"),
                  "GCPs: " + why + "; add GCPs off that line, or use the shift correction");
    if (is_radial(opt.kind)) {
      const std::string radial_why =
          radial_refusal(source, control, opt, opt.kind == CorrectionKind::RadialK2);
      if (!radial_why.empty())
        throw Error(ErrorKind::InvalidContent, ErrorLocation().with_remedy("RefineOptions.kind"),
                    std::string("GCPs: the ") + to_string(opt.kind) +
                        " correction is not possible: " + radial_why +
                        "; use the affine correction");
    }
  }
  // Each correction with its own outliers; the leave-one-out score over the
  // points any of them accepts; the simplest within the parsimony margin of
  // the best wins.
  std::vector<std::vector<bool>> masks;
  std::vector<Correction> fits;
  std::vector<bool> offered;
  for (CorrectionKind k : kinds) {
    CorrectionScore sc;
    sc.kind = k;
    Correction a;
    a.frame = frame;
    std::vector<bool> mask(obs.size(), false);
    const std::string undetermined = undetermined_correction(obs, k);
    const std::string refusal =
        opt.auto_kind && is_radial(k)
            ? radial_refusal(source, control, opt, k == CorrectionKind::RadialK2)
            : "";
    const bool can = undetermined.empty() && refusal.empty() &&
                     static_cast<int>(control.size()) >= correction_minimum_points(k);
    if (can) mask = estimate_without_outliers(obs, k, frame, opt, a);
    if (!undetermined.empty())
      sc.error = undetermined;
    else if (!refusal.empty())
      sc.error = "not offered: " + refusal;
    res.scores.push_back(sc);
    masks.push_back(mask);
    fits.push_back(a);
    offered.push_back(can);
  }
  std::vector<bool> scored_points(obs.size(), false);
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (offered[i])
      for (std::size_t j = 0; j < obs.size(); ++j)
        if (!masks[i][j]) scored_points[j] = true;
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    CorrectionScore& sc = res.scores[i];
    if (!offered[i]) {
      if (sc.error.empty()) sc.error = "too few points for a leave-one-out score";
      continue;
    }
    sc.loo_rms_px = leave_one_out_rms(obs, masks[i], scored_points, kinds[i], frame);
    for (bool o : masks[i]) sc.outliers += o ? 1 : 0;
    sc.scored = std::isfinite(sc.loo_rms_px);
    if (!sc.scored) sc.error = "too few points for a leave-one-out score";
  }
  std::size_t pick = 0;
  if (opt.auto_kind) {
    std::size_t best = kinds.size();
    for (std::size_t i = 0; i < kinds.size(); ++i)
      if (res.scores[i].scored &&
          (best == kinds.size() || res.scores[i].loo_rms_px < res.scores[best].loo_rms_px))
        best = i;
    if (best == kinds.size()) best = 0;
    pick = best;
    for (std::size_t i = 0; i < best; ++i)
      if (res.scores[i].scored &&
          res.scores[i].loo_rms_px <= (1.0 + opt.parsimony_margin) * res.scores[best].loo_rms_px) {
        pick = i;
        break;
      }
  }
  res.scores[pick].chosen = true;
  res.kind = kinds[pick];
  const Correction& fit = fits[pick];
  res.correction = fit.a;
  if (fit.radial()) res.distortion = fit.brown_conrady();
  const std::vector<bool>& outlier = masks[pick];
  // A lens the affine cannot follow also looks like many outliers: say why
  // the radial kinds were not tried.
  std::string hint;
  for (const CorrectionScore& sc : res.scores)
    if (sc.kind == CorrectionKind::Radial && !sc.error.empty() && opt.auto_kind)
      hint = "; or the image has a lens distortion: the radial correction was " + sc.error;
  refuse_if_inseparable(obs, outlier, fit, opt, hint);
  for (std::size_t i = 0; i < obs.size(); ++i)
    if (outlier[i]) {
      double dr = 0.0, dc = 0.0;
      after(fit, obs[i], dr, dc);
      res.outliers.push_back({control[i].id, dr, dc, "residual"});
    }
  if (opt.auto_kind)
    res.notes.push_back(std::string("correction chosen by leave-one-out error: ") +
                        to_string(res.kind) + " (the simplest within " +
                        format_double(opt.parsimony_margin * 100) + "% of the best)");
  if (has_image_correction(source))
    res.notes.push_back(
        "the source model's image correction is kept; the new correction is refined on top of "
        "it and composed with its affine correction");
  add_control_residuals(obs, control, outlier, res.kind, fit, res);
  add_check_residuals(source, check, fit, res);
  finish_refinement(source, res);
  return res;
}

std::string format_refine_text(const RefineResult& r) {
  std::ostringstream os;
  char buf[256];
  const AffineCorrection& a = r.correction;
  os << "Correction: " << to_string(r.kind) << " (RFM = u*row + v*col + w, RPC00B pixels)\n";
  std::snprintf(buf, sizeof buf,
                "  row: u1 %.10g  v1 %.10g  w1 %.6f\n  col: u2 %.10g  v2 %.10g  w2 %.6f\n",
                a.row[0], a.row[1], a.row[2], a.col[0], a.col[1], a.col[2]);
  os << buf;
  if (r.distortion) {
    const BrownConradyDistortion& d = *r.distortion;
    std::snprintf(buf, sizeof buf,
                  "  radial: k1 %.8g  k2 %.8g about row %.2f col %.2f, rho = distance / %.2f px "
                  "(applied to the RFM output before the affine)\n",
                  d.k1, d.k2, d.principal_row, d.principal_col, d.scale_col);
    os << buf;
  }
  auto line = [&](const char* name, const ResidualSummary& b, const ResidualSummary& f) {
    if (b.points == 0) return;
    std::snprintf(buf, sizeof buf, "  %-14s %4zu  %10.4f %10.4f  %10.4f %10.4f\n", name, b.points,
                  b.rms_px, b.max_px, f.rms_px, f.max_px);
    os << buf;
  };
  os << "Residuals (px; RMS per axis, max Euclidean):\n"
     << "  points            n  before RMS   before max  after RMS   after max\n";
  line("control", r.control_before, r.control_after);
  line("leave-one-out", r.loo_before, r.loo_after);
  line("check", r.check_before, r.check_after);
  if (r.scores.size() > 1) {
    os << "Corrections (leave-one-out RMS per axis, px; * = chosen):\n";
    for (const CorrectionScore& c : r.scores) {
      std::snprintf(buf, sizeof buf, "%s %-12s ", c.chosen ? "*" : " ", to_string(c.kind));
      os << buf;
      if (c.scored) {
        std::snprintf(buf, sizeof buf, "%10.4f  (%zu outliers)\n", c.loo_rms_px, c.outliers);
        os << buf;
      } else {
        os << "-  " << c.error << "\n";
      }
    }
  }
  if (!r.outliers.empty()) {
    os << "Outliers removed (corrected - measured, px):\n";
    for (const GcpOutlier& o : r.outliers) {
      std::snprintf(buf, sizeof buf, "  %-20s row %9.3f  col %9.3f  |%.3f|\n", o.id.c_str(),
                    o.row_px, o.col_px, o.norm_px());
      os << buf;
    }
  }
  std::snprintf(buf, sizeof buf,
                "Standard RPC: %s; max |standard - corrected| %.3g px over the domain\n",
                to_string(r.standard.method), r.standard.max_error_px);
  os << buf;
  std::snprintf(buf, sizeof buf, "ERR_BIAS %.4g m, ERR_RAND %.4g m (GSD %.4g m, from the %s)\n",
                r.corrected.err_bias, r.corrected.err_rand, r.gsd_m, r.error_source.c_str());
  os << buf;
  for (const std::string& n : r.notes) os << "Note: " << n << "\n";
  return os.str();
}

std::string format_refine_json(const RefineResult& r) {
  using nlohmann::json;
  auto summary = [](const ResidualSummary& s) {
    return json{{"points", s.points},
                {"rms_px", s.rms_px},
                {"max_px", s.max_px},
                {"mean_row_px", s.mean_row_px},
                {"mean_col_px", s.mean_col_px}};
  };
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(); };
  json j;
  j["correction"] = {{"kind", to_string(r.kind)},
                     {"row", {r.correction.row[0], r.correction.row[1], r.correction.row[2]}},
                     {"col", {r.correction.col[0], r.correction.col[1], r.correction.col[2]}}};
  if (r.distortion)
    j["correction"]["radial"] = {{"k1", r.distortion->k1},
                                 {"k2", r.distortion->k2},
                                 {"principal_row", r.distortion->principal_row},
                                 {"principal_col", r.distortion->principal_col},
                                 {"scale", r.distortion->scale_col}};
  j["residuals"] = {
      {"control_before", summary(r.control_before)}, {"control_after", summary(r.control_after)},
      {"loo_before", summary(r.loo_before)},         {"loo_after", summary(r.loo_after)},
      {"check_before", summary(r.check_before)},     {"check_after", summary(r.check_after)}};
  j["points"] = json::array();
  for (const RefinedPoint& p : r.points)
    j["points"].push_back({{"id", p.id},
                           {"check", p.check},
                           {"outlier", p.outlier},
                           {"before", {p.before_row, p.before_col}},
                           {"after", {p.after_row, p.after_col}},
                           {"leave_one_out", {num(p.loo_row), num(p.loo_col)}}});
  j["outliers"] = json::array();
  for (const GcpOutlier& o : r.outliers)
    j["outliers"].push_back({{"id", o.id},
                             {"row_px", o.row_px},
                             {"col_px", o.col_px},
                             {"norm_px", o.norm_px()},
                             {"test", o.test}});
  j["corrections"] = json::array();
  for (const CorrectionScore& c : r.scores)
    j["corrections"].push_back({{"kind", to_string(c.kind)},
                                {"loo_rms_px", c.scored ? json(c.loo_rms_px) : json()},
                                {"outliers", c.outliers},
                                {"chosen", c.chosen},
                                {"note", c.error}});
  j["standard_rpc"] = {{"method", to_string(r.standard.method)},
                       {"max_error_px", r.standard.max_error_px}};
  j["err_bias_m"] = r.corrected.err_bias;
  j["err_rand_m"] = r.corrected.err_rand;
  j["gsd_m"] = r.gsd_m;
  j["error_source"] = r.error_source;
  j["notes"] = r.notes;
  return j.dump(2);
}

}  // namespace rfm
