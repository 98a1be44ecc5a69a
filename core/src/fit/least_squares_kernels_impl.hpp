// Bodies of the kernels of least_squares_kernels.hpp, included once per
// instruction set with RFM_KERNEL_VARIANT naming the namespace of the copy.
// The copy built for x86-64-v3 renames Eigen's namespace (#define Eigen ...
// before this header) so that its template instances, compiled with AVX2,
// cannot be merged by the linker with the baseline ones the rest of the
// library uses. Only inline code of the standard library may be used here
// for the same reason.
#pragma once

#include <Eigen/Dense>

namespace rfm::detail::kernels::RFM_KERNEL_VARIANT {

// Rows per block of the passes: a block of a 39-column design (80 KB) stays
// in the L2 cache between the triangular solve and the rank-k update.
constexpr long kBlockRows = 256;

inline void householder_qr(double* a, long m, long n, double* b) {
  Eigen::Map<Eigen::MatrixXd> A(a, m, n);
  Eigen::Map<Eigen::VectorXd> B(b, m);
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(A);
  B.applyOnTheLeft(qr.householderQ().adjoint());
}

inline void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  Eigen::MatrixXd s(k, n);
  for (long i = 0; i < k; ++i) s.row(i) = A.row(rows[i]);
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(s);
  Eigen::Map<Eigen::MatrixXd> R(r, n, n);
  R = s.topRows(n).triangularView<Eigen::Upper>();
}

inline void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                                double* g, double* h) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n), P(p, n, n);
  const Eigen::Map<const Eigen::VectorXd> Bv(b, m);
  Eigen::Map<Eigen::MatrixXd> G(g, n, n);
  Eigen::Map<Eigen::VectorXd> H(h, n);
  G.setZero();
  H.setZero();
  Eigen::MatrixXd block(kBlockRows, n);
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    auto blk = block.topRows(k);
    blk = A.middleRows(i0, k);
    P.triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(blk);
    G.selfadjointView<Eigen::Lower>().rankUpdate(blk.adjoint());
    H.noalias() += blk.adjoint() * Bv.segment(i0, k);
  }
  G.triangularView<Eigen::StrictlyUpper>() = G.adjoint();
}

inline double residual(const double* a, long m, long n, const double* b, const double* x,
                       double* atr) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  const Eigen::Map<const Eigen::VectorXd> B(b, m), X(x, n);
  Eigen::Map<Eigen::VectorXd> Atr(atr, n);
  Atr.setZero();
  Eigen::VectorXd r(kBlockRows);
  double r2 = 0.0;
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    auto rb = r.head(k);
    rb = B.segment(i0, k);
    rb.noalias() -= A.middleRows(i0, k) * X;
    Atr.noalias() += A.middleRows(i0, k).adjoint() * rb;
    r2 += rb.squaredNorm();
  }
  return r2;
}

// Bidiagonalization and divide and conquer: its absolute accuracy (eps times
// the largest singular value) is far below the smallest singular value of a
// design that is not rank-deficient, at a tenth of two-sided Jacobi's work.
inline void svd(const double* r, long n, double* s, double* u, double* v) {
  const Eigen::Map<const Eigen::MatrixXd> R(r, n, n);
  Eigen::BDCSVD<Eigen::MatrixXd> dc(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Map<Eigen::VectorXd>(s, n) = dc.singularValues();
  Eigen::Map<Eigen::MatrixXd>(u, n, n) = dc.matrixU();
  Eigen::Map<Eigen::MatrixXd>(v, n, n) = dc.matrixV();
}

}  // namespace rfm::detail::kernels::RFM_KERNEL_VARIANT
