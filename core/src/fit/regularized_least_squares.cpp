#include "fit/regularized_least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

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

// A = Q R of the column-scaled design A S^-1 of m rows: R, Q^T b and the
// part of b outside the range of A.
struct TriangularFactor {
  Eigen::MatrixXd r;
  Eigen::VectorXd qtb, scale;
  double outside2 = 0.0;
};

// Singular values, beta = U^T Q^T b and V of the factor.
void factor_spectrum(const TriangularFactor& f, Eigen::Index m, Spectrum& sp, Eigen::MatrixXd& v,
                     double& tol) {
  const Eigen::Index n = f.r.cols();
  Eigen::MatrixXd u(n, n);
  sp.s.resize(n);
  v.resize(n, n);
  kernels::svd(f.r.data(), n, sp.s.data(), u.data(), v.data());
  sp.beta = u.adjoint() * f.qtb;
  sp.outside2 = f.outside2;
  sp.rows = static_cast<double>(m);
  tol = sp.s[0] * static_cast<double>(std::max(m, n)) * std::numeric_limits<double>::epsilon();
}

// Everything below this many rows per unknown is factorized directly.
constexpr long kDirectRowsPerUnknown = 16;
// Rows of the sample whose R factor preconditions the design, per unknown.
constexpr long kSampleRowsPerUnknown = 8;
// The preconditioned design B = A R_s^-1 is used when the condition number
// of its Gram matrix (estimated from its Cholesky factor) stays below this:
// then B^T B loses nothing of what a QR factorization of A would keep.
constexpr double kMaxPreconditionedGramCondition = 1e6;

// The passes over a stored design and its right-hand side.
struct StoredRows {
  const Eigen::MatrixXd& a;
  const Eigen::VectorXd& b;
  Eigen::Index rows() const { return a.rows(); }
  Eigen::Index cols() const { return a.cols(); }
  void sampled_r(const long* r, long k, double* out) const {
    kernels::sampled_r(a.data(), a.rows(), a.cols(), r, k, out);
  }
  void preconditioned_gram(const double* p, double* g, double* h) const {
    kernels::preconditioned_gram(a.data(), a.rows(), a.cols(), p, b.data(), g, h);
  }
  double residual(const double* x, double* atr) const {
    return kernels::residual(a.data(), a.rows(), a.cols(), b.data(), x, atr);
  }
};

// The same passes over a design built block by block from its factors.
struct GeneratedRows {
  const kernels::RationalDesign& d;
  Eigen::Index rows() const { return d.rows(); }
  Eigen::Index cols() const { return d.cols(); }
  void sampled_r(const long* r, long k, double* out) const { kernels::sampled_r(d, r, k, out); }
  void preconditioned_gram(const double* p, double* g, double* h) const {
    kernels::preconditioned_gram(d, p, g, h);
  }
  double residual(const double* x, double* atr) const { return kernels::residual(d, x, atr); }
};

// The R factor and Q^T b of the tall design A (column-scaled afterwards)
// without factorizing A by Householder reflections: a Householder QR of a
// sample of rows gives R_s; B = A R_s^-1 is then well-conditioned, and the
// Cholesky factor R_B of B^T B (one triangular solve and rank-k update per
// block of rows) gives A = Q R with R = R_B R_s, Q^T b = R_B^-T B^T b
// (preconditioned Cholesky QR). One step of corrected semi-normal equations
// (q += R^-T A^T (b - A R^-1 q)) removes what the Gram matrix lost, and the
// residual of the final solution is the part of b outside the range of A.
// Returns false (the caller then factorizes A by Householder QR) for designs
// too small to gain from it, rank-deficient or too ill-conditioned ones.
template <class Rows>
bool preconditioned_factor(const Rows& a, TriangularFactor& f) {
  const Eigen::Index m = a.rows(), n = a.cols();
  if (m < kDirectRowsPerUnknown * n) return false;
  const Eigen::Index k = kSampleRowsPerUnknown * n;
  std::vector<long> rows(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i)  // evenly spread over the rows
    rows[static_cast<std::size_t>(i)] = static_cast<long>((2 * i + 1) * m / (2 * k));
  Eigen::MatrixXd rs(n, n);
  a.sampled_r(rows.data(), k, rs.data());
  const Eigen::VectorXd rs_diag = rs.diagonal().cwiseAbs();
  if (!(rs_diag.minCoeff() > 1e-12 * rs_diag.maxCoeff())) return false;

  Eigen::MatrixXd g(n, n);
  Eigen::VectorXd h(n);
  a.preconditioned_gram(rs.data(), g.data(), h.data());
  Eigen::LLT<Eigen::MatrixXd> llt(g);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd rb = llt.matrixU();
  const Eigen::VectorXd rb_diag = rb.diagonal().cwiseAbs();
  const double ratio = rb_diag.maxCoeff() / rb_diag.minCoeff();
  if (!(ratio * ratio <= kMaxPreconditionedGramCondition)) return false;

  Eigen::MatrixXd r = rb.triangularView<Eigen::Upper>() * rs;
  r.triangularView<Eigen::StrictlyLower>().setZero();
  Eigen::VectorXd qtb = rb.adjoint().triangularView<Eigen::Lower>().solve(h);
  const auto ru = r.triangularView<Eigen::Upper>();
  Eigen::VectorXd x(n), atr(n);
  double r2 = 0.0;
  for (int step = 0; step < 2; ++step) {
    x = ru.solve(qtb);
    r2 = a.residual(x.data(), atr.data());
    if (step == 0) qtb += r.adjoint().triangularView<Eigen::Lower>().solve(atr);
  }

  // The column-scaled design has the R factor R S^-1.
  f.scale = r.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(f.scale[j] > 0.0)) return false;
  f.r = r * f.scale.cwiseInverse().asDiagonal();
  f.qtb = qtb;
  f.outside2 = r2;
  return true;
}

// The same from a Householder QR of the column-scaled design (scaled in
// place).
void qr_factor(Eigen::MatrixXd& a, const Eigen::VectorXd& b, TriangularFactor& f) {
  const Eigen::Index m = a.rows(), n = a.cols();
  f.scale = a.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(f.scale[j] > 0.0)) f.scale[j] = 1.0;  // an all-zero column: rank deficiency below
  // Scaled and factorized in place: the tall design is the large object.
  a *= f.scale.cwiseInverse().asDiagonal();
  Eigen::VectorXd qtb = b;
  kernels::householder_qr(a.data(), m, n, qtb.data());
  f.r = a.topRows(n).triangularView<Eigen::Upper>();
  f.qtb = qtb.head(n);
  f.outside2 = m > n ? qtb.tail(m - n).squaredNorm() : 0.0;
}

void factorize(Eigen::MatrixXd& a, const Eigen::VectorXd& b, TriangularFactor& f) {
  if (!preconditioned_factor(StoredRows{a, b}, f)) qr_factor(a, b, f);
}

// The design is stored only when the Householder QR needs it.
void factorize(const kernels::RationalDesign& d, TriangularFactor& f) {
  if (preconditioned_factor(GeneratedRows{d}, f)) return;
  Eigen::MatrixXd a(d.rows(), d.cols());
  Eigen::VectorXd b(d.rows());
  kernels::design_rows(d, 0, d.rows(), a.data(), d.rows(), b.data());
  qr_factor(a, b, f);
}

void check_shape(Eigen::Index m, Eigen::Index n) {
  if (m < n)
    throw Error(ErrorKind::Numerical, {},
                "least squares: " + std::to_string(m) + " equations for " + std::to_string(n) +
                    " unknowns");
}

}  // namespace

namespace {

LeastSquaresSolution solve_factored(const TriangularFactor& f, Eigen::Index m,
                                    const Regularization& regularization) {
  const Eigen::Index n = f.r.cols();
  LeastSquaresSolution out;
  Spectrum sp;
  Eigen::MatrixXd v;
  double tol = 0.0;
  factor_spectrum(f, m, sp, v, tol);
  const Eigen::VectorXd& scale = f.scale;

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

}  // namespace

LeastSquaresSolution solve_least_squares(Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                         const Regularization& regularization) {
  const Eigen::Index m = a.rows(), n = a.cols();
  if (n == 0) return LeastSquaresSolution{Eigen::VectorXd::Zero(0)};
  check_shape(m, n);
  TriangularFactor f;
  factorize(a, b, f);
  return solve_factored(f, m, regularization);
}

LeastSquaresSolution solve_least_squares(const kernels::RationalDesign& d,
                                         const Regularization& regularization) {
  const Eigen::Index m = d.rows(), n = d.cols();
  if (n == 0) return LeastSquaresSolution{Eigen::VectorXd::Zero(0)};
  check_shape(m, n);
  TriangularFactor f;
  factorize(d, f);
  return solve_factored(f, m, regularization);
}

Eigen::VectorXd solve_full_rank_least_squares(Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  if (a.cols() == 0) return Eigen::VectorXd();
  check_shape(a.rows(), a.cols());
  TriangularFactor f;
  factorize(a, b, f);
  return f.r.triangularView<Eigen::Upper>().solve(f.qtb).cwiseQuotient(f.scale);
}

Eigen::VectorXd solve_full_rank_least_squares(const kernels::RationalDesign& d) {
  if (d.cols() == 0) return Eigen::VectorXd();
  check_shape(d.rows(), d.cols());
  TriangularFactor f;
  factorize(d, f);
  return f.r.triangularView<Eigen::Upper>().solve(f.qtb).cwiseQuotient(f.scale);
}

}  // namespace rfm::detail
