// Bodies of the kernels of least_squares_kernels.hpp, included once per
// instruction set with RFM_KERNEL_VARIANT naming the namespace of the copy.
// The copy built for x86-64-v3 renames Eigen's namespace (#define Eigen ...
// before this header) so that its template instances, compiled with AVX2,
// cannot be merged by the linker with the baseline ones the rest of the
// library uses. Only inline code of the standard library may be used here
// for the same reason.
#pragma once

#include <Eigen/Core>

namespace rfm::detail::kernels::RFM_KERNEL_VARIANT {

inline void gram(const double* a, long m, long n, const double* b, double* g, double* atb) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  const Eigen::Map<const Eigen::VectorXd> B(b, m);
  Eigen::Map<Eigen::MatrixXd> G(g, n, n);
  Eigen::Map<Eigen::VectorXd> Atb(atb, n);
  G.setZero();
  G.selfadjointView<Eigen::Lower>().rankUpdate(A.adjoint());
  G.triangularView<Eigen::StrictlyUpper>() = G.adjoint();
  Atb.noalias() = A.adjoint() * B;
}

inline double residual(const double* a, long m, long n, const double* b, const double* x, double* r,
                       double* atr) {
  const Eigen::Map<const Eigen::MatrixXd> A(a, m, n);
  const Eigen::Map<const Eigen::VectorXd> B(b, m), X(x, n);
  Eigen::Map<Eigen::VectorXd> R(r, m), Atr(atr, n);
  R = B;
  R.noalias() -= A * X;
  Atr.noalias() = A.adjoint() * R;
  return R.squaredNorm();
}

}  // namespace rfm::detail::kernels::RFM_KERNEL_VARIANT
