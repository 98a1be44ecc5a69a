// Metres per degree of longitude (east) and latitude (north) on the WGS84
// ellipsoid at a latitude and height: the radii of curvature N and M, a local
// approximation exact to first order. Used wherever an error or a step in
// degrees is reported or weighed in metres.
#pragma once

namespace rfm {

struct MetresPerDegree {
  double east = 0.0, north = 0.0;
};

MetresPerDegree metres_per_degree(double lat_deg, double height_m = 0.0);

}  // namespace rfm
