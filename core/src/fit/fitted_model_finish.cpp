#include "rfm/fit/fitted_model_finish.hpp"

#include <algorithm>

#include "fit/unwrapped_longitude.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

GroundBox ground_box_of_points(const FitPoints& points, double lon_centre) {
  if (points.empty()) throw Error(ErrorKind::Usage, {}, "validity domain: no points given");
  GroundBox b{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const FitPoint& p : points) {
    const double lon = detail::unwrapped_longitude(p.lon, lon_centre);
    b.min_lon = std::min(b.min_lon, lon);
    b.max_lon = std::max(b.max_lon, lon);
    b.min_lat = std::min(b.min_lat, p.lat);
    b.max_lat = std::max(b.max_lat, p.lat);
    b.min_height = std::min(b.min_height, p.height);
    b.max_height = std::max(b.max_height, p.height);
  }
  return b;
}

ImageBox image_box_of_points(const FitPoints& points) {
  if (points.empty()) throw Error(ErrorKind::Usage, {}, "validity domain: no points given");
  ImageBox b{1e300, -1e300, 1e300, -1e300};
  for (const FitPoint& p : points) {
    b.min_col = std::min(b.min_col, p.col);
    b.max_col = std::max(b.max_col, p.col);
    b.min_row = std::min(b.min_row, p.row);
    b.max_row = std::max(b.max_row, p.row);
  }
  return b;
}

double err_rand_from_check(const std::optional<AccuracyStats>& check) {
  if (!check || check->points == 0 || check->object_failures >= check->points) return -1.0;
  return check->horizontal_rms_per_axis_m();
}

FittedModelFinish finish_like(const RfmModel& source) {
  FittedModelFinish f;
  f.ground_validity = source.ground_validity;
  f.image_validity = source.image_validity;
  f.err_bias = source.err_bias;
  f.err_rand = source.err_rand;
  return f;
}

void finish_fitted_model(RfmModel& model, const FittedModelFinish& finish) {
  if (finish.fitted_points) {
    model.ground_validity = ground_box_of_points(*finish.fitted_points, model.norm.lon_off);
    model.image_validity =
        finish.image_validity ? *finish.image_validity : image_box_of_points(*finish.fitted_points);
  } else {
    model.ground_validity = finish.ground_validity;
    model.image_validity = finish.image_validity;
  }
  model.err_bias = finish.err_bias >= 0.0 ? finish.err_bias : -1.0;
  model.err_rand = finish.err_rand >= 0.0 ? finish.err_rand : -1.0;
  model.source_path.clear();
  model.source_format.clear();
}

}  // namespace rfm
