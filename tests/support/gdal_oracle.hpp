// GDAL's own RPC transformer as the test oracle: built from an RPC metadata
// domain exactly as gdalwarp -rpc builds it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/fit_point.hpp"
#include "rfm/model/ground_to_image.hpp"

namespace rfm::test {

class GdalRpcOracle {
 public:
  /// `options` are transformer options such as "RPC_PIXEL_ERROR_THRESHOLD=1e-9".
  explicit GdalRpcOracle(const KeyValues& rpc_domain, std::vector<std::string> options = {});
  ~GdalRpcOracle();
  GdalRpcOracle(const GdalRpcOracle&) = delete;
  GdalRpcOracle& operator=(const GdalRpcOracle&) = delete;

  /// Ground -> image in GDAL pixel convention; false where GDAL fails.
  bool ground_to_image(const GroundPoint& g, ImagePoint& out) const;
  /// Image + height -> ground; false where GDAL's iteration fails.
  bool image_to_ground(const ImagePoint& p, double height, GroundPoint& out) const;

 private:
  void* transformer_ = nullptr;
};

/// The largest column or row difference (px) between GDAL's ground -> image
/// of each point and the point's image position; nullopt when GDAL fails at
/// any of them.
std::optional<double> max_axis_difference(const GdalRpcOracle& gdal, const FitPoints& points);

/// The RPC metadata domain of a GDAL dataset, as GDAL itself reads it.
KeyValues gdal_rpc_domain(const std::string& dataset_path);

/// Writes a small Byte GeoTIFF (no georeferencing) of the given size.
void write_blank_geotiff(const std::string& path, int width, int height);

}  // namespace rfm::test
