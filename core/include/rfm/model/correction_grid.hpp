// The residual correction grid of the image-space-corrected RFM (Gong &
// Zhang 2003, section 5.2): a smooth displacement field over image
// coordinates that carries what a cubic RFM cannot follow (attitude jitter of
// pushbroom sensors, lens residuals). Each component is a uniform cubic
// B-spline tensor product,
//   d(row, col) = sum_ij c_ij B((row - row_origin)/row_spacing - i)
//                            B((col - col_origin)/col_spacing - j),
// with coefficients c_ij on a lattice of `rows` x `cols` nodes; beyond the
// lattice the edge coefficients repeat, so the field stays smooth and
// bounded everywhere. One column of nodes (cols = 1) makes the field a
// function of the row only: the row/time grid of a pushbroom sensor.
//
// Units: pixels, RPC00B convention ((0,0) = centre of the first pixel).
#pragma once

#include <vector>

#include "rfm/util/error.hpp"

namespace rfm {

struct CorrectionGrid {
  double row_origin = 0.0, col_origin = 0.0;    ///< position of node (0, 0), pixels
  double row_spacing = 1.0, col_spacing = 1.0;  ///< between nodes, pixels (> 0)
  int rows = 1, cols = 1;                       ///< nodes per axis (>= 1)
  /// rows x cols B-spline coefficients of the row and column displacement,
  /// row-major (node (i, j) at i * cols + j), pixels.
  std::vector<double> d_row, d_col;

  /// The displacement (pixels) at (row, col).
  void displacement(double row, double col, double& drow, double& dcol) const;
  /// The same at lattice position s_row = (row - row_origin) / row_spacing,
  /// s_col likewise (a caller with many points keeps the reciprocals).
  void displacement_at_lattice(double s_row, double s_col, double& drow, double& dcol) const;

  /// A bound on the sum of the absolute partial derivatives of either
  /// component: below 1 the inverse of q -> q + d(q) is a contraction.
  double slope_bound() const;

  /// Throws rfm::Error (invalid content at `where`, key "correction_grid...")
  /// unless the lattice is well formed, every value finite and the slope
  /// bound below 0.5 (the inverse then converges).
  void validate(const ErrorLocation& where) const;

  /// The four coefficient indices (clamped to [0, n)) and uniform cubic
  /// B-spline weights at lattice position s along an axis of n nodes.
  static void axis_weights(double s, int n, int index[4], double weight[4]);
};

}  // namespace rfm
