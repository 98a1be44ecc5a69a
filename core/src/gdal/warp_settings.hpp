// gdalwarp's option values as rfm ortho reads them: nodata lists (-srcnodata,
// -dstnodata), band types (-ot), output drivers (-of), warp memory (-wm) and
// the RPC transformer options (-to) that set the heights. Internal header.
#pragma once

#include <gdal.h>

#include <string>
#include <vector>

#include "rfm/transform/rfm_transformer.hpp"

namespace rfm::gdal {

/// A -srcnodata / -dstnodata value: "None", or numbers separated by spaces
/// or commas (one per band, the last one repeats).
struct NodataSetting {
  bool given = false;  ///< the option was used
  bool none = false;   ///< "None": no nodata at all
  std::vector<double> values;
  /// The value of band `band` (0-based); only when given and not none.
  double of_band(int band) const;
};
/// `option` names the option in errors (OrthoOptions.src_nodata).
NodataSetting parse_nodata(const std::string& text, const std::string& option);

/// GDAL's band type named `name` (-ot: Byte, Int16, UInt16, Float32, ...).
GDALDataType data_type_named(const std::string& name);

/// The driver of -of: any GDAL raster driver that can Create or CreateCopy.
/// rfm::Error (usage) naming the format otherwise.
GDALDriverH output_driver(const std::string& format);
bool driver_can_create(GDALDriverH driver);

/// -wm: MB below 10000, bytes from there on (gdalwarp's rule).
double warp_memory_bytes(double value);

/// Applies -to NAME=VALUE (GDAL's RPC transformer names) to `heights`;
/// rfm::Error (usage) for a malformed item or a name rfm does not map.
void apply_transformer_options(const std::vector<std::string>& items, HeightSource& heights);

}  // namespace rfm::gdal
