#include "fit/gross_error_screen.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

namespace rfm::detail {
namespace {

// Normalized ground and image coordinates of the points.
struct Design {
  Eigen::MatrixXd lph;       // n x 3
  Eigen::MatrixXd image;     // n x 2 (row, col), normalized
  double image_scale = 1.0;  // px per normalized unit
  bool quadratic_h = false;  // at least three distinct heights
};

void normalize_columns(Eigen::MatrixXd& m, double* common_scale) {
  double widest = 0.0;
  for (Eigen::Index v = 0; v < m.cols(); ++v) {
    const double mid = 0.5 * (m.col(v).maxCoeff() + m.col(v).minCoeff());
    m.col(v).array() -= mid;
    widest = std::max(widest, m.col(v).cwiseAbs().maxCoeff());
    if (!common_scale) {
      const double half = m.col(v).cwiseAbs().maxCoeff();
      m.col(v) /= half > 0.0 ? half : 1.0;
    }
  }
  if (common_scale) {
    *common_scale = widest > 0.0 ? widest : 1.0;
    m /= *common_scale;
  }
}

Design design_of(const FitPoints& pts) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  Design d;
  d.lph.resize(n, 3);
  d.image.resize(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const FitPoint& p = pts[static_cast<std::size_t>(i)];
    d.lph.row(i) << p.lon, p.lat, p.height;
    d.image.row(i) << p.row, p.col;
  }
  normalize_columns(d.lph, nullptr);
  normalize_columns(d.image, &d.image_scale);  // one scale: residuals stay Euclidean
  std::vector<double> h(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) h[i] = std::round(pts[i].height * 10.0);
  std::sort(h.begin(), h.end());
  d.quadratic_h = std::unique(h.begin(), h.end()) - h.begin() >= 3;
  return d;
}

// The screening models: polynomials of order 1 and 2, and the order-1
// rational function with a common denominator (a projective camera, the
// DLT of eq. 8), solved linearized (eq. 10 without weights).
enum class Kind { Poly1, Rational1, Poly2 };

int term_count(Kind k, const Design& d) {
  return k == Kind::Poly2 ? (d.quadratic_h ? 10 : 9) : 4;
}
int unknowns(Kind k, const Design& d) {
  return k == Kind::Rational1 ? 11 : 2 * term_count(k, d);
}
std::size_t minimal_points(Kind k, const Design& d) {
  return static_cast<std::size_t>((unknowns(k, d) + 1) / 2);
}

Eigen::RowVectorXd terms(const Design& d, Eigen::Index i, Kind k) {
  const double l = d.lph(i, 0), p = d.lph(i, 1), h = d.lph(i, 2);
  Eigen::RowVectorXd t(term_count(k, d));
  if (k != Kind::Poly2)
    t << 1, l, p, h;
  else if (d.quadratic_h)
    t << 1, l, p, h, l * p, l * h, p * h, l * l, p * p, h * h;
  else
    t << 1, l, p, h, l * p, l * h, p * h, l * l, p * p;
  return t;
}

struct Model {
  Kind kind = Kind::Poly1;
  Eigen::VectorXd x;  // row terms, col terms, [denominator terms but the constant]
};

// Least squares on the listed points; false when they do not determine it.
bool solve(const Design& d, const std::vector<Eigen::Index>& idx, Kind k, Model& m) {
  const int nt = term_count(k, d), nu = unknowns(k, d);
  const auto rows = static_cast<Eigen::Index>(2 * idx.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, nu);
  Eigen::VectorXd b(rows);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    const Eigen::RowVectorXd t = terms(d, idx[r], k);
    for (int axis = 0; axis < 2; ++axis) {
      const auto e = static_cast<Eigen::Index>(2 * r + static_cast<std::size_t>(axis));
      const double y = d.image(idx[r], axis);
      a.block(e, axis * nt, 1, nt) = t;
      // y (1 + D') = N: the denominator's non-constant terms move left.
      if (k == Kind::Rational1) a.block(e, 2 * nt, 1, nt - 1) = -y * t.tail(nt - 1);
      b(e) = y;
    }
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-9);
  if (qr.rank() < nu) return false;
  m.kind = k;
  m.x = qr.solve(b);
  return m.x.allFinite();
}

// Euclidean residuals in pixels.
std::vector<double> residuals(const Design& d, const Model& m) {
  const int nt = term_count(m.kind, d);
  std::vector<double> r(static_cast<std::size_t>(d.lph.rows()));
  for (Eigen::Index i = 0; i < d.lph.rows(); ++i) {
    const Eigen::RowVectorXd t = terms(d, i, m.kind);
    double den = 1.0;
    if (m.kind == Kind::Rational1) den += t.tail(nt - 1).dot(m.x.segment(2 * nt, nt - 1));
    const double row = t.dot(m.x.segment(0, nt)) / den, col = t.dot(m.x.segment(nt, nt)) / den;
    const double e = std::hypot(row - d.image(i, 0), col - d.image(i, 1)) * d.image_scale;
    r[static_cast<std::size_t>(i)] = std::isfinite(e) ? e : INFINITY;
  }
  return r;
}

double kth(std::vector<double> v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// The Euclidean residual of a point with Gaussian noise sigma per axis has
// the Rayleigh distribution: median sigma * sqrt(2 ln 2), and 99.9% of the
// good points within 3.72 sigma.
constexpr double kRayleighMedian = 1.1774;
constexpr double kKeepFactor = 3.72;

}  // namespace

GrossErrorScreen screen_gross_errors(const FitPoints& pts, double min_threshold_px) {
  GrossErrorScreen out;
  const std::size_t n = pts.size();
  out.outlier.assign(n, false);
  out.residual_px.assign(n, 0.0);
  if (n < 8) return out;
  const Design d = design_of(pts);

  // Least median of squares over minimal sets of the order-1 polynomial and
  // of the projective model: the model that the best-agreeing half (h
  // points) of the data support.
  const std::size_t h = (n + 6 + 1) / 2;
  std::mt19937 rng(20030101u);
  std::uniform_int_distribution<Eigen::Index> pick(0, static_cast<Eigen::Index>(n) - 1);
  double best = INFINITY;
  std::vector<double> best_r;
  for (int trial = 0; trial < 600; ++trial) {
    const Kind k = trial % 2 ? Kind::Rational1 : Kind::Poly1;
    if (n < minimal_points(k, d) + 2) continue;
    std::vector<Eigen::Index> s;
    while (s.size() < minimal_points(k, d)) {
      const Eigen::Index i = pick(rng);
      if (std::find(s.begin(), s.end(), i) == s.end()) s.push_back(i);
    }
    Model m;
    if (!solve(d, s, k, m)) continue;
    std::vector<double> r = residuals(d, m);
    const double med = kth(r, h - 1);
    if (med < best) {
      best = med;
      best_r = std::move(r);
    }
  }
  if (best_r.empty()) return out;

  // The h best points start the growth; then kept = within the threshold of
  // the model (of those the kept points determine with redundancy, the one
  // that fits them best) fitted to the kept points, its noise re-estimated,
  // until the set is stable.
  std::vector<bool> kept(n, false);
  for (std::size_t i = 0; i < n; ++i) kept[i] = best_r[i] <= best;
  std::vector<double> r = best_r;
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::vector<Eigen::Index> idx;
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i]) idx.push_back(static_cast<Eigen::Index>(i));
    double best_noise = INFINITY;
    for (Kind k : {Kind::Poly1, Kind::Rational1, Kind::Poly2}) {
      // Enough redundancy for a median-based noise estimate.
      if (4 * idx.size() < 3 * static_cast<std::size_t>(unknowns(k, d)) + 8) continue;
      Model m;
      if (!solve(d, idx, k, m)) continue;
      const std::vector<double> rk = residuals(d, m);
      std::vector<double> kr;
      for (Eigen::Index i : idx) kr.push_back(rk[static_cast<std::size_t>(i)]);
      const double noise = kth(kr, kr.size() / 2) / kRayleighMedian;
      if (noise < best_noise) {
        best_noise = noise;
        r = rk;
        out.order = k == Kind::Poly2 ? 2 : 1;
      }
    }
    if (!std::isfinite(best_noise)) break;
    const double threshold = std::max(min_threshold_px, kKeepFactor * best_noise);
    std::vector<bool> next(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = r[i] <= threshold;
    out.noise_px = best_noise;
    out.threshold_px = threshold;
    if (next == kept) break;
    kept = next;
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.outlier[i] = !kept[i];
    out.residual_px[i] = r[i];
  }
  return out;
}

}  // namespace rfm::detail
