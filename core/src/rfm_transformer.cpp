// RfmTransformer: heights (DEM or constant), the RFM, the affine correction
// and the overview ratios in one image <-> ground mapping.
#include "rfm/rfm_transformer.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "rfm/error.hpp"

namespace rfm {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

RfmTransformer::RfmTransformer(RfmModel model, RfmTransformerOptions options)
    : options_(std::move(options)) {
  model.validate(model.source_path.empty() ? "model" : model.source_path);
  if (model.affine_correction && !(std::fabs(model.affine_correction->determinant()) > 0.0))
    throw Error(model.source_path, "the affine correction is singular");
  if (!(options_.ratio_x > 0.0) || !(options_.ratio_y > 0.0) || !std::isfinite(options_.ratio_x) ||
      !std::isfinite(options_.ratio_y))
    throw Error("RfmTransformer", "the overview ratios must be positive and finite");
  if (!std::isfinite(options_.heights.constant))
    throw Error("RfmTransformer", "the constant height must be finite");
  model_ = std::make_shared<const RfmModel>(std::move(model));
  inverse_ = std::make_shared<const ImageToGround>(*model_, options_.inverse);
  if (!options_.heights.dem_path.empty()) {
    dem_ = std::make_unique<Dem>(options_.heights.dem_path, options_.heights.dem);
    intersector_ = std::make_unique<DemIntersector>(*inverse_, *dem_, options_.intersection);
  }
}

RfmTransformer::RfmTransformer(const RfmTransformer& from, double ratio_x, double ratio_y)
    : model_(from.model_), options_(from.options_), inverse_(from.inverse_) {
  options_.ratio_x *= ratio_x;
  options_.ratio_y *= ratio_y;
  if (from.dem_) {
    dem_ = from.dem_->clone();
    intersector_ = std::make_unique<DemIntersector>(*inverse_, *dem_, options_.intersection);
  }
}

RfmTransformer::~RfmTransformer() = default;

std::unique_ptr<RfmTransformer> RfmTransformer::similar(double ratio_x, double ratio_y) const {
  if (!(ratio_x > 0.0) || !(ratio_y > 0.0) || !std::isfinite(ratio_x) || !std::isfinite(ratio_y))
    throw Error("RfmTransformer::similar", "the overview ratios must be positive and finite");
  return std::unique_ptr<RfmTransformer>(new RfmTransformer(*this, ratio_x, ratio_y));
}

std::unique_ptr<RfmTransformer> RfmTransformer::clone() const {
  return std::unique_ptr<RfmTransformer>(new RfmTransformer(*this, 1.0, 1.0));
}

bool RfmTransformer::to_rfm_pixel(double pixel, double line, double& col, double& row) const {
  col = pixel * options_.ratio_x;
  row = line * options_.ratio_y;
  if (model_->affine_correction) {
    // The correction works on RPC00B (centre based) pixels.
    double r = 0, c = 0;
    model_->affine_correction->to_rfm(row - kRpcToGdalPixelShift, col - kRpcToGdalPixelShift, r, c);
    row = r + kRpcToGdalPixelShift;
    col = c + kRpcToGdalPixelShift;
  }
  return std::isfinite(col) && std::isfinite(row);
}

bool RfmTransformer::from_rfm_pixel(double col, double row, double& pixel, double& line) const {
  if (model_->affine_correction) {
    double r = 0, c = 0;
    if (!model_->affine_correction->to_image(row - kRpcToGdalPixelShift, col - kRpcToGdalPixelShift,
                                             r, c))
      return false;
    row = r + kRpcToGdalPixelShift;
    col = c + kRpcToGdalPixelShift;
  }
  pixel = col / options_.ratio_x;
  line = row / options_.ratio_y;
  return std::isfinite(pixel) && std::isfinite(line);
}

bool RfmTransformer::ground_to_image_at(double lon, double lat, double height, double& pixel,
                                        double& line) const {
  pixel = line = kNaN;
  if (!std::isfinite(lon) || !std::isfinite(lat) || !std::isfinite(height)) return false;
  const ImagePoint p = rfm::ground_to_image(*model_, {lon, lat, height});
  if (!std::isfinite(p.col) || !std::isfinite(p.row)) return false;
  if (!from_rfm_pixel(p.col, p.row, pixel, line)) {
    pixel = line = kNaN;
    return false;
  }
  return true;
}

bool RfmTransformer::ground_to_image(double lon, double lat, double z, double& pixel,
                                     double& line) const {
  double h = options_.heights.constant;
  if (dem_) {
    const DemSample s = dem_->sample(lon, lat);
    if (!s.ok()) {
      pixel = line = kNaN;
      return false;
    }
    h = s.height;
  }
  return ground_to_image_at(lon, lat, h + (std::isfinite(z) ? z : 0.0), pixel, line);
}

bool RfmTransformer::image_to_ground(double pixel, double line, double z, GroundPoint& out) const {
  out = {kNaN, kNaN, kNaN};
  double col = 0, row = 0;
  if (!std::isfinite(pixel) || !std::isfinite(line) || !to_rfm_pixel(pixel, line, col, row))
    return false;
  if (intersector_) {
    const IntersectionResult r = intersector_->intersect({col, row});
    if (!r.ok()) return false;
    out = r.ground;
    return true;
  }
  const double h = options_.heights.constant + (std::isfinite(z) ? z : 0.0);
  const InverseResult r = inverse_->solve({col, row}, h);
  if (!r.ok()) return false;
  out = r.ground;
  return true;
}

void RfmTransformer::transform(bool dst_to_src, std::size_t n, double* x, double* y, double* z,
                               int* success) const {
  if (dst_to_src) {
    // Ground -> image in one vectorized RFM evaluation (ground_to_image's
    // batch form: each point's value does not depend on the others).
    struct Scratch {
      std::vector<double> lon, lat, h, col, row;
      std::vector<std::size_t> index;
    };
    thread_local Scratch scratch;
    Scratch& sc = scratch;  // bound once: thread_local access is a call in a shared library
    auto &lon = sc.lon, &lat = sc.lat, &h = sc.h, &col = sc.col, &row = sc.row;
    auto& index = sc.index;
    lon.clear(), lat.clear(), h.clear(), index.clear();
    for (std::size_t i = 0; i < n; ++i) {
      success[i] = 0;
      if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
      double height = options_.heights.constant;
      if (dem_) {
        const DemSample s = dem_->sample(x[i], y[i]);
        if (!s.ok()) continue;
        height = s.height;
      }
      const double zi = z && std::isfinite(z[i]) ? z[i] : 0.0;
      lon.push_back(x[i]);
      lat.push_back(y[i]);
      h.push_back(height + zi);
      index.push_back(i);
    }
    col.resize(index.size());
    row.resize(index.size());
    if (!index.empty())
      rfm::ground_to_image(*model_, index.size(), lon.data(), lat.data(), h.data(), col.data(),
                           row.data());
    for (std::size_t i = 0; i < n; ++i) x[i] = y[i] = HUGE_VAL;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::size_t i = index[k];
      double pixel = 0, line = 0;
      if (std::isfinite(col[k]) && std::isfinite(row[k]) &&
          from_rfm_pixel(col[k], row[k], pixel, line)) {
        x[i] = pixel;
        y[i] = line;
        success[i] = 1;
      }
    }
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double zi = z ? z[i] : 0.0;
    GroundPoint g;
    const bool ok = image_to_ground(x[i], y[i], zi, g);
    x[i] = ok ? g.lon : HUGE_VAL;
    y[i] = ok ? g.lat : HUGE_VAL;
    success[i] = ok ? 1 : 0;
  }
}

}  // namespace rfm
