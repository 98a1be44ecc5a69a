// The x86-64-v3 copy of the least-squares kernels (compiled with
// -march=x86-64-v3, see core/CMakeLists.txt).
#include "fit/least_squares_kernels_x86_64_v3.hpp"

#if RFM_LSQ_HAVE_V3
#define Eigen RfmEigenX86_64_v3
#define RFM_KERNEL_VARIANT x86_64_v3
#include "fit/least_squares_kernels_impl.hpp"

namespace rfm::detail::kernels::x86_64_v3_entry {

void householder_qr(double* a, long m, long n, double* b) {
  x86_64_v3::householder_qr(a, m, n, b);
}
void sampled_r(const double* a, long m, long n, const long* rows, long k, double* r) {
  x86_64_v3::sampled_r(a, m, n, rows, k, r);
}
void preconditioned_gram(const double* a, long m, long n, const double* p, const double* b,
                         double* g, double* h) {
  x86_64_v3::preconditioned_gram(a, m, n, p, b, g, h);
}
double residual(const double* a, long m, long n, const double* b, const double* x, double* atr) {
  return x86_64_v3::residual(a, m, n, b, x, atr);
}

void design_rows(const RationalDesign& d, long r0, long k, double* blk, long ld, double* b) {
  x86_64_v3::design_rows(d, r0, k, blk, ld, b);
}
void sampled_r(const RationalDesign& d, const long* rows, long k, double* r) {
  x86_64_v3::sampled_r(d, rows, k, r);
}
void preconditioned_gram(const RationalDesign& d, const double* p, double* g, double* h) {
  x86_64_v3::preconditioned_gram(d, p, g, h);
}
double residual(const RationalDesign& d, const double* x, double* atr) {
  return x86_64_v3::residual(d, x, atr);
}

void svd(const double* r, long n, double* s, double* u, double* v) {
  x86_64_v3::svd(r, n, s, u, v);
}

}  // namespace rfm::detail::kernels::x86_64_v3_entry
#endif
