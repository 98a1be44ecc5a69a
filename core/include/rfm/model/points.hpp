// The two kinds of points every evaluator speaks: an image position and a
// ground position.
#pragma once

namespace rfm {

/// Image position in GDAL's convention: (0,0) is the top-left corner of the
/// top-left pixel. col = pixel (x), row = line (y).
struct ImagePoint {
  double col = 0.0, row = 0.0;
};

/// Longitude, latitude (degrees) and height (metres); with a model's ground
/// CRS other than lon/lat, "lon" and "lat" are its x (easting) and y.
struct GroundPoint {
  double lon = 0.0, lat = 0.0, height = 0.0;
};

}  // namespace rfm
