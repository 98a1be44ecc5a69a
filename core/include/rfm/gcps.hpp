// rfm/gcps.hpp: the front door of the gcps layer. Ground control points from CSV, QGIS .points,
// orthority GeoJSON and GDAL datasets, in the fit's conventions.
#pragma once

#include "rfm/gcps/gcp_io.hpp"
