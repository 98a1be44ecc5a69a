// The image <-> ground mapping of an (optionally affine-corrected) RFM with
// heights from a DEM or a constant: what GDAL's RPC transformer does, for
// every model the JSON format holds, usable without GDAL's transformer
// plumbing. The GDAL glue (GDALTransformerFunc, XML, deserializer) is in
// gdal_rfm_transformer.hpp; `rfm ortho` and the plugin gdal_RFM.so use it.
//
// Image coordinates are GDAL's ((0,0) = top-left corner) of the image this
// transformer describes, which may be an overview of the model's image:
// model pixel = ratio * overview pixel (similar()).
//
// Ground -> image (GDAL's bDstToSrc = TRUE): height = heights(lon, lat) + z,
// then the RFM (eq. 1-3), then the image-space correction C
// (image_correction.hpp: distortion, grid, inverse affine correction).
// Image -> ground: the inverse of C, then the exact Newton inverse
// (image_to_ground.hpp; started from the model's fitted inverse RFM when it
// has one, inverse_rfm.hpp) at the constant height + z, or the line of sight
// intersected with the DEM (dem_intersection.hpp; z is not used there).
//
// Ground CRS: a model whose JSON "ground_crs" is another horizontal CRS
// (e.g. UTM) is evaluated in it; lon/lat/h (WGS 84, ellipsoidal) are
// converted with PROJ, heights pass through. Image -> ground on a DEM then
// iterates h = DEM(ground(image, h)) (a fixed point; it converges when the
// terrain slope times the viewing angle's tangent is below 1).
//
// Thread safety: every const method may run concurrently; clone() gives a
// copy with its own DEM PROJ objects for throughput (the heights and the
// inverse's starting fit are shared).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "rfm/model/image_correction.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/model/points.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/terrain/dem.hpp"
#include "rfm/terrain/dem_intersection.hpp"

namespace rfm {

/// Where the heights come from: a DEM when dem_path is set, else a constant.
struct HeightSource {
  double constant = 0.0;  ///< metres above the WGS84 ellipsoid
  std::string dem_path;   ///< any GDAL raster (dem.hpp)
  DemOptions dem;
};

struct RfmTransformerOptions {
  HeightSource heights;
  InverseOptions inverse;
  IntersectionOptions intersection;
  /// This image is the model's image reduced by these factors (overviews):
  /// model pixel = ratio_x * pixel, model line = ratio_y * line.
  double ratio_x = 1.0, ratio_y = 1.0;
};

class RfmTransformer {
 public:
  /// Validates the model, opens the DEM (rfm::Error naming the file when it
  /// cannot) and fits the inverse's starting polynomial.
  RfmTransformer(RfmModel model, RfmTransformerOptions options);
  ~RfmTransformer();

  /// The transformer of an overview: pixel coordinates divided by the ratios
  /// (on top of this one's).
  std::unique_ptr<RfmTransformer> similar(double ratio_x, double ratio_y) const;
  /// A copy for another thread.
  std::unique_ptr<RfmTransformer> clone() const;

  /// Ground -> image. False (and NaN) where the height or the model fails.
  bool ground_to_image(double lon, double lat, double z, double& pixel, double& line) const;
  /// Ground -> image at a given ellipsoidal height (no height source).
  bool ground_to_image_at(double lon, double lat, double height, double& pixel, double& line) const;
  /// The same for n points in one vectorized pass (the RFM's batch kernel,
  /// which agrees with the single point to ~1e-12 px); success 0 and
  /// HUGE_VAL where a point fails.
  void ground_to_image_at(std::size_t n, const double* lon, const double* lat, const double* height,
                          double* pixel, double* line, int* success) const;
  /// Image -> ground (lon, lat, ellipsoidal height). False where it fails.
  bool image_to_ground(double pixel, double line, double z, GroundPoint& out) const;

  /// GDALTransformerFunc semantics: dst_to_src = ground (x = lon, y = lat)
  /// -> image; otherwise image -> ground. z is an extra height and is left
  /// unchanged. Failed points get HUGE_VAL and success 0.
  void transform(bool dst_to_src, std::size_t n, double* x, double* y, double* z,
                 int* success) const;

  const RfmModel& model() const { return *model_; }
  const RfmTransformerOptions& options() const { return options_; }
  /// The DEM, or nullptr for a constant height.
  const Dem* dem() const { return dem_.get(); }
  const ImageToGround& inverse() const { return *inverse_; }
  /// The model's ground domain in WGS 84 lon/lat (converted from the ground
  /// CRS when there is one).
  GroundBox lonlat_domain() const;
  /// The exact Newton inverse at an ellipsoidal height for RFM pixel
  /// coordinates (GDAL convention, after the affine correction), started
  /// from the model's fitted inverse RFM when it has one. The ground point is
  /// in the model's coordinates (x shifted when it has a ground CRS).
  InverseResult solve_inverse(double col, double row, double height) const;

 private:
  RfmTransformer(const RfmTransformer& from, double ratio_x, double ratio_y);
  /// GDAL pixel of this image <-> GDAL pixel of the RFM (correction applied).
  bool to_rfm_pixel(double pixel, double line, double& col, double& row) const;
  bool from_rfm_pixel(double col, double row, double& pixel, double& line) const;
  /// transform()'s ground -> image direction; with `heights`, at those
  /// ellipsoidal heights instead of the height source + z.
  void ground_to_image_batch(std::size_t n, double* x, double* y, const double* z,
                             const double* heights, int* success) const;

  struct GroundCrs;
  void set_up_ground_crs();
  /// WGS 84 lon/lat/h <-> the evaluation model's coordinates.
  bool to_model(double lon, double lat, double h, GroundPoint& m) const;
  bool from_model(const GroundPoint& m, GroundPoint& out) const;
  bool intersect_by_iteration(double col, double row, GroundPoint& out) const;

  const RfmModel& eval() const { return ground_ ? eval_ : *model_; }

  std::shared_ptr<const RfmModel> model_;
  ImageCorrectionKernel correction_;  ///< C of *model_, for ground -> image
  // With a ground CRS: PROJ objects of this instance, and the model with its
  // x offset taken out (x' = (x - x_off) / x_div) so that the longitude
  // wrap of the evaluators never applies to eastings.
  std::unique_ptr<GroundCrs> ground_;
  RfmModel eval_;
  double x_off_ = 0.0, x_div_ = 1.0;
  RfmTransformerOptions options_;
  std::shared_ptr<const ImageToGround> inverse_;
  std::unique_ptr<Dem> dem_;
  std::unique_ptr<DemIntersector> intersector_;
};

}  // namespace rfm
