// Small DEM GeoTIFFs for the tests, from a height function in map units.
#pragma once

#include <array>
#include <functional>
#include <string>

namespace rfm::test {

using HeightFn = std::function<double(double x, double y)>;  // map coordinates

/// A Float64 GeoTIFF whose pixel (i, j) holds f at its centre; cells where
/// `hole` is true get the nodata value. Fails the current test when GDAL
/// refuses.
void write_dem(const std::string& path, const std::string& crs, const std::array<double, 6>& gt,
               int width, int height, const HeightFn& f,
               const std::function<bool(int, int)>& hole = {}, double nodata = -9999.0);

}  // namespace rfm::test
