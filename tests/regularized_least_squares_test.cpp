// The least-squares kernel of the fit against independent solutions: the
// preconditioned Cholesky QR path of tall designs, the Householder path of
// small or rank-deficient ones, and results that do not depend on where the
// arrays lie in memory.
#include "fit/regularized_least_squares.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "fit/least_squares_kernels.hpp"

namespace {

using rfm::Regularization;
using rfm::detail::solve_least_squares;

Eigen::MatrixXd random_matrix(Eigen::Index m, Eigen::Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(m, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < m; ++i) a(i, j) = u(gen);
  return a;
}

// Columns of very different norms mixed by a random rotation-like matrix:
// the column-scaled design keeps a condition number near 10^decades.
Eigen::MatrixXd graded_matrix(Eigen::Index m, Eigen::Index n, double decades, unsigned seed) {
  Eigen::MatrixXd a = random_matrix(m, n, seed);
  for (Eigen::Index j = 0; j < n; ++j)
    a.col(j) *= std::pow(10.0, -decades * static_cast<double>(j) / static_cast<double>(n - 1));
  return a * Eigen::HouseholderQR<Eigen::MatrixXd>(random_matrix(n, n, seed + 1)).householderQ();
}

// Minimum-norm least squares by a two-sided Jacobi SVD of the whole design.
Eigen::VectorXd svd_solution(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(a, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(b);
}

TEST(RegularizedLeastSquares, TallDesignRecoversAnExactSolution) {
  const Eigen::MatrixXd a0 = random_matrix(4000, 12, 1);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(12, -3.0, 5.0);
  const Eigen::VectorXd b = a0 * x;
  Eigen::MatrixXd a = a0;
  const auto s = solve_least_squares(a, b, Regularization::none());
  EXPECT_EQ(s.rank, 12);
  EXPECT_LT((s.x - x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(s.residual_norm2, 1e-20);
}

TEST(RegularizedLeastSquares, TallNoisyDesignMatchesAnSvdSolution) {
  // Condition number ~1e8 after column scaling, as in a cubic RFM fit.
  const Eigen::MatrixXd a0 = graded_matrix(20000, 39, 8.0, 3);
  const Eigen::VectorXd b = a0 * Eigen::VectorXd::Ones(39) + 1e-3 * random_matrix(20000, 1, 5);
  const Eigen::VectorXd expected = svd_solution(a0, b);
  Eigen::MatrixXd a = a0;
  const auto s = solve_least_squares(a, b, Regularization::none());
  EXPECT_EQ(s.rank, 39);
  // Both the same to what the conditioning allows (eps * kappa).
  EXPECT_LT((a0 * (s.x - expected)).norm(), 1e-7 * b.norm());
  const double r2 = (a0 * expected - b).squaredNorm();
  EXPECT_NEAR(s.residual_norm2, r2, 1e-6 * r2);
  // The condition number of the column-scaled design.
  const Eigen::VectorXd norms = a0.colwise().norm().transpose();
  const Eigen::VectorXd sv =
      Eigen::JacobiSVD<Eigen::MatrixXd>(a0 * norms.cwiseInverse().asDiagonal()).singularValues();
  EXPECT_NEAR(s.condition_number, sv[0] / sv[38], 1e-4 * sv[0] / sv[38]);
}

TEST(RegularizedLeastSquares, FixedLambdaMatchesTheAugmentedSystem) {
  const Eigen::MatrixXd a0 = graded_matrix(10000, 20, 6.0, 7);
  const Eigen::VectorXd b = a0 * Eigen::VectorXd::Ones(20) + 1e-2 * random_matrix(10000, 1, 9);
  const double lambda = 1e-4;
  // min ||A x - b||^2 + lambda^2 ||S x||^2, S = diag(column norms): the
  // stacked system [A; lambda S] x = [b; 0].
  const Eigen::VectorXd norms = a0.colwise().norm().transpose();
  Eigen::MatrixXd stacked(10020, 20);
  stacked << a0, lambda * Eigen::MatrixXd(norms.asDiagonal());
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(10020);
  rhs.head(10000) = b;
  const Eigen::VectorXd expected = svd_solution(stacked, rhs);
  Eigen::MatrixXd a = a0;
  const auto s = solve_least_squares(a, b, Regularization::fixed(lambda));
  EXPECT_DOUBLE_EQ(s.lambda, lambda);
  EXPECT_LT((s.x - expected).cwiseProduct(norms).norm(),
            1e-9 * expected.cwiseProduct(norms).norm());
}

TEST(RegularizedLeastSquares, RankDeficientTallDesignGivesTheMinimumNormSolution) {
  Eigen::MatrixXd a0 = random_matrix(5000, 8, 11);
  a0.col(7) = a0.col(2);  // two equal columns: one combination undetermined
  const Eigen::VectorXd b = a0 * Eigen::VectorXd::LinSpaced(8, 1.0, 2.0);
  const Eigen::VectorXd expected = svd_solution(a0, b);
  Eigen::MatrixXd a = a0;
  const auto s = solve_least_squares(a, b, Regularization::none());
  EXPECT_EQ(s.rank, 7);
  EXPECT_LT((s.x - expected).cwiseAbs().maxCoeff(), 1e-9);
}

// The design of a rational fit given by its factors (terms, per-point
// weights) against the same design stored: built row for row alike, both
// routes give the same numbers, for a tall design (block by block, blocks
// crossing from one axis to the other) and a short one (Householder).
TEST(RegularizedLeastSquares, GeneratedRationalDesignMatchesTheStoredOne) {
  for (const long points : {3001L, 300L}) {
    const Eigen::MatrixXd terms = random_matrix(points, 20, 23);
    std::vector<int> num(20), den(19);
    for (int j = 0; j < 20; ++j) num[j] = j;
    for (int j = 0; j < 19; ++j) den[j] = j + 1;
    std::array<Eigen::VectorXd, 2> w, wy, rhs;
    rfm::detail::kernels::RationalDesign d;
    d.points = points;
    d.axes = 2;
    d.terms = terms.data();
    d.num_terms = num.data();
    d.num_count = 20;
    d.den_terms = den.data();
    d.den_count = 19;
    for (int q = 0; q < 2; ++q) {
      w[q] = random_matrix(points, 1, 29 + q).array().abs() + 0.5;
      wy[q] = random_matrix(points, 1, 31 + q);
      rhs[q] = random_matrix(points, 1, 37 + q);
      d.row_weight[q] = w[q].data();
      d.den_weight[q] = wy[q].data();
      d.rhs[q] = rhs[q].data();
    }
    // The stored design, written out from its definition.
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * points, 59);
    Eigen::VectorXd b(2 * points);
    for (int q = 0; q < 2; ++q)
      for (long i = 0; i < points; ++i) {
        for (int j = 0; j < 20; ++j) a(q * points + i, q * 20 + j) = w[q][i] * terms(i, num[j]);
        for (int j = 0; j < 19; ++j) a(q * points + i, 40 + j) = wy[q][i] * terms(i, den[j]);
        b[q * points + i] = rhs[q][i];
      }
    Eigen::MatrixXd built(2 * points, 59);
    Eigen::VectorXd built_b(2 * points);
    rfm::detail::kernels::design_rows(d, 0, 2 * points, built.data(), 2 * points, built_b.data());
    EXPECT_EQ(built, a);
    EXPECT_EQ(built_b, b);
    Eigen::MatrixXd stored = a;
    const auto s1 = solve_least_squares(stored, b, Regularization::automatic());
    const auto s2 = solve_least_squares(d, Regularization::automatic());
    EXPECT_EQ(s1.x, s2.x) << points << " points";
    EXPECT_EQ(s1.lambda, s2.lambda);
    EXPECT_EQ(s1.rank, s2.rank);
    stored = a;
    EXPECT_EQ(rfm::detail::solve_full_rank_least_squares(stored, b),
              rfm::detail::solve_full_rank_least_squares(d));
  }
}

TEST(LeastSquaresKernels, ResultsDoNotDependOnTheAlignmentOfTheArrays) {
  const long m = 3001, n = 13;
  const Eigen::MatrixXd a = random_matrix(m, n, 13);
  const Eigen::VectorXd b = random_matrix(m, 1, 17);
  const Eigen::VectorXd x = random_matrix(n, 1, 19);
  // The same numbers at an address 8 bytes further on.
  std::vector<double> shifted(static_cast<std::size_t>(m * n + m + 1));
  std::copy(a.data(), a.data() + m * n, shifted.begin() + 1);
  std::vector<double> shifted_b(static_cast<std::size_t>(m + 1));
  std::copy(b.data(), b.data() + m, shifted_b.begin() + 1);
  Eigen::VectorXd atr1(n), atr2(n);
  const double r1 = rfm::detail::kernels::residual(a.data(), m, n, b.data(), x.data(), atr1.data());
  const double r2 = rfm::detail::kernels::residual(shifted.data() + 1, m, n, shifted_b.data() + 1,
                                                   x.data(), atr2.data());
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(atr1, atr2);
  // And r, A^T r are right.
  const Eigen::VectorXd r = b - a * x;
  EXPECT_NEAR(r1, r.squaredNorm(), 1e-12 * r.squaredNorm());
  EXPECT_LT((atr1 - a.transpose() * r).cwiseAbs().maxCoeff(), 1e-10);
  std::printf("least-squares kernels: %s\n", rfm::detail::kernels::variant());
}

}  // namespace
