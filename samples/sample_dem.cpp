#include "sample_dem.hpp"

#include <gdal.h>
#include <ogr_srs_api.h>

#include <cstdio>

#include "rfm/util/error.hpp"

namespace rfm::samples {

void write_dem(const std::string& path, const std::string& crs, double x0, double y0, double dx,
               double dy, int nx, int ny, const std::vector<float>& values) {
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  const char* options[] = {"COMPRESS=DEFLATE", "PREDICTOR=3", "ZLEVEL=9", nullptr};
  GDALDatasetH ds =
      GDALCreate(drv, path.c_str(), nx, ny, 1, GDT_Float32, const_cast<char**>(options));
  if (!ds) throw Error(ErrorKind::Io, path, "cannot create the DEM");
  double gt[6] = {x0, dx, 0.0, y0, 0.0, -dy};
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRSetFromUserInput(srs, crs.c_str());
  OSRSetAxisMappingStrategy(srs, OAMS_TRADITIONAL_GIS_ORDER);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  if (GDALRasterIO(band, GF_Write, 0, 0, nx, ny, const_cast<float*>(values.data()), nx, ny,
                   GDT_Float32, 0, 0) != CE_None)
    throw Error(ErrorKind::Io, path, "cannot write the DEM values");
  GDALClose(ds);
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace rfm::samples
