// The passes over the tall design of a least-squares fit, the part of the
// fit whose time grows with the number of points: a Householder QR, the
// Gram matrix of the design preconditioned by a triangular factor (triangular
// solve and symmetric rank-k update, block by block of rows so that each
// block stays in cache), and the residual b - A x with A^T r.
//
// They are compiled twice: for baseline x86-64 and for x86-64-v3 (AVX2, FMA),
// and the widest one the CPU supports is picked at run time, as for the
// batch kernels of the model (RFM_SIMD_LEVEL=baseline forces the baseline;
// -DRFM_NO_MULTIVERSION compiles the baseline only). The interface has no
// Eigen type so that the two copies of Eigen inside stay apart (see
// least_squares_kernels_impl.hpp). Matrices are column-major, `lda` the
// distance between columns.
#pragma once

namespace rfm::detail::kernels {

/// The weighted design of one system of a rational fit, described by its
/// factors instead of stored: row r = q * points + i (axis q, point i) holds
/// row_weight[q][i] * terms(i, num_terms[j]) in the numerator columns of axis
/// q (0 in the other axis' ones) and den_weight[q][i] * terms(i, den_terms[j])
/// in the denominator columns; its right-hand side is rhs[q][i]. The passes
/// below build it block by block, so that a tall design never exists whole.
struct RationalDesign {
  long points = 0;
  int axes = 1;                   ///< 1, or 2 with a common denominator
  const double* terms = nullptr;  ///< points x 20 RPC00B terms, column-major
  const int* num_terms = nullptr;
  int num_count = 0;
  const int* den_terms = nullptr;
  int den_count = 0;
  const double* row_weight[2] = {nullptr, nullptr};
  const double* den_weight[2] = {nullptr, nullptr};
  const double* rhs[2] = {nullptr, nullptr};
  long rows() const { return points * axes; }
  long cols() const { return static_cast<long>(num_count) * axes + den_count; }
};

/// Rows r0 .. r0 + k - 1 of the design into blk (column-major, leading
/// dimension ld) and their right-hand side into b.
void design_rows(const RationalDesign& d, long r0, long k, double* blk, long ld, double* b);

/// sampled_r, preconditioned_gram and residual of the design d.
void sampled_r(const RationalDesign& d, const long* rows, long k, double* r);
void preconditioned_gram(const RationalDesign& d, const double* p, double* g, double* h);
double residual(const RationalDesign& d, const double* x, double* atr);

/// Householder QR of the m x n matrix a (m >= n), in place (Eigen's
/// HouseholderQR layout: R in the upper triangle); b (m) becomes Q^T b.
void householder_qr(double* a, long m, long n, double* b);

/// Upper-triangular R (n x n) of the QR of the rows `rows` (count k) of a.
void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r);

/// With B = A P^-1 (P upper triangular, n x n): g (n x n, both triangles) =
/// B^T B and h = B^T b.
void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                         double* g, double* h);

/// atr = A^T (b - A x); returns ||b - A x||^2.
double residual(const double* a, long m, long n, const double* b, const double* x, double* atr);

/// SVD of the n x n matrix r: singular values s (decreasing), u and v.
void svd(const double* r, long n, double* s, double* u, double* v);

/// Name of the variant the dispatch picks ("x86-64-v3" or "baseline").
const char* variant();

}  // namespace rfm::detail::kernels
