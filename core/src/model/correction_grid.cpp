#include "rfm/model/correction_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rfm {

namespace {

// floor() of a bounded value without the library call.
inline int floor_int(double s) {
  const int i = static_cast<int>(s);
  return s < i ? i - 1 : i;
}

// The lattice position's cell and the four uniform cubic B-spline weights.
inline int cell_weights(double s, int n, double weight[4]) {
  // Far outside the lattice every index clamps to the edge: bound s first so
  // that the cell stays an int.
  s = std::clamp(s, -4.0, static_cast<double>(n) + 4.0);
  const int i = floor_int(s);
  const double u = s - i, u2 = u * u, u3 = u2 * u, v = 1.0 - u;
  constexpr double kSixth = 1.0 / 6.0;
  weight[0] = v * v * v * kSixth;
  weight[1] = (3.0 * u3 - 6.0 * u2 + 4.0) * kSixth;
  weight[2] = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) * kSixth;
  weight[3] = u3 * kSixth;
  return i;
}

}  // namespace

void CorrectionGrid::axis_weights(double s, int n, int index[4], double weight[4]) {
  const int i = cell_weights(s, n, weight);
  for (int k = 0; k < 4; ++k) index[k] = std::clamp(i - 1 + k, 0, n - 1);
}

void CorrectionGrid::displacement(double row, double col, double& drow, double& dcol) const {
  displacement_at_lattice((row - row_origin) / row_spacing, (col - col_origin) / col_spacing, drow,
                          dcol);
}

void CorrectionGrid::displacement_at_lattice(double s_row, double s_col, double& drow,
                                             double& dcol) const {
  double rw[4], cw[4];
  const int i = cell_weights(s_row, rows, rw);
  const int j = cell_weights(s_col, cols, cw);
  const double* pr = d_row.data();
  const double* pc = d_col.data();
  if (i >= 1 && i + 2 < rows && j >= 1 && j + 2 < cols) {
    // Inside the lattice: 4 x 4 coefficients from (i - 1, j - 1), no clamping.
    const std::size_t stride = static_cast<std::size_t>(cols);
    std::size_t at = static_cast<std::size_t>(i - 1) * stride + static_cast<std::size_t>(j - 1);
    double a = 0.0, b = 0.0;
    for (int k = 0; k < 4; ++k, at += stride) {
      const double ra =
          cw[0] * pr[at] + cw[1] * pr[at + 1] + cw[2] * pr[at + 2] + cw[3] * pr[at + 3];
      const double rb =
          cw[0] * pc[at] + cw[1] * pc[at + 1] + cw[2] * pc[at + 2] + cw[3] * pc[at + 3];
      a += rw[k] * ra;
      b += rw[k] * rb;
    }
    drow = a;
    dcol = b;
    return;
  }
  int ri[4], ci[4];
  for (int k = 0; k < 4; ++k) {
    ri[k] = std::clamp(i - 1 + k, 0, rows - 1);
    ci[k] = std::clamp(j - 1 + k, 0, cols - 1);
  }
  if (cols == 1) {  // a function of the row only
    drow = rw[0] * pr[ri[0]] + rw[1] * pr[ri[1]] + rw[2] * pr[ri[2]] + rw[3] * pr[ri[3]];
    dcol = rw[0] * pc[ri[0]] + rw[1] * pc[ri[1]] + rw[2] * pc[ri[2]] + rw[3] * pc[ri[3]];
    return;
  }
  double a = 0.0, b = 0.0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t base = static_cast<std::size_t>(ri[k]) * static_cast<std::size_t>(cols);
    double ra = 0.0, rb = 0.0;
    for (int l = 0; l < 4; ++l) {
      ra += cw[l] * pr[base + static_cast<std::size_t>(ci[l])];
      rb += cw[l] * pc[base + static_cast<std::size_t>(ci[l])];
    }
    a += rw[k] * ra;
    b += rw[k] * rb;
  }
  drow = a;
  dcol = b;
}

double CorrectionGrid::slope_bound() const {
  // The derivative of a cubic B-spline is a quadratic one of the coefficient
  // differences over the spacing: its largest difference bounds it.
  auto bound = [&](const std::vector<double>& c) {
    double along_row = 0.0, along_col = 0.0;
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        const double v = c[static_cast<std::size_t>(i * cols + j)];
        if (i + 1 < rows)
          along_row =
              std::max(along_row, std::fabs(c[static_cast<std::size_t>((i + 1) * cols + j)] - v));
        if (j + 1 < cols)
          along_col =
              std::max(along_col, std::fabs(c[static_cast<std::size_t>(i * cols + j + 1)] - v));
      }
    return along_row / row_spacing + along_col / col_spacing;
  };
  return std::max(bound(d_row), bound(d_col));
}

void CorrectionGrid::validate(const ErrorLocation& where) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw Error(ErrorKind::InvalidContent, where.with_key("correction_grid." + key), what);
  };
  const std::pair<const char*, double> values[] = {{"row_origin", row_origin},
                                                   {"col_origin", col_origin},
                                                   {"row_spacing", row_spacing},
                                                   {"col_spacing", col_spacing}};
  for (const auto& [key, v] : values)
    if (!std::isfinite(v)) fail(key, "expected a finite number");
  if (!(row_spacing > 0.0)) fail("row_spacing", "the node spacing must be positive (pixels)");
  if (!(col_spacing > 0.0)) fail("col_spacing", "the node spacing must be positive (pixels)");
  constexpr int kMaxNodes = 1 << 22;
  if (rows < 1 || rows > kMaxNodes) fail("rows", "expected 1 to 4194304 nodes");
  if (cols < 1 || cols > kMaxNodes) fail("cols", "expected 1 to 4194304 nodes");
  const double count = static_cast<double>(rows) * static_cast<double>(cols);
  if (count > kMaxNodes) fail("rows", "rows x cols exceeds 4194304 nodes");
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  for (const auto& [key, c] : {std::pair{"d_row", &d_row}, std::pair{"d_col", &d_col}}) {
    if (c->size() != n)
      fail(key, "expected rows x cols = " + std::to_string(n) + " coefficients, found " +
                    std::to_string(c->size()));
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite((*c)[i]))
        fail(std::string(key) + "[" + std::to_string(i) + "]", "expected a finite number");
  }
  const double slope = slope_bound();
  if (!(slope < 0.5))
    fail("d_row", "the displacement varies too fast (slope bound " + std::to_string(slope) +
                      ", expected below 0.5): its inverse would not be unique");
}

}  // namespace rfm
