// The x86-64-v3 copy of the least-squares kernels (compiled with
// -march=x86-64-v3, see core/CMakeLists.txt).
#include "fit/least_squares_kernels_x86_64_v3.hpp"

#if RFM_LSQ_HAVE_V3
#define Eigen RfmEigenX86_64_v3
#define RFM_KERNEL_VARIANT x86_64_v3
#include "fit/least_squares_kernels_impl.hpp"

namespace rfm::detail::kernels {

void gram_x86_64_v3(const double* a, long m, long n, const double* b, double* g, double* atb) {
  x86_64_v3::gram(a, m, n, b, g, atb);
}

double residual_x86_64_v3(const double* a, long m, long n, const double* b, const double* x,
                          double* r, double* atr) {
  return x86_64_v3::residual(a, m, n, b, x, r, atr);
}

}  // namespace rfm::detail::kernels
#endif
