#include "support/dem_writer.hpp"

#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <vector>

namespace rfm::test {

void write_dem(const std::string& path, const std::string& crs, const std::array<double, 6>& gt,
               int width, int height, const HeightFn& f, const std::function<bool(int, int)>& hole,
               double nodata) {
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), width, height, 1,
                               GDT_Float64, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  ASSERT_EQ(OSRSetFromUserInput(srs, crs.c_str()), OGRERR_NONE) << crs;
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  std::array<double, 6> g = gt;
  GDALSetGeoTransform(ds, g.data());
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  if (hole) GDALSetRasterNoDataValue(band, nodata);
  std::vector<double> v(static_cast<std::size_t>(width) * height);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = gt[0] + (i + 0.5) * gt[1], y = gt[3] + (j + 0.5) * gt[5];
      v[static_cast<std::size_t>(j) * width + i] = hole && hole(i, j) ? nodata : f(x, y);
    }
  ASSERT_EQ(
      GDALRasterIO(band, GF_Write, 0, 0, width, height, v.data(), width, height, GDT_Float64, 0, 0),
      CE_None);
  GDALClose(ds);
}

}  // namespace rfm::test
