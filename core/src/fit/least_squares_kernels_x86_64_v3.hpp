// Entry points of the x86-64-v3 copy of the least-squares kernels, for the
// dispatch in least_squares_kernels.cpp only.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(RFM_NO_MULTIVERSION)
#define RFM_LSQ_HAVE_V3 1
#else
#define RFM_LSQ_HAVE_V3 0
#endif

namespace rfm::detail::kernels {

void gram_x86_64_v3(const double* a, long m, long n, const double* b, double* g, double* atb);
double residual_x86_64_v3(const double* a, long m, long n, const double* b, const double* x,
                          double* r, double* atr);

}  // namespace rfm::detail::kernels
