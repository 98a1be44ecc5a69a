// What a fitted model carries besides its coefficients and normalization,
// set in one place for every fit (rfm fit from a rigorous model, rfm fit
// --gcps, rfm refine): the validity domain (MIN_LONG ... MAX_LAT, the
// heights and the image box), ERR_BIAS and ERR_RAND, and no source file.
#pragma once

#include <optional>

#include "rfm/fit/fit_report.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// The ground box of points, longitudes unwrapped across the antimeridian
/// around `lon_centre` (as the normalization unwraps them): a scene across
/// +-180 degrees gets a box a few kilometres wide, one of whose longitude
/// limits lies beyond +-180. Throws rfm::Error for no points.
GroundBox ground_box_of_points(const FitPoints& points, double lon_centre);

/// The image box of points (GDAL convention). Throws rfm::Error for no points.
ImageBox image_box_of_points(const FitPoints& points);

/// ERR_RAND (RPC00B: metres per horizontal axis) from check-point statistics:
/// their RMS per horizontal axis; -1 (unknown) when there is no check point
/// whose ground position the model recovered.
double err_rand_from_check(const std::optional<AccuracyStats>& check);

struct FittedModelFinish {
  /// The points the model was fitted to: the ground validity box is theirs,
  /// longitudes unwrapped around the model's LONG_OFF. Null: ground_validity.
  const FitPoints* fitted_points = nullptr;
  /// The ground validity box when there are no fitted points (a refined
  /// model keeps its source's; nullopt: offset +- scale).
  std::optional<GroundBox> ground_validity;
  /// The image validity box: the sensor's image or the image the GCPs belong
  /// to; nullopt: the fitted points' image box (without them: none).
  std::optional<ImageBox> image_validity;
  /// ERR_BIAS and ERR_RAND, metres per horizontal axis; negative: unknown
  /// (not written).
  double err_bias = -1.0;
  double err_rand = -1.0;
};

/// The finish of a model that keeps the domain and errors of `source` (a
/// refinement or a refit of it).
FittedModelFinish finish_like(const RfmModel& source);

/// Sets the validity boxes and ERR fields of `model` and clears where it was
/// read from (a fitted model comes from no file).
void finish_fitted_model(RfmModel& model, const FittedModelFinish& finish);

}  // namespace rfm
