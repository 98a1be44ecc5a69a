// The 20 cubic monomials of the RFM in RPC00B order (NITF STDI-0002 RPC00B;
// GDAL alg/gdal_rpc.cpp; Pleiades/SPOT DIMAP use the same order):
//   1, L, P, H, LP, LH, PH, L², P², H², PLH, L³, LP², LH², L²P, P³, PH², L²H, P²H, H³
// with L, P, H the normalized longitude, latitude and height. Gong & Zhang
// (2003, eq. 1) write the same cubic in another order; code that implements the
// paper maps its terms onto these indices, never the other way round.
#pragma once

#include <array>

namespace rfm {

constexpr int kTermCount = 20;
using Terms = std::array<double, kTermCount>;

/// Degree (0..3) of each RPC00B term: used to classify a model's order.
constexpr std::array<int, kTermCount> kTermDegree = {0, 1, 1, 1, 2, 2, 2, 2, 2, 2,
                                                     3, 3, 3, 3, 3, 3, 3, 3, 3, 3};

/// Exponents (of L, P, H) of each RPC00B term.
struct TermExponents {
  int l, p, h;
};
constexpr std::array<TermExponents, kTermCount> kTermExponents = {
    {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1},
     {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 1}, {3, 0, 0}, {1, 2, 0}, {1, 0, 2},
     {2, 1, 0}, {0, 3, 0}, {0, 1, 2}, {2, 0, 1}, {0, 2, 1}, {0, 0, 3}}};

/// Number of terms of a polynomial of total degree `order` (1: 4, 2: 10, 3: 20).
constexpr int term_count_for_order(int order) {
  return order <= 0 ? 1 : order == 1 ? 4 : order == 2 ? 10 : 20;
}

/// The 20 monomials at (l, p, h).
inline Terms rpc00b_terms(double l, double p, double h) {
  return {1.0,       l,         p,         h,         l * p,     l * h,     p * h,
          l * l,     p * p,     h * h,     p * l * h, l * l * l, l * p * p, l * h * h,
          l * l * p, p * p * p, p * h * h, l * l * h, p * p * h, h * h * h};
}

/// Partial derivatives of the 20 monomials with respect to l, p and h.
inline void rpc00b_term_derivatives(double l, double p, double h, Terms& d_l, Terms& d_p,
                                    Terms& d_h) {
  d_l = {0,     1,         0,     0,     p,         h, 0, 2 * l,     0, 0,
         p * h, 3 * l * l, p * p, h * h, 2 * l * p, 0, 0, 2 * l * h, 0, 0};
  d_p = {0,     0, 1,         0, l,     0,         h,     0, 2 * p,     0,
         l * h, 0, 2 * l * p, 0, l * l, 3 * p * p, h * h, 0, 2 * p * h, 0};
  d_h = {0,     0, 0, 1,         0, l, p,         0,     0,     2 * h,
         p * l, 0, 0, 2 * l * h, 0, 0, 2 * p * h, l * l, p * p, 3 * h * h};
}

/// Dot product of 20 coefficients with 20 terms.
inline double dot_terms(const std::array<double, kTermCount>& c, const Terms& t) {
  double s0 = 0.0, s1 = 0.0;
  for (int i = 0; i < kTermCount; i += 2) {
    s0 += c[i] * t[i];
    s1 += c[i + 1] * t[i + 1];
  }
  return s0 + s1;
}

}  // namespace rfm
