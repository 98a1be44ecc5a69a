// Ground -> image evaluation of an RFM (Gong & Zhang 2003, eq. 1-3), single
// points and batches, with analytic partial derivatives.
#pragma once

#include <cstddef>

#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// d(col,row)/d(lon,lat,height) in pixels per degree and pixels per metre.
struct ImageJacobian {
  double dcol_dlon = 0.0, dcol_dlat = 0.0, dcol_dh = 0.0;
  double drow_dlon = 0.0, drow_dlat = 0.0, drow_dh = 0.0;
};

/// Longitude minus the offset, brought into (-270, 270] as GDAL does, so that
/// scenes across the antimeridian evaluate like GDAL's transformer.
double wrapped_longitude_difference(double lon, double lon_off);

/// One point. A denominator of exactly zero gives non-finite results.
ImagePoint ground_to_image(const RfmModel& model, const GroundPoint& ground);

/// One point with its Jacobian.
ImagePoint ground_to_image(const RfmModel& model, const GroundPoint& ground,
                           ImageJacobian& jacobian);

/// n points, arrays of length n. Vectorized; same numbers as the single-point
/// version to the last bit or two.
void ground_to_image(const RfmModel& model, std::size_t n, const double* lon, const double* lat,
                     const double* height, double* col, double* row);

/// The denominators (line, sample) at a ground point: used to warn when one
/// changes sign inside the domain.
void denominators_at(const RfmModel& model, const GroundPoint& ground, double& line_den,
                     double& samp_den);

}  // namespace rfm
