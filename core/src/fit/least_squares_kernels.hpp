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
