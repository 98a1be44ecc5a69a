#include "fit/regularized_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "fit/least_squares_kernels.hpp"
#include "rfm/util/error.hpp"

namespace rfm::detail {

namespace {

// Everything the choice of lambda needs from the factorization A = Q U S V^T:
// singular values s, the projections beta = U^T Q^T b and the part of b
// outside the range of A.
struct Spectrum {
  Eigen::VectorXd s, beta;
  double outside2 = 0.0;
  double rows = 0.0;
};

// Residual ||A x_lambda - b||^2 for Tikhonov filter factors s^2/(s^2+l^2).
double residual2(const Spectrum& sp, double lambda, double tol) {
  double r = sp.outside2;
  const double l2 = lambda * lambda;
  for (Eigen::Index i = 0; i < sp.s.size(); ++i) {
    const double s2 = sp.s[i] * sp.s[i];
    const double g = sp.s[i] > tol ? l2 / (s2 + l2) : 1.0;  // 1 - filter factor
    r += g * g * sp.beta[i] * sp.beta[i];
  }
  return r;
}

// Generalized cross-validation (Golub, Heath & Wahba 1979):
// G(lambda) = ||r||^2 / (m - trace(H))^2, H the influence matrix.
double gcv(const Spectrum& sp, double lambda, double tol) {
  double trace = 0.0;
  const double l2 = lambda * lambda;
  for (Eigen::Index i = 0; i < sp.s.size(); ++i) {
    const double s2 = sp.s[i] * sp.s[i];
    if (sp.s[i] > tol) trace += s2 / (s2 + l2);
  }
  const double dof = sp.rows - trace;
  if (dof <= 0.0) return std::numeric_limits<double>::infinity();
  return residual2(sp, lambda, tol) / (dof * dof);
}

double choose_lambda_gcv(const Spectrum& sp, double tol) {
  const double smax = sp.s.size() ? sp.s[0] : 1.0;
  // A log grid from round-off level to the largest singular value, then a
  // golden-section search in the best bracket.
  const double lo = std::log10(smax) - 15.0, hi = std::log10(smax);
  constexpr int kSteps = 151;
  int best = 0;
  double best_g = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSteps; ++k) {
    const double e = lo + (hi - lo) * k / (kSteps - 1);
    const double g = gcv(sp, std::pow(10.0, e), tol);
    if (g < best_g) {
      best_g = g;
      best = k;
    }
  }
  const double step = (hi - lo) / (kSteps - 1);
  double a = lo + step * std::max(0, best - 1), b = lo + step * std::min(kSteps - 1, best + 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a);
  double gc = gcv(sp, std::pow(10.0, c), tol), gd = gcv(sp, std::pow(10.0, d), tol);
  for (int it = 0; it < 40; ++it) {
    if (gc < gd) {
      b = d;
      d = c;
      gd = gc;
      c = b - phi * (b - a);
      gc = gcv(sp, std::pow(10.0, c), tol);
    } else {
      a = c;
      c = d;
      gc = gd;
      d = a + phi * (b - a);
      gd = gcv(sp, std::pow(10.0, d), tol);
    }
  }
  const double e = 0.5 * (a + b);
  // The smallest lambda of the grid means "no regularization needed".
  return best == 0 ? 0.0 : std::pow(10.0, e);
}

}  // namespace

namespace {

// Semi-normal equations are used up to this condition number of the
// column-scaled design: the Gram matrix squares it (eps * kappa^2 <= 1e-4),
// and refinement steps against the true residual bring the solution to the
// accuracy of a QR factorization (each step multiplies the error by about
// eps * kappa^2). Beyond it the design is factorized by Householder QR.
constexpr double kSemiNormalMaxCondition = 1e6;

// The spectrum and solution from the Gram matrix G = A^T A of the tall
// design: G S^-1 = V diag(s^2) V^T for the column-scaled design A S^-1, the
// unregularized solution by corrected semi-normal equations (x = G^-1 A^T b,
// then x += G^-1 A^T (b - A x)), beta = diag(s) V^T x and the part of b
// outside the range of A as the residual of that solution. Returns false
// (and leaves the QR factorization to the caller) when the design is too
// ill-conditioned for it.
bool semi_normal_spectrum(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, Spectrum& sp,
                          Eigen::MatrixXd& v, Eigen::VectorXd& scale, double& tol) {
  const Eigen::Index m = a.rows(), n = a.cols();
  Eigen::MatrixXd g(n, n);
  Eigen::VectorXd atb(n);
  kernels::gram(a.data(), m, n, b.data(), g.data(), atb.data());
  scale = g.diagonal().cwiseSqrt();
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(scale[j] > 0.0)) return false;  // an all-zero column: rank deficient
  const Eigen::VectorXd inv = scale.cwiseInverse();
  g = inv.asDiagonal() * g * inv.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(g);
  if (eig.info() != Eigen::Success) return false;
  // Eigenvalues come in increasing order; singular values decreasing.
  const Eigen::VectorXd ev = eig.eigenvalues().reverse();
  v = eig.eigenvectors().rowwise().reverse();
  if (!(ev[n - 1] > 0.0)) return false;
  sp.s = ev.cwiseSqrt();
  const double smax = sp.s[0];
  tol = smax * static_cast<double>(std::max(m, n)) * std::numeric_limits<double>::epsilon();
  if (!(smax / sp.s[n - 1] <= kSemiNormalMaxCondition) || !(sp.s[n - 1] > tol)) return false;

  // Solution of the scaled unknowns: V diag(1/s^2) V^T c.
  const Eigen::VectorXd inv_s2 = ev.cwiseInverse();
  auto solve = [&](const Eigen::VectorXd& c) -> Eigen::VectorXd {
    return v * inv_s2.cwiseProduct(v.adjoint() * c);
  };
  Eigen::VectorXd x = solve(inv.cwiseProduct(atb));
  Eigen::VectorXd r(m), atr(n), xu(n);
  const double cond = smax / sp.s[n - 1];
  const int steps = cond <= 1e4 ? 1 : 2;
  double r2 = 0.0;
  for (int k = 0; k <= steps; ++k) {
    xu = x.cwiseProduct(inv);
    r2 = kernels::residual(a.data(), m, n, b.data(), xu.data(), r.data(), atr.data());
    if (k < steps) x += solve(inv.cwiseProduct(atr));
  }
  sp.beta = sp.s.cwiseProduct(v.adjoint() * x);
  sp.outside2 = r2;
  sp.rows = static_cast<double>(m);
  return true;
}

// The same from a Householder QR of the column-scaled design (scaled in
// place) followed by an SVD of its triangular factor.
void qr_spectrum(Eigen::MatrixXd& a, const Eigen::VectorXd& b, Spectrum& sp, Eigen::MatrixXd& v,
                 Eigen::VectorXd& scale, double& tol) {
  const Eigen::Index m = a.rows(), n = a.cols();
  scale = a.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(scale[j] > 0.0)) scale[j] = 1.0;  // an all-zero column: rank deficiency below
  // Scaled and factorized in place: the tall design is the large object.
  a *= scale.cwiseInverse().asDiagonal();
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(a);
  const Eigen::VectorXd qtb = qr.householderQ().adjoint() * b;
  const Eigen::MatrixXd r = qr.matrixQR().topRows(n).triangularView<Eigen::Upper>();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);

  sp.s = svd.singularValues();
  sp.beta = svd.matrixU().adjoint() * qtb.head(n);
  sp.outside2 = m > n ? qtb.tail(m - n).squaredNorm() : 0.0;
  sp.rows = static_cast<double>(m);
  v = svd.matrixV();
  tol = sp.s[0] * static_cast<double>(std::max(m, n)) * std::numeric_limits<double>::epsilon();
}

}  // namespace

LeastSquaresSolution solve_least_squares(Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                         const Regularization& regularization) {
  const Eigen::Index m = a.rows(), n = a.cols();
  LeastSquaresSolution out;
  out.x = Eigen::VectorXd::Zero(n);
  if (n == 0) return out;
  if (m < n)
    throw Error(ErrorKind::Numerical, {},
                "least squares: " + std::to_string(m) + " equations for " + std::to_string(n) +
                    " unknowns");

  Spectrum sp;
  Eigen::MatrixXd v;
  Eigen::VectorXd scale;
  double tol = 0.0;
  if (!semi_normal_spectrum(a, b, sp, v, scale, tol)) qr_spectrum(a, b, sp, v, scale, tol);

  const double smax = sp.s[0];
  out.rank = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (sp.s[i] > tol) ++out.rank;
  const double smin = sp.s[n - 1];
  out.condition_number = smin > 0.0 ? smax / smin : std::numeric_limits<double>::infinity();

  switch (regularization.mode) {
    case Regularization::Mode::None:
      out.lambda = 0.0;
      break;
    case Regularization::Mode::Fixed:
      out.lambda = regularization.lambda;
      break;
    case Regularization::Mode::Auto:
      out.lambda = choose_lambda_gcv(sp, tol);
      break;
  }

  Eigen::VectorXd coef(n);
  const double l2 = out.lambda * out.lambda;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = sp.s[i];
    coef[i] = s > tol ? s / (s * s + l2) * sp.beta[i] : 0.0;
  }
  out.x = (v * coef).cwiseQuotient(scale);
  out.residual_norm2 = residual2(sp, out.lambda, tol);
  return out;
}

}  // namespace rfm::detail
