#include "rfm/model/correction_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace rfm {

void CorrectionGrid::axis_weights(double s, int n, int index[4], double weight[4]) {
  // Far outside the lattice every index clamps to the edge: bound s first so
  // that floor() stays an int.
  s = std::clamp(s, -4.0, static_cast<double>(n) + 4.0);
  const double f = std::floor(s);
  const double u = s - f, u2 = u * u, u3 = u2 * u;
  const int i = static_cast<int>(f);
  weight[0] = (1.0 - u) * (1.0 - u) * (1.0 - u) / 6.0;
  weight[1] = (3.0 * u3 - 6.0 * u2 + 4.0) / 6.0;
  weight[2] = (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) / 6.0;
  weight[3] = u3 / 6.0;
  for (int k = 0; k < 4; ++k) index[k] = std::clamp(i - 1 + k, 0, n - 1);
}

void CorrectionGrid::displacement(double row, double col, double& drow, double& dcol) const {
  int ri[4], ci[4];
  double rw[4], cw[4];
  axis_weights((row - row_origin) / row_spacing, rows, ri, rw);
  axis_weights((col - col_origin) / col_spacing, cols, ci, cw);
  if (cols == 1) {  // a function of the row only
    drow =
        rw[0] * d_row[ri[0]] + rw[1] * d_row[ri[1]] + rw[2] * d_row[ri[2]] + rw[3] * d_row[ri[3]];
    dcol =
        rw[0] * d_col[ri[0]] + rw[1] * d_col[ri[1]] + rw[2] * d_col[ri[2]] + rw[3] * d_col[ri[3]];
    return;
  }
  double a = 0.0, b = 0.0;
  for (int k = 0; k < 4; ++k) {
    const std::size_t base = static_cast<std::size_t>(ri[k]) * static_cast<std::size_t>(cols);
    double ra = 0.0, rb = 0.0;
    for (int l = 0; l < 4; ++l) {
      ra += cw[l] * d_row[base + static_cast<std::size_t>(ci[l])];
      rb += cw[l] * d_col[base + static_cast<std::size_t>(ci[l])];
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
