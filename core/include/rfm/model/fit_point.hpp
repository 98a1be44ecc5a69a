// One correspondence between the ground and the image, as the fit consumes
// it: terrain-independent control points from a rigorous model, measured
// GCPs, or check points.
#pragma once

#include <string>
#include <vector>

namespace rfm {

struct FitPoint {
  double lon = 0.0, lat = 0.0, height = 0.0;  ///< degrees, metres (WGS84 ellipsoidal)
  double col = 0.0, row = 0.0;                ///< GDAL pixel convention (corner based)
  double sigma_px = 1.0;                      ///< a priori image standard deviation
  std::string id;                             ///< optional, for reports
};

using FitPoints = std::vector<FitPoint>;

}  // namespace rfm
