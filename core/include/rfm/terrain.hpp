// rfm/terrain.hpp: the front door of the terrain layer. Heights from any GDAL raster (with
// vertical datum conversion) and the line-of-sight intersection with a DEM.
#pragma once

#include "rfm/terrain/dem.hpp"
#include "rfm/terrain/dem_intersection.hpp"
