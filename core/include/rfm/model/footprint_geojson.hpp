// Footprints (footprint.hpp) as GeoJSON (RFC 7946) for scripts: a
// FeatureCollection with one Feature per height, whose geometry is a Polygon
// (lon, lat order; closed ring; exterior counter-clockwise), or a
// MultiPolygon when the footprint crosses the antimeridian (RFC 7946 section
// 3.1.9: cut into a part east and a part west of it, each in [-180, 180]).
// A footprint with a corner that has no ground position gets a null
// geometry and the failed corners in its properties.
#pragma once

#include <string>
#include <vector>

#include "rfm/model/footprint.hpp"

namespace rfm {

/// One ring (closed: first == last, counter-clockwise) or two when cut at
/// the antimeridian; longitudes in [-180, 180]. The corners must all be
/// valid.
std::vector<std::vector<std::array<double, 2>>> footprint_rings(const Footprint& footprint);

/// The FeatureCollection. `source` goes into each Feature's properties.
/// Throws rfm::Error (Unsupported) for a model whose ground is not WGS 84
/// lon/lat (`ground_crs` non-empty): GeoJSON has no other CRS.
std::string footprints_to_geojson(const std::vector<Footprint>& footprints,
                                  const std::string& source, const std::string& ground_crs);

}  // namespace rfm
