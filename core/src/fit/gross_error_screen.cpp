#include "fit/gross_error_screen.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

namespace rfm::detail {
namespace {

// Normalized ground coordinates and the image positions of the points.
struct Design {
  Eigen::MatrixXd lph;       // n x 3
  Eigen::MatrixXd image;     // n x 2 (row, col)
  bool quadratic_h = false;  // at least three distinct heights
};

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
  for (int v = 0; v < 3; ++v) {
    const double mid = 0.5 * (d.lph.col(v).maxCoeff() + d.lph.col(v).minCoeff());
    const double half = 0.5 * (d.lph.col(v).maxCoeff() - d.lph.col(v).minCoeff());
    d.lph.col(v) = (d.lph.col(v).array() - mid) / (half > 0.0 ? half : 1.0);
  }
  std::vector<double> h(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) h[i] = std::round(pts[i].height * 10.0);
  std::sort(h.begin(), h.end());
  d.quadratic_h = std::unique(h.begin(), h.end()) - h.begin() >= 3;
  return d;
}

int term_count(int order, const Design& d) {
  return order == 1 ? 4 : d.quadratic_h ? 10 : 9;
}

// The polynomial terms of point i.
Eigen::RowVectorXd terms(const Design& d, Eigen::Index i, int order) {
  const double l = d.lph(i, 0), p = d.lph(i, 1), h = d.lph(i, 2);
  Eigen::RowVectorXd t(term_count(order, d));
  if (order == 1) {
    t << 1, l, p, h;
  } else if (d.quadratic_h) {
    t << 1, l, p, h, l * p, l * h, p * h, l * l, p * p, h * h;
  } else {
    t << 1, l, p, h, l * p, l * h, p * h, l * l, p * p;
  }
  return t;
}

// Least squares on the listed points; false when they do not determine it.
bool solve(const Design& d, const std::vector<Eigen::Index>& idx, int order,
           Eigen::MatrixXd& coef) {
  const int k = term_count(order, d);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(idx.size()), k);
  Eigen::MatrixXd b(static_cast<Eigen::Index>(idx.size()), 2);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    a.row(static_cast<Eigen::Index>(r)) = terms(d, idx[r], order);
    b.row(static_cast<Eigen::Index>(r)) = d.image.row(idx[r]);
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  qr.setThreshold(1e-9);
  if (qr.rank() < k) return false;
  coef = qr.solve(b);
  return coef.allFinite();
}

std::vector<double> residuals(const Design& d, const Eigen::MatrixXd& coef, int order) {
  std::vector<double> r(static_cast<std::size_t>(d.lph.rows()));
  for (Eigen::Index i = 0; i < d.lph.rows(); ++i) {
    const Eigen::RowVector2d e = terms(d, i, order) * coef - d.image.row(i);
    r[static_cast<std::size_t>(i)] = e.norm();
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

  // Least median of squares over minimal order-1 sets: the model that the
  // best-agreeing half (h points) of the data support.
  const std::size_t h = (n + 4 + 1) / 2;
  std::mt19937 rng(20030101u);
  std::uniform_int_distribution<Eigen::Index> pick(0, static_cast<Eigen::Index>(n) - 1);
  double best = INFINITY;
  std::vector<double> best_r;
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<Eigen::Index> s;
    while (s.size() < 4) {
      const Eigen::Index i = pick(rng);
      if (std::find(s.begin(), s.end(), i) == s.end()) s.push_back(i);
    }
    Eigen::MatrixXd coef;
    if (!solve(d, s, 1, coef)) continue;
    std::vector<double> r = residuals(d, coef, 1);
    const double m = kth(r, h - 1);
    if (m < best) {
      best = m;
      best_r = std::move(r);
    }
  }
  if (best_r.empty()) return out;

  // The h best points start the growth; then kept = within the threshold of
  // the polynomial fitted to the kept points, its noise re-estimated, until
  // the set is stable. Order 2 once enough points are kept for it.
  std::vector<bool> kept(n, false);
  const double start = kth(best_r, h - 1);
  for (std::size_t i = 0; i < n; ++i) kept[i] = best_r[i] <= start;
  std::vector<double> r = best_r;
  for (int iteration = 0; iteration < 20; ++iteration) {
    std::vector<Eigen::Index> idx;
    for (std::size_t i = 0; i < n; ++i)
      if (kept[i]) idx.push_back(static_cast<Eigen::Index>(i));
    const int order = static_cast<int>(idx.size()) >= 2 * term_count(2, d) + 2 ? 2 : 1;
    Eigen::MatrixXd coef;
    if (!solve(d, idx, order, coef)) break;
    r = residuals(d, coef, order);
    std::vector<double> kr;
    for (Eigen::Index i : idx) kr.push_back(r[static_cast<std::size_t>(i)]);
    const double noise = kth(kr, kr.size() / 2) / kRayleighMedian;
    const double threshold = std::max(min_threshold_px, kKeepFactor * noise);
    std::vector<bool> next(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = r[i] <= threshold;
    out.noise_px = noise;
    out.threshold_px = threshold;
    out.order = order;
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
