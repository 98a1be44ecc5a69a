// The high-breakdown screen that finds gross errors among GCPs before any
// variant is fitted: least median of squares (Rousseeuw 1984) over random
// minimal sets of the order-1 polynomial (row, col = a + b L + c P + d H in
// normalized ground coordinates) and of the projective model (order-1
// rational, common denominator), then grown, on the points it explains, to
// the best of those and the order-2 polynomial, with a threshold from the
// robust noise estimate. Up to
// half the points may be wrong; the variant choice then sees only the
// others. Internal header.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rfm/model/fit_point.hpp"

namespace rfm::detail {

struct GrossErrorScreen {
  std::vector<bool> outlier;        ///< per point
  std::vector<double> residual_px;  ///< Euclidean residual under the screening polynomial
  double noise_px = 0.0;            ///< robust noise per axis of the kept points
  double threshold_px = 0.0;        ///< residual beyond which a point was screened out
  int order = 1;                    ///< of the polynomial that screened
};

/// Screens `points`; a point is kept when the screening polynomial explains
/// it within max(`min_threshold_px`, 3.7 x the robust noise). Deterministic
/// (fixed seed). Fewer than 8 points: nothing is screened.
GrossErrorScreen screen_gross_errors(const FitPoints& points, double min_threshold_px);

}  // namespace rfm::detail
