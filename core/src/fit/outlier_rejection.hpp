// The iterative residual test shared by the GCP fit and the RPC refinement:
// fit, remove the single worst point beyond the threshold, refit, until no
// point is beyond it (or the limits are reached); then put back every removed
// point that the final fit explains within the threshold, since a point
// removed early may only have looked bad while the real outliers still
// pulled the fit. It may start from the outliers of a high-breakdown screen
// (gross_error_screen.hpp), which are then re-admitted by the same rule.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace rfm {

struct OutlierTestOptions {
  double threshold_px = 3.0;     ///< image residual (Euclidean) beyond which a point is rejected
  std::size_t max_outliers = 0;  ///< at most this many points are rejected
  std::size_t min_kept = 1;      ///< never keep fewer points than the fit needs
};

/// Returns the outlier mask of n points. `fit(kept)` fits on the points whose
/// `kept` entry is true; `residual(i, dr, dc)` gives point i's row and column
/// residual under the last fit. On return the last fit is the one on the
/// final inliers. `initial` (empty: none) marks points taken as outliers
/// from the start.
template <class Fit, class Residual>
std::vector<bool> reject_outliers(std::size_t n, const OutlierTestOptions& options, Fit&& fit,
                                  Residual&& residual, std::vector<bool> initial = {}) {
  std::vector<bool> outlier =
      initial.size() == n ? std::move(initial) : std::vector<bool>(n, false);
  auto kept_mask = [&] {
    std::vector<bool> kept(n);
    for (std::size_t i = 0; i < n; ++i) kept[i] = !outlier[i];
    return kept;
  };
  auto norm = [&](std::size_t i) {
    double dr = 0.0, dc = 0.0;
    residual(i, dr, dc);
    return std::hypot(dr, dc);
  };
  std::size_t rejected = 0;
  for (bool o : outlier) rejected += o ? 1 : 0;
  fit(kept_mask());
  if (options.threshold_px <= 0.0) return outlier;
  while (rejected < options.max_outliers && n - rejected > options.min_kept) {
    std::size_t worst = n;
    double worst_norm = options.threshold_px;
    for (std::size_t i = 0; i < n; ++i) {
      if (outlier[i]) continue;
      const double r = norm(i);
      if (r > worst_norm) {
        worst_norm = r;
        worst = i;
      }
    }
    if (worst == n) break;
    outlier[worst] = true;
    ++rejected;
    fit(kept_mask());
  }
  for (bool readmitted = rejected > 0; readmitted;) {
    readmitted = false;
    for (std::size_t i = 0; i < n; ++i)
      if (outlier[i] && norm(i) <= options.threshold_px) {
        outlier[i] = false;
        readmitted = true;
      }
    if (readmitted) fit(kept_mask());
  }
  return outlier;
}

}  // namespace rfm
