#include "rfm/model/brown_conrady_distortion.hpp"

#include <cmath>
#include <string>

#include "rfm/model/image_correction.hpp"

namespace rfm {

namespace {

// The distortion in normalized coordinates and its Jacobian.
struct Normalized {
  double xd, yd, jxx, jxy, jyx, jyy;
};

Normalized evaluate(const BrownConradyDistortion& d, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);  // d radial / d r^2
  Normalized n;
  n.xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  n.yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  n.jxx = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
  n.jxy = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  n.jyx = n.jxy;
  n.jyy = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  return n;
}

// Whether the radial part r (1 + k1 r^2 + k2 r^4 + k3 r^6) still grows at
// every radius up to r^2 = u: its derivative g(u) = 1 + 3 k1 u + 5 k2 u^2 +
// 7 k3 u^3 (g(0) = 1) stays positive on [0, u] when it is positive at u and
// at the extrema of g inside (roots of g' = 3 k1 + 10 k2 u + 21 k3 u^2).
bool radial_unfolded(const BrownConradyDistortion& d, double u) {
  auto g = [&](double v) { return 1.0 + v * (3.0 * d.k1 + v * (5.0 * d.k2 + v * 7.0 * d.k3)); };
  if (!(g(u) > 0.0)) return false;
  const double a = 21.0 * d.k3, b = 10.0 * d.k2, c = 3.0 * d.k1;
  if (a == 0.0) {
    if (b != 0.0) {
      const double v = -c / b;
      if (v > 0.0 && v < u && !(g(v) > 0.0)) return false;
    }
    return true;
  }
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return true;
  const double s = std::sqrt(disc);
  for (double v : {(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)})
    if (v > 0.0 && v < u && !(g(v) > 0.0)) return false;
  return true;
}

}  // namespace

void BrownConradyDistortion::distort(double row, double col, double& drow, double& dcol) const {
  const double x = (col - principal_col) / scale_col, y = (row - principal_row) / scale_row;
  const Normalized n = evaluate(*this, x, y);
  dcol = principal_col + scale_col * n.xd;
  drow = principal_row + scale_row * n.yd;
}

double BrownConradyDistortion::fold_radius2() const {
  // radial_unfolded(u) holds exactly for u below the first positive root of
  // its derivative: bracket it, then bisect to the last double.
  double hi = 1.0;
  while (radial_unfolded(*this, hi)) {
    hi *= 2.0;
    if (hi > 1e300) return INFINITY;
  }
  double lo = 0.0;
  for (int i = 0; i < 2000 && lo < hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (radial_unfolded(*this, mid) ? lo : hi) = mid;
  }
  return hi;
}

bool distortion_unfolded(const BrownConradyDistortion& d, double row, double col) {
  double drow = 0.0, dcol = 0.0;
  return distort_unfolded(d, row, col, drow, dcol);
}

bool distort_unfolded(const BrownConradyDistortion& d, double row, double col, double& drow,
                      double& dcol) {
  const double x = (col - d.principal_col) / d.scale_col, y = (row - d.principal_row) / d.scale_row;
  const Normalized n = evaluate(d, x, y);
  dcol = d.principal_col + d.scale_col * n.xd;
  drow = d.principal_row + d.scale_row * n.yd;
  return n.jxx * n.jyy - n.jxy * n.jyx > 0.0 && radial_unfolded(d, x * x + y * y);
}

bool BrownConradyDistortion::undistort(double drow, double dcol, double& row, double& col) const {
  const double xd = (dcol - principal_col) / scale_col, yd = (drow - principal_row) / scale_row;
  double x = xd, y = yd;
  for (int i = 0; i < 50; ++i) {
    const Normalized n = evaluate(*this, x, y);
    const double fx = n.xd - xd, fy = n.yd - yd;
    // Converged when the distorted point is reproduced to 1e-10 px.
    if (std::fabs(fx) * scale_col <= 1e-10 && std::fabs(fy) * scale_row <= 1e-10) {
      col = principal_col + scale_col * x;
      row = principal_row + scale_row * y;
      // A solution beyond the fold is not the camera's.
      return radial_unfolded(*this, x * x + y * y);
    }
    const double det = n.jxx * n.jyy - n.jxy * n.jyx;
    if (!(det > 0.0)) return false;  // folded over: no unique inverse here
    x -= (n.jyy * fx - n.jxy * fy) / det;
    y -= (n.jxx * fy - n.jyx * fx) / det;
    if (!std::isfinite(x) || !std::isfinite(y)) return false;
  }
  return false;
}

void BrownConradyDistortion::validate(const ErrorLocation& where) const {
  const std::pair<const char*, double> values[] = {{"principal_col", principal_col},
                                                   {"principal_row", principal_row},
                                                   {"scale_col", scale_col},
                                                   {"scale_row", scale_row},
                                                   {"k1", k1},
                                                   {"k2", k2},
                                                   {"k3", k3},
                                                   {"p1", p1},
                                                   {"p2", p2}};
  for (const auto& [key, v] : values)
    if (!std::isfinite(v))
      throw Error(ErrorKind::InvalidContent, where.with_key(std::string("distortion.") + key),
                  "expected a finite number");
  for (const auto& [key, v] : {values[2], values[3]})
    if (!(v > 0.0))
      throw Error(
          ErrorKind::InvalidContent, where.with_key(std::string("distortion.") + key),
          "the normalization scale must be positive (pixels per unit), found " + std::to_string(v));
}

}  // namespace rfm
