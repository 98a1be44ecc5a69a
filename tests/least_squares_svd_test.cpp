// The SVD of the fit's triangular factor (Golub-Kahan bidiagonalization and
// implicit-shift QR, U^T c instead of U) against Eigen's BDCSVD and JacobiSVD
// on random, graded, rank-deficient and real RFM designs. Both are backward
// stable, so singular values agree to a few eps times the largest one, and
// the solutions V diag(1/s) U^T c to eps times the condition number.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "fit/least_squares_kernels.hpp"
#include "rfm/model/polynomial_terms.hpp"

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd random_matrix(Eigen::Index m, Eigen::Index n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(m, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < m; ++i) a(i, j) = u(gen);
  return a;
}

// The column-scaled R factor of a, as the fit factorizes its designs.
Eigen::MatrixXd scaled_r(Eigen::MatrixXd a) {
  for (Eigen::Index j = 0; j < a.cols(); ++j) a.col(j) /= a.col(j).norm();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  return qr.matrixQR().topRows(a.cols()).triangularView<Eigen::Upper>();
}

// The design of the first reweighting step of a cubic RFM fit with separate
// denominators (20 numerator and 19 denominator columns) on a grid x grid x
// layers cube of normalized points, imaged by a rational function with a
// strong denominator, as terrain-independent points of a pushbroom are.
Eigen::MatrixXd rfm_design(int grid, int layers) {
  std::vector<rfm::Terms> rows;
  std::vector<double> target;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < grid; ++i)
      for (int j = 0; j < grid; ++j) {
        const double l = -1.0 + 2.0 * j / (grid - 1), p = -1.0 + 2.0 * i / (grid - 1);
        const double h = -1.0 + 2.0 * k / (layers - 1);
        rows.push_back(rfm::rpc00b_terms(l, p, h));
        target.push_back((0.9 * l + 0.1 * p - 0.05 * h + 0.01 * l * h) /
                         (1.0 + 0.02 * l - 0.03 * h + 0.004 * p * h));
      }
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), 39);
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (int t = 0; t < 20; ++t) a(r, t) = rows[r][t];
    for (int t = 1; t < 20; ++t) a(r, 19 + t) = -target[r] * rows[r][t];
  }
  return a;
}

struct Svd {
  Eigen::VectorXd s, utc;
  Eigen::MatrixXd v;
};

Svd kernel_svd(const Eigen::MatrixXd& r, const Eigen::VectorXd& c) {
  const long n = r.cols();
  Svd out{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::MatrixXd(n, n)};
  rfm::detail::kernels::svd(r.data(), n, c.data(), out.s.data(), out.utc.data(), out.v.data());
  return out;
}

// Checks the kernel's SVD of r against BDCSVD; returns the condition number.
double expect_matches_bdcsvd(const Eigen::MatrixXd& r, unsigned seed) {
  const Eigen::Index n = r.cols();
  const Eigen::VectorXd c = random_matrix(n, 1, seed);
  const Svd k = kernel_svd(r, c);
  const Eigen::BDCSVD<Eigen::MatrixXd> ref(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& s = ref.singularValues();
  const double smax = s[0];
  const double dn = static_cast<double>(n);
  // Singular values: decreasing, nonnegative and within 20 n eps smax.
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_GE(k.s[i], 0.0);
    if (i > 0) {
      EXPECT_LE(k.s[i], k.s[i - 1]);
    }
    EXPECT_LE(std::fabs(k.s[i] - s[i]), 20.0 * dn * kEps * smax) << "singular value " << i;
  }
  // V orthogonal, and U^T c as long as c (U orthogonal).
  const Eigen::MatrixXd vtv = k.v.transpose() * k.v;
  EXPECT_LE((vtv - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 100.0 * dn * kEps);
  EXPECT_NEAR(k.utc.norm(), c.norm(), 100.0 * dn * kEps * c.norm());
  // U^T c against BDCSVD's, where the singular values are separated (the
  // signs of singular vectors are arbitrary: compare |beta_i| and the
  // solution, which does not depend on them).
  const Eigen::VectorXd beta = ref.matrixU().adjoint() * c;
  const double tol = smax * dn * kEps;
  int full = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (s[i] > tol) ++full;
  if (full == n) {
    const Eigen::VectorXd x = k.v * k.utc.cwiseQuotient(k.s);
    const Eigen::VectorXd x_ref = ref.matrixV() * beta.cwiseQuotient(s);
    const double cond = smax / s[n - 1];
    EXPECT_LE((x - x_ref).norm(), 50.0 * dn * kEps * cond * x_ref.norm());
    // And both solve r x = c to that accuracy.
    EXPECT_LE((r * x - c).norm(), 50.0 * dn * kEps * smax * x.norm());
  }
  return smax / s[n - 1];
}

TEST(LeastSquaresSvd, MatchesBdcsvdOnRandomTriangularFactors) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Eigen::MatrixXd r = scaled_r(random_matrix(200, 39, seed));
    const double cond = expect_matches_bdcsvd(r, seed + 100);
    EXPECT_LT(cond, 1e3);
  }
}

TEST(LeastSquaresSvd, MatchesBdcsvdOnGradedFactors) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    Eigen::MatrixXd a = random_matrix(400, 39, seed);
    for (Eigen::Index j = 0; j < 39; ++j)
      a.col(j) *= std::pow(10.0, -10.0 * static_cast<double>(j) / 38.0);
    const Eigen::MatrixXd mix =
        Eigen::HouseholderQR<Eigen::MatrixXd>(random_matrix(39, 39, seed + 50)).householderQ();
    const double cond = expect_matches_bdcsvd(scaled_r(a * mix), seed + 200);
    EXPECT_GT(cond, 1e8);
  }
}

TEST(LeastSquaresSvd, MatchesBdcsvdOnRfmDesigns) {
  // The 500-point fit of the benchmark (10 x 10 x 5) and a denser one.
  const double c1 = expect_matches_bdcsvd(scaled_r(rfm_design(10, 5)), 7);
  const double c2 = expect_matches_bdcsvd(scaled_r(rfm_design(20, 6)), 8);
  EXPECT_GT(c1, 1e2);
  EXPECT_GT(c2, 1e2);
  // Singular values to high relative accuracy where the factor is well
  // conditioned: two-sided Jacobi as the reference.
  const Eigen::MatrixXd r = scaled_r(rfm_design(10, 5));
  const Svd k = kernel_svd(r, Eigen::VectorXd::Ones(39));
  const Eigen::JacobiSVD<Eigen::MatrixXd> jac(r);
  const double cond = jac.singularValues()[0] / jac.singularValues()[38];
  for (Eigen::Index i = 0; i < 39; ++i)
    EXPECT_LE(std::fabs(k.s[i] - jac.singularValues()[i]),
              40.0 * 39.0 * kEps * cond * jac.singularValues()[i]);
}

TEST(LeastSquaresSvd, RankDeficientFactorKeepsItsZeroSingularValues) {
  Eigen::MatrixXd a = random_matrix(300, 39, 9);
  a.col(5) = a.col(3) - 0.5 * a.col(7);  // rank 38
  a.col(30) = a.col(31);                 // rank 37
  const Eigen::MatrixXd r = scaled_r(a);
  expect_matches_bdcsvd(r, 300);
  const Svd k = kernel_svd(r, Eigen::VectorXd::Ones(39));
  EXPECT_GT(k.s[36], 1e-3);
  EXPECT_LT(k.s[37], 100.0 * 39.0 * kEps * k.s[0]);
  EXPECT_LT(k.s[38], 100.0 * 39.0 * kEps * k.s[0]);
}

TEST(LeastSquaresSvd, DiagonalAndTinyFactors) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(4, 4);
  d.diagonal() << 0.5, -3.0, 0.0, 2.0;
  const Svd k = kernel_svd(d, Eigen::Vector4d(1.0, 2.0, 3.0, 4.0));
  EXPECT_DOUBLE_EQ(k.s[0], 3.0);
  EXPECT_DOUBLE_EQ(k.s[1], 2.0);
  EXPECT_DOUBLE_EQ(k.s[2], 0.5);
  EXPECT_EQ(k.s[3], 0.0);
  const Eigen::MatrixXd one = Eigen::MatrixXd::Constant(1, 1, -2.0);
  const Svd k1 = kernel_svd(one, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_EQ(k1.s[0], 2.0);
  EXPECT_DOUBLE_EQ(std::fabs(k1.utc[0]), 3.0);
  EXPECT_DOUBLE_EQ(k1.v(0, 0) * k1.utc[0] / k1.s[0], -1.5);  // the solution of -2 x = 3
}

}  // namespace
