// The passes over the tall design of a least-squares fit, the part of the
// fit whose time grows with the number of points: the Gram matrix A^T A with
// A^T b (one symmetric rank-k update), and the residual b - A x with A^T r.
//
// They are compiled twice: for baseline x86-64 and for x86-64-v3 (AVX2, FMA),
// and the widest one the CPU supports is picked at run time, as for the
// batch kernels of the model (RFM_SIMD_LEVEL=baseline forces the baseline;
// -DRFM_NO_MULTIVERSION compiles the baseline only). The interface has no
// Eigen type so that the two copies of Eigen inside stay apart (see
// least_squares_kernels_impl.hpp). Matrices are column-major.
#pragma once

namespace rfm::detail::kernels {

/// g (n x n, both triangles) = A^T A and atb = A^T b, A of m x n.
void gram(const double* a, long m, long n, const double* b, double* g, double* atb);

/// r = b - A x and atr = A^T r; returns ||r||^2.
double residual(const double* a, long m, long n, const double* b, const double* x, double* r,
                double* atr);

/// Name of the variant the dispatch picks ("x86-64-v3" or "baseline").
const char* variant();

}  // namespace rfm::detail::kernels
