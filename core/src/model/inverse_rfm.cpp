#include "rfm/model/inverse_rfm.hpp"

#include "rfm/model/rfm_model.hpp"
#include "rfm/util/geodesy.hpp"

namespace rfm {

GroundPoint evaluate_inverse_rfm(const InverseRfm& inv, const Normalization& n,
                                 const ImagePoint& image, double height) {
  // Gong & Zhang (2003), eq. 4, at the RPC00B (centre based) normalized image
  // coordinates and height.
  const Terms t = rpc00b_terms((image.col - kRpcToGdalPixelShift - n.samp_off) / n.samp_scale,
                               (image.row - kRpcToGdalPixelShift - n.line_off) / n.line_scale,
                               (height - n.height_off) / n.height_scale);
  GroundPoint g;
  g.lon = wrap180(n.lon_off + n.lon_scale * dot_terms(inv.lon_num, t) / dot_terms(inv.lon_den, t));
  g.lat = n.lat_off + n.lat_scale * dot_terms(inv.lat_num, t) / dot_terms(inv.lat_den, t);
  g.height = height;
  return g;
}

}  // namespace rfm
