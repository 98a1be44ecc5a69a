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

// Results must not depend on where the caller's arrays lie: vectorized
// loops peel to the alignment of their operands, which changes the order of
// the sums. Every operand is therefore copied into storage allocated here
// (aligned to this copy's vector size) before it is used.

// Rows per block of the passes: a block of a 39-column design (80 KB) stays
// in the L2 cache between the triangular solve and the rank-k update.
constexpr long kBlockRows = 256;

inline void householder_qr(double* a, long m, long n, double* b) {
  Eigen::Map<Eigen::MatrixXd> A(a, m, n);
  Eigen::Map<Eigen::VectorXd> B(b, m);
  Eigen::MatrixXd work = A;
  Eigen::VectorXd rhs = B;
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(work);
  rhs.applyOnTheLeft(qr.householderQ().adjoint());
  A = work;
  B = rhs;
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
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  const Eigen::Map<const Eigen::VectorXd> Bv(b, m);
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p, n, n);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd H = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd block(kBlockRows, n);
  Eigen::VectorXd rhs(kBlockRows);
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    auto blk = block.topRows(k);
    auto bb = rhs.head(k);
    blk = A.middleRows(i0, k);
    bb = Bv.segment(i0, k);
    P.triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(blk);
    G.selfadjointView<Eigen::Lower>().rankUpdate(blk.adjoint());
    H.noalias() += blk.adjoint() * bb;
  }
  G.triangularView<Eigen::StrictlyUpper>() = G.adjoint();
  Eigen::Map<Eigen::MatrixXd>(g, n, n) = G;
  Eigen::Map<Eigen::VectorXd>(h, n) = H;
}

inline double residual(const double* a, long m, long n, const double* b, const double* x,
                       double* atr) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  const Eigen::Map<const Eigen::VectorXd> B(b, m);
  const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(x, n);
  Eigen::VectorXd Atr = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd block(kBlockRows, n);
  Eigen::VectorXd r(kBlockRows);
  double r2 = 0.0;
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    auto blk = block.topRows(k);
    auto rb = r.head(k);
    blk = A.middleRows(i0, k);
    rb = B.segment(i0, k);
    rb.noalias() -= blk * X;
    Atr.noalias() += blk.adjoint() * rb;
    r2 += rb.squaredNorm();
  }
  Eigen::Map<Eigen::VectorXd>(atr, n) = Atr;
  return r2;
}

// Bidiagonalization and divide and conquer: its absolute accuracy (eps times
// the largest singular value) is far below the smallest singular value of a
// design that is not rank-deficient, at a tenth of two-sided Jacobi's work.
inline void svd(const double* r, long n, double* s, double* u, double* v) {
  const Eigen::MatrixXd R = Eigen::Map<const Eigen::MatrixXd>(r, n, n);
  Eigen::BDCSVD<Eigen::MatrixXd> dc(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Map<Eigen::VectorXd>(s, n) = dc.singularValues();
  Eigen::Map<Eigen::MatrixXd>(u, n, n) = dc.matrixU();
  Eigen::Map<Eigen::MatrixXd>(v, n, n) = dc.matrixV();
}

}  // namespace rfm::detail::kernels::RFM_KERNEL_VARIANT
