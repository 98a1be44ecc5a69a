#include "fit/least_squares_kernels.hpp"

#include <cstdlib>
#include <cstring>

#include "fit/least_squares_kernels_x86_64_v3.hpp"

#define RFM_KERNEL_VARIANT baseline
#include "fit/least_squares_kernels_impl.hpp"

namespace rfm::detail::kernels {

namespace {

bool use_v3() {
#if RFM_LSQ_HAVE_V3
  static const bool v3 = [] {
    const char* forced = std::getenv("RFM_SIMD_LEVEL");
    if (forced && std::strcmp(forced, "baseline") == 0) return false;
    __builtin_cpu_init();
#if defined(__clang__)
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
           __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2");
#else
    return __builtin_cpu_supports("x86-64-v3") != 0;
#endif
  }();
  return v3;
#else
  return false;
#endif
}

}  // namespace

#if RFM_LSQ_HAVE_V3
#define RFM_DISPATCH(call)                    \
  if (use_v3()) return x86_64_v3_entry::call; \
  return baseline::call
#else
#define RFM_DISPATCH(call) return baseline::call
#endif

void householder_qr(double* a, long m, long n, double* b) {
  RFM_DISPATCH(householder_qr(a, m, n, b));
}

void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r) {
  RFM_DISPATCH(sampled_r(a, m, n, rows, k, r));
}

void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                         double* g, double* h) {
  RFM_DISPATCH(preconditioned_gram(a, m, n, p, b, g, h));
}

double residual(const double* a, long m, long n, const double* b, const double* x, double* atr) {
  RFM_DISPATCH(residual(a, m, n, b, x, atr));
}

void design_rows(const RationalDesign& d, long r0, long k, double* blk, long ld, double* b) {
  RFM_DISPATCH(design_rows(d, r0, k, blk, ld, b));
}

void sampled_r(const RationalDesign& d, const long* rows, long k, double* r) {
  RFM_DISPATCH(sampled_r(d, rows, k, r));
}

void preconditioned_gram(const RationalDesign& d, const double* p, double* g, double* h) {
  RFM_DISPATCH(preconditioned_gram(d, p, g, h));
}

double residual(const RationalDesign& d, const double* x, double* atr) {
  RFM_DISPATCH(residual(d, x, atr));
}

void svd(const double* r, long n, double* s, double* u, double* v) {
  RFM_DISPATCH(svd(r, n, s, u, v));
}

const char* variant() {
  return use_v3() ? "x86-64-v3" : "baseline";
}

}  // namespace rfm::detail::kernels
