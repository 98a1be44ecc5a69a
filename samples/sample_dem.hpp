// The DEM GeoTIFF writer shared by the sample generators.
#pragma once

#include <string>
#include <vector>

namespace rfm::samples {

/// A north-up Float32 GeoTIFF, DEFLATE compressed (floating-point
/// predictor): upper-left corner (x0, y0) in CRS (WKT or a name GDAL knows,
/// axes in GIS order), pixels dx by dy, `values` row by row from the top.
void write_dem(const std::string& path, const std::string& crs, double x0, double y0, double dx,
               double dy, int nx, int ny, const std::vector<float>& values);

}  // namespace rfm::samples
