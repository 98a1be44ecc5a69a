// The evaluators wrap lon - lon_off into (-270, 270] degrees (GDAL's
// antimeridian rule). With a ground CRS x is an easting, which must not be
// wrapped: the model is evaluated for x' = (x - x_off) / x_div instead,
// which stays within a few units (RfmTransformer does the same).
#pragma once

#include <cmath>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

struct EastingFrame {
  RfmModel eval;  ///< the model in x' (the model itself without a ground CRS)
  double x_off = 0.0, x_div = 1.0;

  explicit EastingFrame(const RfmModel& m) : eval(m) {
    if (m.ground_crs.empty()) return;
    x_off = m.norm.lon_off;
    x_div = std::fabs(m.norm.lon_scale);
    eval.norm.lon_off = 0.0;
    eval.norm.lon_scale = m.norm.lon_scale / x_div;
    if (eval.ground_validity) {
      eval.ground_validity->min_lon = to_eval(eval.ground_validity->min_lon);
      eval.ground_validity->max_lon = to_eval(eval.ground_validity->max_lon);
    }
  }
  double to_eval(double x) const { return (x - x_off) / x_div; }
  double from_eval(double x) const { return x * x_div + x_off; }
};

}  // namespace rfm
