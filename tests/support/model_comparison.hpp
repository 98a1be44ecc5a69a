// Test helper: how far an RFM is from a rigorous sensor model over the image.
// Image grid points go through the rigorous model (image + height -> ground,
// PROJ to WGS84 lon/lat) and back through the RFM (ground -> image); the
// differences are in pixels.
#pragma once

#include <string>
#include <vector>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/sensors/sensor_model.hpp"

namespace rfm::test {

struct PixelDifferences {
  double max = 0.0;                     ///< largest |d| (Euclidean), px
  double rms = 0.0;                     ///< RMS of |d|, px
  double max_col = 0.0, max_row = 0.0;  ///< largest |d| per axis
  double mean_col = 0.0, mean_row = 0.0;
  std::size_t count = 0;
  std::string summary() const;
};

/// An n x n grid over the image (corners included) at each height.
PixelDifferences compare_with_rfm(const SensorModel& model, const RfmModel& rfm, int n,
                                  const std::vector<double>& heights);

/// Same, but only the rigorous model's ground->image of its own image->ground
/// (closure of the rigorous model), px.
PixelDifferences rigorous_round_trip(const SensorModel& model, int n,
                                     const std::vector<double>& heights);

/// Two RFMs against each other (a - b, px) at the ground points of the
/// rigorous model's n x n image grid at each height.
PixelDifferences compare_rfms(const SensorModel& model, const RfmModel& a, const RfmModel& b, int n,
                              const std::vector<double>& heights);

/// An RFM at points whose image position is known, such as the check points
/// of make_terrain_independent_points (RFM - point, px).
PixelDifferences residuals_at(const RfmModel& rfm, const FitPoints& points);

/// The terrain-independent scheme of Gong & Zhang (2003, section 3) with
/// the default options over `heights`: its points and the RFM fitted to its
/// control points with the default FitOptions.
struct TerrainIndependentFit {
  TerrainIndependentPoints points;
  FitResult fit;
};
TerrainIndependentFit fit_terrain_independent(const SensorModel& model, HeightRange heights);

/// residuals_at of that fitted RFM at the scheme's check points.
PixelDifferences terrain_independent_check(const SensorModel& model, HeightRange heights);

}  // namespace rfm::test
