// The one rule by which the fit unwraps longitudes across the antimeridian:
// the normalization (fit_normalization.cpp) and the validity box
// (fitted_model_finish.cpp) of a model use it alike. Internal header.
#pragma once

#include "rfm/util/geodesy.hpp"

namespace rfm::detail {

/// `lon` moved by whole turns to within 180 degrees of `centre`, e.g.
/// -179.95 next to 179.9 is 180.05: the points of a scene across +-180 degrees
/// span a few kilometres, not the globe.
inline double unwrapped_longitude(double lon, double centre) {
  return centre + wrap180(lon - centre);
}

}  // namespace rfm::detail
