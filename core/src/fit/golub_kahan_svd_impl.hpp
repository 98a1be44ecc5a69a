// SVD of a small square matrix by Householder bidiagonalization and
// implicitly shifted QR on the bidiagonal (Golub & Reinsch 1970), returning
// U^T c for one vector c instead of U: the left transformations are applied
// to c as they are made, so U is never formed. Backward stable like Eigen's
// BDCSVD (absolute accuracy about eps times the largest singular value), at
// a fraction of the cost for the 39 x 39 factors of an RFM fit, where
// BDCSVD's divide-and-conquer machinery is mostly overhead.
//
// Included by least_squares_kernels_impl.hpp inside the namespace of one
// instruction-set copy (see there): standard-library inline code only.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace rfm::detail::kernels::RFM_KERNEL_VARIANT::golub_kahan {

inline double hypot2(double a, double b) {
  const double x = std::fabs(a), y = std::fabs(b);
  if (x > y) return x * std::sqrt(1.0 + (y / x) * (y / x));
  return y == 0.0 ? 0.0 : y * std::sqrt(1.0 + (x / y) * (x / y));
}

inline double with_sign(double a, double b) {
  return b >= 0.0 ? std::fabs(a) : -std::fabs(a);
}

// a (n x n, column-major) is destroyed; w receives the singular values
// (decreasing), c becomes U^T c, v (n x n) the right singular vectors.
// Returns false when the QR iteration did not converge (the caller then
// uses another method).
inline bool svd(double* a, long n, double* w, double* c, double* v) {
  auto A = [a, n](long i, long j) -> double& { return a[j * n + i]; };
  auto V = [v, n](long i, long j) -> double& { return v[j * n + i]; };
  std::vector<double> rv1(static_cast<std::size_t>(n)), t(static_cast<std::size_t>(n));
  double g = 0.0, scale = 0.0, anorm = 0.0;
  long l = 0;
  // Householder reduction to upper bidiagonal form: diagonal w, superdiagonal
  // rv1[1..n-1].
  for (long i = 0; i < n; ++i) {
    l = i + 1;
    rv1[i] = scale * g;
    g = scale = 0.0;
    double s = 0.0;
    for (long k = i; k < n; ++k) scale += std::fabs(A(k, i));
    if (scale != 0.0) {
      for (long k = i; k < n; ++k) {
        A(k, i) /= scale;
        s += A(k, i) * A(k, i);
      }
      double f = A(i, i);
      g = -with_sign(std::sqrt(s), f);
      const double h = f * g - s;
      A(i, i) = f - g;
      for (long j = l; j < n; ++j) {
        s = 0.0;
        for (long k = i; k < n; ++k) s += A(k, i) * A(k, j);
        f = s / h;
        for (long k = i; k < n; ++k) A(k, j) += f * A(k, i);
      }
      s = 0.0;
      for (long k = i; k < n; ++k) s += A(k, i) * c[k];
      f = s / h;
      for (long k = i; k < n; ++k) c[k] += f * A(k, i);
      for (long k = i; k < n; ++k) A(k, i) *= scale;
    }
    w[i] = scale * g;
    g = scale = 0.0;
    s = 0.0;
    if (i != n - 1) {
      for (long k = l; k < n; ++k) scale += std::fabs(A(i, k));
      if (scale != 0.0) {
        for (long k = l; k < n; ++k) {
          A(i, k) /= scale;
          s += A(i, k) * A(i, k);
        }
        const double f = A(i, l);
        g = -with_sign(std::sqrt(s), f);
        const double h = f * g - s;
        A(i, l) = f - g;
        for (long k = l; k < n; ++k) rv1[k] = A(i, k) / h;
        // Rows l.. of A times the reflector, column by column (contiguous;
        // each row's sum still runs over k in increasing order).
        std::fill(t.begin() + l, t.end(), 0.0);
        for (long k = l; k < n; ++k) {
          const double u = A(i, k);
          const double* ak = a + k * n;
          for (long j = l; j < n; ++j) t[j] += ak[j] * u;
        }
        for (long k = l; k < n; ++k) {
          const double r = rv1[k];
          double* ak = a + k * n;
          for (long j = l; j < n; ++j) ak[j] += t[j] * r;
        }
        for (long k = l; k < n; ++k) A(i, k) *= scale;
      }
    }
    anorm = std::max(anorm, std::fabs(w[i]) + std::fabs(rv1[i]));
  }
  // The right-hand transformations, accumulated into V.
  for (long i = n - 1; i >= 0; --i) {
    if (i < n - 1) {
      if (g != 0.0) {
        // Double division avoids a possible underflow.
        for (long j = l; j < n; ++j) V(j, i) = (A(i, j) / A(i, l)) / g;
        for (long j = l; j < n; ++j) {
          double s = 0.0;
          for (long k = l; k < n; ++k) s += A(i, k) * V(k, j);
          for (long k = l; k < n; ++k) V(k, j) += s * V(k, i);
        }
      }
      for (long j = l; j < n; ++j) V(i, j) = V(j, i) = 0.0;
    }
    V(i, i) = 1.0;
    g = rv1[i];
    l = i;
  }
  // Diagonalization of the bidiagonal: for each singular value from the
  // last, QR steps with a Wilkinson-type shift until its superdiagonal
  // element is negligible.
  for (long k = n - 1; k >= 0; --k) {
    for (int its = 0;; ++its) {
      bool split = true;
      long nm = 0;
      for (l = k; l >= 0; --l) {
        nm = l - 1;
        if (std::fabs(rv1[l]) + anorm == anorm) {  // rv1[0] is always 0
          split = false;
          break;
        }
        if (std::fabs(w[nm]) + anorm == anorm) break;
      }
      if (split) {
        // w[nm] is negligible: chase the superdiagonal element rv1[l] out
        // with rotations from the left.
        double cs = 0.0, sn = 1.0;
        for (long i = l; i <= k; ++i) {
          const double f = sn * rv1[i];
          rv1[i] = cs * rv1[i];
          if (std::fabs(f) + anorm == anorm) break;
          const double gg = w[i];
          double h = hypot2(f, gg);
          w[i] = h;
          h = 1.0 / h;
          cs = gg * h;
          sn = -f * h;
          const double y = c[nm], z = c[i];
          c[nm] = y * cs + z * sn;
          c[i] = z * cs - y * sn;
        }
      }
      const double z = w[k];
      if (l == k) {  // converged: make the singular value nonnegative
        if (z < 0.0) {
          w[k] = -z;
          for (long j = 0; j < n; ++j) V(j, k) = -V(j, k);
        }
        break;
      }
      if (its >= 75) return false;
      // Shift from the bottom 2 x 2 minor.
      double x = w[l];
      nm = k - 1;
      double y = w[nm];
      g = rv1[nm];
      double h = rv1[k];
      double f = ((y - z) * (y + z) + (g - h) * (g + h)) / (2.0 * h * y);
      g = hypot2(f, 1.0);
      f = ((x - z) * (x + z) + h * ((y / (f + with_sign(g, f))) - h)) / x;
      // Next QR transformation.
      double cs = 1.0, sn = 1.0;
      for (long j = l; j <= nm; ++j) {
        const long i = j + 1;
        g = rv1[i];
        y = w[i];
        h = sn * g;
        g = cs * g;
        double zz = hypot2(f, h);
        rv1[j] = zz;
        cs = f / zz;
        sn = h / zz;
        f = x * cs + g * sn;
        g = g * cs - x * sn;
        h = y * sn;
        y *= cs;
        double* __restrict vj = v + j * n;
        double* __restrict vi = v + i * n;
        for (long jj = 0; jj < n; ++jj) {
          const double p = vj[jj], q = vi[jj];
          vj[jj] = p * cs + q * sn;
          vi[jj] = q * cs - p * sn;
        }
        zz = hypot2(f, h);
        w[j] = zz;
        if (zz != 0.0) {
          zz = 1.0 / zz;
          cs = f * zz;
          sn = h * zz;
        }
        f = cs * g + sn * y;
        x = cs * y - sn * g;
        const double p = c[j], q = c[i];
        c[j] = p * cs + q * sn;
        c[i] = q * cs - p * sn;
      }
      rv1[l] = 0.0;
      rv1[k] = f;
      w[k] = x;
    }
  }
  // Decreasing order (selection sort: n is small), V's columns and U^T c
  // along.
  for (long i = 0; i < n - 1; ++i) {
    long best = i;
    for (long j = i + 1; j < n; ++j)
      if (w[j] > w[best]) best = j;
    if (best == i) continue;
    std::swap(w[i], w[best]);
    std::swap(c[i], c[best]);
    std::swap_ranges(v + i * n, v + (i + 1) * n, v + best * n);
  }
  return true;
}

}  // namespace rfm::detail::kernels::RFM_KERNEL_VARIANT::golub_kahan
