// The normalization (offsets and scales) of a fitted RFM, chosen from the
// control points.
#pragma once

#include "rfm/model/fit_point.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Offsets (centre of the range) and scales (half the range, no minimum) of
/// the points; longitudes are unwrapped across the antimeridian. The height
/// scale is positive even for a single height layer. With `rpc00b_rounding`
/// the values are rounded to what RPC00B's fixed-width fields hold: offsets
/// to 1e-4 degree and whole metres and pixels, scales rounded up to those
/// steps so that the normalized points stay within [-1, 1].
/// Throws rfm::Error when the points span no longitude, latitude, column or
/// row range.
Normalization normalization_from_points(const FitPoints& points, bool rpc00b_rounding);

}  // namespace rfm
