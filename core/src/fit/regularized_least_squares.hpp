// Weighted linear least squares with optional Tikhonov regularization, the
// numerical kernel of the RFM fit (internal: Eigen types stay out of the
// public headers).
//
// The design is column-scaled (every column to unit Euclidean norm) before it
// is factorized, so that the condition number and the regularization
// parameter lambda refer to a design whose columns are comparable whatever the
// normalization of the data. A well-conditioned design (condition number up
// to 1e6) is solved by corrected semi-normal equations: one pass forms A^T A
// (whose eigenvalues are the squared singular values), and refinement steps
// against the true residual b - A x bring the solution to the accuracy of a
// QR factorization. Otherwise, and for rank-deficient designs, a Householder
// QR of the tall design is followed by an SVD of its small triangular factor.
#pragma once

#include <Eigen/Dense>

#include "fit/least_squares_kernels.hpp"
#include "rfm/fit/rfm_fit.hpp"

namespace rfm::detail {

struct LeastSquaresSolution {
  Eigen::VectorXd x;              ///< unknowns, in the original (unscaled) columns
  double lambda = 0.0;            ///< lambda used, relative to unit-norm columns
  double condition_number = 0.0;  ///< sigma_max / sigma_min of the column-scaled design
  int rank = 0;                   ///< numerical rank (singular values above round-off)
  double residual_norm2 = 0.0;    ///< ||A x - b||^2 (the regularization term excluded)
};

/// Minimizes ||A x - b||^2 + lambda^2 ||S x||^2 with S = diag(column norms of
/// A), i.e. Tikhonov regularization of the column-scaled unknowns. lambda is
/// 0 for Regularization::none() (singular values at round-off level are then
/// truncated: the minimum-norm solution), chosen by generalized
/// cross-validation for auto(), or the given value. Requires rows >= cols.
/// `a` is overwritten (column-scaled and factorized in place).
LeastSquaresSolution solve_least_squares(Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                         const Regularization& regularization);

/// The unregularized solution R^-1 Q^T b of a design known to have full rank
/// (as the previous solve of a nearly identical design found it): the same
/// factorization as solve_least_squares without the SVD of R. `a` is
/// overwritten.
Eigen::VectorXd solve_full_rank_least_squares(Eigen::MatrixXd& a, const Eigen::VectorXd& b);

/// The same two for the design of a rational fit described by its factors:
/// tall designs are factorized block by block without being stored, the
/// others are stored and factorized as above (same results).
LeastSquaresSolution solve_least_squares(const kernels::RationalDesign& design,
                                         const Regularization& regularization);
Eigen::VectorXd solve_full_rank_least_squares(const kernels::RationalDesign& design);

}  // namespace rfm::detail
