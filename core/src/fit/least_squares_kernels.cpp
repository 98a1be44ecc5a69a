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

void gram(const double* a, long m, long n, const double* b, double* g, double* atb) {
#if RFM_LSQ_HAVE_V3
  if (use_v3()) return gram_x86_64_v3(a, m, n, b, g, atb);
#endif
  baseline::gram(a, m, n, b, g, atb);
}

double residual(const double* a, long m, long n, const double* b, const double* x, double* r,
                double* atr) {
#if RFM_LSQ_HAVE_V3
  if (use_v3()) return residual_x86_64_v3(a, m, n, b, x, r, atr);
#endif
  return baseline::residual(a, m, n, b, x, r, atr);
}

const char* variant() {
  return use_v3() ? "x86-64-v3" : "baseline";
}

}  // namespace rfm::detail::kernels
