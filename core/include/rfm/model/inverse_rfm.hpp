// A fitted inverse RFM: image + height -> ground, the "Inverse_Model" of
// DIMAP or a by-product of a fit. It is only a starting point: RfmTransformer
// starts the exact Newton inverse (image_to_ground.hpp) from it, so its own
// accuracy does not limit the result.
//
// Same normalization as the forward model (RfmModel::norm); inputs are the
// normalized sample u = (samp - SAMP_OFF) / SAMP_SCALE, line
// v = (line - LINE_OFF) / LINE_SCALE (RPC00B pixels, centre based) and height
// h = (H - HEIGHT_OFF) / HEIGHT_SCALE; outputs the normalized lon and lat.
// Terms in RPC00B order with L := u, P := v, H := h. JSON key "inverse"
// (docs/plugin.md).
#pragma once

#include <array>

#include "rfm/model/polynomial_terms.hpp"

namespace rfm {

struct InverseRfm {
  std::array<double, kTermCount> lon_num{}, lon_den{}, lat_num{}, lat_den{};
};

}  // namespace rfm
