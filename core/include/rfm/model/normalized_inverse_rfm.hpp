// Evaluating an inverse RFM (Gong & Zhang 2003, eq. 4: ground as ratios of
// polynomials of image and height), and the inverse RFM that carries its own
// normalization: the result of fit_inverse_rfm() and the Direct_Model of a
// DIMAP file are both of this kind.
#pragma once

#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Image (GDAL pixel convention) + height -> ground by direct evaluation (no
/// iteration): lon = LON_OFF + LON_SCALE * lon_num/lon_den of the normalized
/// (sample, line, height), latitude likewise. With a ground CRS other than
/// lon/lat, "lon" and "lat" are its x and y.
GroundPoint evaluate_inverse_rfm(const InverseRfm& inverse, const Normalization& norm,
                                 const ImagePoint& image, double height);

/// An inverse RFM with the normalization it was made in.
struct NormalizedInverseRfm : InverseRfm {
  Normalization norm;
};

}  // namespace rfm
