#include "rfm/gdal/wgs84_wkt.hpp"

#include <ogr_spatialref.h>

#include "util/gdal_handles.hpp"

namespace rfm::gdal {

std::string wgs84_wkt() {
  OGRSpatialReference s;
  s.importFromEPSG(4326);
  char* w = nullptr;
  s.exportToWkt(&w);
  const detail::CplCharPtr owned(w);
  return w ? std::string(w) : std::string();
}

}  // namespace rfm::gdal
