// gdalwarp's option values for rfm ortho (warp_settings.hpp).
#include "gdal/warp_settings.hpp"

#include <cpl_string.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "util/gdal_handles.hpp"

namespace rfm::gdal {

namespace {

Error usage(const std::string& option, const std::string& message) {
  return Error(ErrorKind::Usage, ErrorLocation().with_option(option), message);
}

double number_of(const std::string& text, const std::string& option) {
  if (EQUAL(text.c_str(), "nan")) return std::nan("");
  if (const std::optional<double> v = parse_double(text)) return *v;
  throw usage(option, "expected a number or None, found '" + text + "'");
}

}  // namespace

double NodataSetting::of_band(int band) const {
  if (values.empty()) return 0.0;
  return values[std::min<std::size_t>(static_cast<std::size_t>(band), values.size() - 1)];
}

NodataSetting parse_nodata(const std::string& text, const std::string& option) {
  NodataSetting s;
  if (text.empty()) return s;
  s.given = true;
  const CPLStringList items(CSLTokenizeString2(text.c_str(), " ,", CSLT_HONOURSTRINGS));
  if (items.size() == 0) throw usage(option, "expected None or a list of values");
  if (items.size() == 1 && EQUAL(items[0], "None")) {
    s.none = true;
    return s;
  }
  for (int i = 0; i < items.size(); ++i) s.values.push_back(number_of(items[i], option));
  return s;
}

GDALDataType data_type_named(const std::string& name) {
  const GDALDataType t = GDALGetDataTypeByName(name.c_str());
  if (t == GDT_Unknown)
    throw usage("OrthoOptions.output_type",
                "unknown band type '" + name +
                    "'; expected Byte, Int8, UInt16, Int16, UInt32, Int32, UInt64, Int64, "
                    "Float32, Float64, CInt16, CInt32, CFloat32 or CFloat64");
  return t;
}

bool driver_can_create(GDALDriverH driver) {
  return GDALGetMetadataItem(driver, GDAL_DCAP_CREATE, nullptr) != nullptr;
}

GDALDriverH output_driver(const std::string& format) {
  GDALDriverH d = GDALGetDriverByName(format.c_str());
  if (!d)
    throw usage("OrthoOptions.format",
                "GDAL has no driver named '" + format + "' (gdalinfo --formats lists them)");
  const bool raster = GDALGetMetadataItem(d, GDAL_DCAP_RASTER, nullptr) != nullptr;
  const bool copy = GDALGetMetadataItem(d, GDAL_DCAP_CREATECOPY, nullptr) != nullptr;
  if (!raster || (!driver_can_create(d) && !copy))
    throw usage("OrthoOptions.format",
                "GDAL's driver '" + format + "' cannot write rasters (no Create or CreateCopy)");
  return d;
}

double warp_memory_bytes(double value) {
  if (!(value > 0) || !std::isfinite(value))
    throw usage("OrthoOptions.warp_memory", "the warp memory must be positive");
  return value < 10000 ? value * 1024 * 1024 : value;
}

void apply_transformer_options(const std::vector<std::string>& items, HeightSource& heights) {
  const std::string option = "OrthoOptions.transformer_options";
  bool height_given = false;
  for (const std::string& kv : items) {
    char* raw_key = nullptr;
    const char* value = CPLParseNameValue(kv.c_str(), &raw_key);
    const detail::CplCharPtr owned(raw_key);
    if (!raw_key || !value) throw usage(option, "expected NAME=VALUE, found '" + kv + "'");
    const std::string key = raw_key;
    auto is = [&](const char* name) { return EQUAL(key.c_str(), name); };
    if (is("METHOD") || is("SRC_METHOD")) {
      if (!EQUAL(value, "RPC"))
        throw usage(option, key + "=" + value + ": rfm ortho warps with the RFM (METHOD=RPC)");
    } else if (is("RPC_HEIGHT")) {
      heights.constant = number_of(value, option);
      height_given = true;
    } else if (is("RPC_DEM")) {
      heights.dem_path = value;
    } else if (is("RPC_DEMINTERPOLATION")) {
      if (EQUAL(value, "bilinear"))
        heights.dem.interpolation = DemInterpolation::Bilinear;
      else if (EQUAL(value, "cubic"))
        heights.dem.interpolation = DemInterpolation::Cubic;
      else
        throw usage(option, std::string("RPC_DEMINTERPOLATION=") + value +
                                ": rfm interpolates the DEM bilinear or cubic");
    } else if (is("RPC_DEM_MISSING_VALUE")) {
      heights.dem.fallback_height = number_of(value, option);
    } else if (is("RPC_DEM_APPLY_VDATUM_SHIFT")) {
      heights.dem.assume_ellipsoidal = !CPLTestBool(value);
    } else {
      throw usage(option, "rfm ortho does not take the transformer option " + key +
                              "; it takes METHOD=RPC, RPC_HEIGHT, RPC_DEM, "
                              "RPC_DEMINTERPOLATION, RPC_DEM_MISSING_VALUE and "
                              "RPC_DEM_APPLY_VDATUM_SHIFT");
    }
  }
  // With a DEM, GDAL adds RPC_HEIGHT to the DEM's heights; rfm has no offset.
  if (height_given && !heights.dem_path.empty() && heights.constant != 0.0)
    throw usage(option, "RPC_HEIGHT with a DEM (a height offset) is not supported");
}

}  // namespace rfm::gdal
