// The WKT of WGS 84 geographic coordinates (EPSG:4326) as GDAL writes it:
// the ground CRS of every RPC00B model, given to GDAL's transformers and to
// the datasets they warp.
#pragma once

#include <string>

namespace rfm::gdal {

/// EPSG:4326 exported by GDAL as WKT1. The axis order GDAL uses with it is
/// the caller's choice (OAMS_TRADITIONAL_GIS_ORDER: longitude first), which
/// WKT does not carry.
std::string wgs84_wkt();

}  // namespace rfm::gdal
