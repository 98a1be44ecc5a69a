// Bodies of the kernels of least_squares_kernels.hpp, included once per
// instruction set with RFM_KERNEL_VARIANT naming the namespace of the copy.
// The copy built for x86-64-v3 renames Eigen's namespace (#define Eigen ...
// before this header) so that its template instances, compiled with AVX2,
// cannot be merged by the linker with the baseline ones the rest of the
// library uses. Only inline code of the standard library may be used here
// for the same reason.
#pragma once

#include <Eigen/Dense>
#include <algorithm>

#include "fit/least_squares_kernels.hpp"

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

// The rows of a stored design (column-major m x n, right-hand side b).
struct DenseRows {
  const double* a;
  long m, n;
  const double* b;
  long rows() const { return m; }
  long cols() const { return n; }
  void fill(long r0, long k, double* blk, long ld, double* rhs) const {
    for (long j = 0; j < n; ++j)
      for (long i = 0; i < k; ++i) blk[j * ld + i] = a[j * m + r0 + i];
    if (b)
      for (long i = 0; i < k; ++i) rhs[i] = b[r0 + i];
  }
};

// The rows of a RationalDesign, built from its factors when they are needed.
struct GeneratedRows {
  const RationalDesign& d;
  long rows() const { return d.rows(); }
  long cols() const { return d.cols(); }
  void fill(long r0, long k, double* blk, long ld, double* rhs) const {
    using Vec = Eigen::Map<Eigen::VectorXd>;
    using ConstVec = Eigen::Map<const Eigen::VectorXd>;
    const long m = d.points, nk = d.num_count;
    for (long r = r0; r < r0 + k;) {
      const long q = r / m, i0 = r - q * m;
      const long count = std::min(r0 + k, (q + 1) * m) - r, off = r - r0;
      const ConstVec w(d.row_weight[q] + i0, count), wd(d.den_weight[q] + i0, count);
      for (long a = 0; a < d.axes; ++a)
        for (long j = 0; j < nk; ++j) {
          Vec col(blk + (a * nk + j) * ld + off, count);
          if (a != q)
            col.setZero();
          else
            col = w.cwiseProduct(ConstVec(d.terms + d.num_terms[j] * m + i0, count));
        }
      for (long j = 0; j < d.den_count; ++j)
        Vec(blk + (d.axes * nk + j) * ld + off, count) =
            wd.cwiseProduct(ConstVec(d.terms + d.den_terms[j] * m + i0, count));
      Vec(rhs + off, count) = ConstVec(d.rhs[q] + i0, count);
      r += count;
    }
  }
};

template <class Rows>
void sampled_r_of(const Rows& src, const long* rows, long k, double* r) {
  const long n = src.cols();
  Eigen::MatrixXd s(k, n);
  double unused = 0.0;
  for (long i = 0; i < k; ++i) src.fill(rows[i], 1, s.data() + i, k, &unused);
  Eigen::HouseholderQR<Eigen::Ref<Eigen::MatrixXd>> qr(s);
  Eigen::Map<Eigen::MatrixXd> R(r, n, n);
  R = s.topRows(n).triangularView<Eigen::Upper>();
}

template <class Rows>
void preconditioned_gram_of(const Rows& src, const double* p, double* g, double* h) {
  const long m = src.rows(), n = src.cols();
  const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(p, n, n);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd H = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd block(kBlockRows, n);
  Eigen::VectorXd rhs(kBlockRows);
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    src.fill(i0, k, block.data(), kBlockRows, rhs.data());
    auto blk = block.topRows(k);
    auto bb = rhs.head(k);
    P.triangularView<Eigen::Upper>().solveInPlace<Eigen::OnTheRight>(blk);
    G.selfadjointView<Eigen::Lower>().rankUpdate(blk.adjoint());
    H.noalias() += blk.adjoint() * bb;
  }
  G.triangularView<Eigen::StrictlyUpper>() = G.adjoint();
  Eigen::Map<Eigen::MatrixXd>(g, n, n) = G;
  Eigen::Map<Eigen::VectorXd>(h, n) = H;
}

template <class Rows>
double residual_of(const Rows& src, const double* x, double* atr) {
  const long m = src.rows(), n = src.cols();
  const Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(x, n);
  Eigen::VectorXd Atr = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd block(kBlockRows, n);
  Eigen::VectorXd r(kBlockRows);
  double r2 = 0.0;
  for (long i0 = 0; i0 < m; i0 += kBlockRows) {
    const long k = m - i0 < kBlockRows ? m - i0 : kBlockRows;
    src.fill(i0, k, block.data(), kBlockRows, r.data());
    auto blk = block.topRows(k);
    auto rb = r.head(k);
    rb.noalias() -= blk * X;
    Atr.noalias() += blk.adjoint() * rb;
    r2 += rb.squaredNorm();
  }
  Eigen::Map<Eigen::VectorXd>(atr, n) = Atr;
  return r2;
}

inline void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r) {
  sampled_r_of(DenseRows{a, m, n, nullptr}, rows, k, r);
}

inline void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                                double* g, double* h) {
  preconditioned_gram_of(DenseRows{a, m, n, b}, p, g, h);
}

inline double residual(const double* a, long m, long n, const double* b, const double* x,
                       double* atr) {
  return residual_of(DenseRows{a, m, n, b}, x, atr);
}

inline void design_rows(const RationalDesign& d, long r0, long k, double* blk, long ld, double* b) {
  GeneratedRows{d}.fill(r0, k, blk, ld, b);
}

inline void sampled_r(const RationalDesign& d, const long* rows, long k, double* r) {
  sampled_r_of(GeneratedRows{d}, rows, k, r);
}

inline void preconditioned_gram(const RationalDesign& d, const double* p, double* g, double* h) {
  preconditioned_gram_of(GeneratedRows{d}, p, g, h);
}

inline double residual(const RationalDesign& d, const double* x, double* atr) {
  return residual_of(GeneratedRows{d}, x, atr);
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
