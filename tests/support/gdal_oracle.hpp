// GDAL's own RPC transformer as the test oracle: built from an RPC metadata
// domain exactly as gdalwarp -rpc builds it.
#pragma once

#include <string>
#include <vector>

#include "rfm/formats/rpc_metadata.hpp"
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

/// The RPC metadata domain of a GDAL dataset, as GDAL itself reads it.
KeyValues gdal_rpc_domain(const std::string& dataset_path);

/// A fresh temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Writes a small Byte GeoTIFF (no georeferencing) of the given size.
void write_blank_geotiff(const std::string& path, int width, int height);

/// Runs a shell command, returns its exit status; stdout and stderr are
/// captured into `output` when given.
int run_command(const std::string& command, std::string* output = nullptr);

std::string shared_data(const std::string& relative);

}  // namespace rfm::test
