// Entry points of the x86-64-v3 copy of the least-squares kernels, for the
// dispatch in least_squares_kernels.cpp only.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
#define RFM_LSQ_HAVE_V3 1
#else
#define RFM_LSQ_HAVE_V3 0
#endif

#include "fit/least_squares_kernels.hpp"

namespace rfm::detail::kernels::x86_64_v3_entry {

void householder_qr(double* a, long m, long n, double* b);
void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r);
void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                         double* g, double* h);
double residual(const double* a, long m, long n, const double* b, const double* x, double* atr);
void design_rows(const RationalDesign& d, long r0, long k, double* blk, long ld, double* b);
void sampled_r(const RationalDesign& d, const long* rows, long k, double* r);
void preconditioned_gram(const RationalDesign& d, const double* p, double* g, double* h);
double residual(const RationalDesign& d, const double* x, double* atr);
void svd(const double* r, long n, double* s, double* u, double* v);

}  // namespace rfm::detail::kernels::x86_64_v3_entry
