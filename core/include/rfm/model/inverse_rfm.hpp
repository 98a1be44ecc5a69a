// The inverse RFM (Gong & Zhang 2003, eq. 4): ground as ratios of cubic
// polynomials of the normalized image position and height, image + height ->
// ground by direct evaluation (no iteration). One type for every inverse RFM
// rfm meets: the model's fitted "inverse" (JSON key "inverse",
// docs/plugin.md), the result of fit_inverse_rfm() and the image->ground
// Direct_Model / ImagetoGround_Values of a DIMAP file. It is only ever an
// approximation: RfmTransformer starts the exact Newton inverse
// (image_to_ground.hpp) from it, so its accuracy does not limit the result.
//
// It has no normalization of its own: it uses the forward model's
// (RfmModel::norm). Inputs are the normalized sample u = (samp - SAMP_OFF) /
// SAMP_SCALE, line v = (line - LINE_OFF) / LINE_SCALE (RPC00B pixels, centre
// based) and height h = (H - HEIGHT_OFF) / HEIGHT_SCALE; outputs the
// normalized lon and lat. Terms in RPC00B order with L := u, P := v, H := h.
#pragma once

#include <array>

#include "rfm/model/points.hpp"
#include "rfm/model/polynomial_terms.hpp"

namespace rfm {

struct Normalization;

struct InverseRfm {
  std::array<double, kTermCount> lon_num{}, lon_den{}, lat_num{}, lat_den{};
};

/// Image (GDAL pixel convention) + height -> ground: lon = LON_OFF +
/// LON_SCALE * lon_num/lon_den of the normalized (sample, line, height),
/// latitude likewise, the longitude brought into (-180, 180] (wrap180), the
/// way every longitude rfm reports is. A model with a projected ground CRS
/// is evaluated in the normalization its evaluators use
/// (RfmTransformer::eval(), x relative to the offset), where the wrap never
/// applies. A zero denominator gives non-finite values.
GroundPoint evaluate_inverse_rfm(const InverseRfm& inverse, const Normalization& norm,
                                 const ImagePoint& image, double height);

}  // namespace rfm
