#include "rfm/model/footprint.hpp"

#include <algorithm>
#include <cmath>

#include "model/easting_frame.hpp"

namespace rfm {

bool Footprint::complete() const {
  return std::all_of(status.begin(), status.end(),
                     [](InverseStatus s) { return s == InverseStatus::Converged; });
}

std::vector<Footprint> image_footprint(const RfmModel& model, const ImageBox& image,
                                       const std::vector<double>& heights) {
  const EastingFrame frame(model);
  const ImageToGround inverse(frame.eval);
  const std::array<ImagePoint, 4> corners = {
      ImagePoint{image.min_col, image.min_row}, ImagePoint{image.max_col, image.min_row},
      ImagePoint{image.max_col, image.max_row}, ImagePoint{image.min_col, image.max_row}};
  std::vector<Footprint> out;
  for (const double h : heights) {
    Footprint f;
    f.height = h;
    f.image = corners;
    for (int c = 0; c < 4; ++c) {
      ImagePoint rfm_pixel = corners[c];
      if (model.affine_correction) {
        // True image -> RFM pixel, in the RPC00B convention of the correction.
        double r = 0.0, col = 0.0;
        model.affine_correction->to_rfm(corners[c].row - kRpcToGdalPixelShift,
                                        corners[c].col - kRpcToGdalPixelShift, r, col);
        rfm_pixel = {col + kRpcToGdalPixelShift, r + kRpcToGdalPixelShift};
      }
      const InverseResult r = inverse.solve(rfm_pixel, h);
      f.ground[c] = r.ground;
      f.ground[c].lon = frame.from_eval(r.ground.lon);
      f.status[c] = r.status;
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace rfm
