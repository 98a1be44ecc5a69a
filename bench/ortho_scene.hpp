// What bench/ortho_bench.cpp and bench/ortho_error_bench.cpp share: the
// QuickBird-2 crop's footprint, the synthetic DEM under it, and the largest
// distance of a mapping from its exact mapping over an output grid.
#pragma once

#include <gdal.h>
#include <gdal_alg.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
#include "rfm/transform/rfm_transformer.hpp"

namespace rfm::bench {

using gdal::wgs84_wkt;

// Largest |approx - exact| (source pixels) over every output pixel centre,
// rows of the full width (how GDAL's warp kernel calls a transformer for a
// one-chunk warp), where both succeed inside the image.
inline double max_deviation(GDALTransformerFunc fa, void* a, GDALTransformerFunc fe, void* e, int w,
                            int h) {
  std::vector<double> ax(w), ay(w), az(w), ex(w), ey(w), ez(w);
  std::vector<int> as(w), es(w);
  double worst = 0;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      ax[c] = ex[c] = c + 0.5;
      ay[c] = ey[c] = r + 0.5;
      az[c] = ez[c] = 0;
    }
    fa(a, TRUE, w, ax.data(), ay.data(), az.data(), as.data());
    fe(e, TRUE, w, ex.data(), ey.data(), ez.data(), es.data());
    for (int c = 0; c < w; ++c)
      if (as[c] && es[c] && ex[c] >= 0 && ey[c] >= 0)
        worst = std::max(worst, std::hypot(ax[c] - ex[c], ay[c] - ey[c]));
  }
  return worst;
}

struct LonLatBox {
  double lon0 = 1e9, lon1 = -1e9, lat0 = 1e9, lat1 = -1e9;
};

// The corners of the QuickBird-2 crop (850 x 1450) at 703 m.
inline LonLatBox qb2_footprint(const std::string& qb) {
  RfmTransformerOptions o;
  o.heights.constant = 703;
  const RfmTransformer t(read_model(qb), o);
  LonLatBox b;
  for (double px : {0.0, 850.0})
    for (double ln : {0.0, 1450.0}) {
      GroundPoint g;
      t.image_to_ground(px, ln, 0.0, g);
      b.lon0 = std::min(b.lon0, g.lon), b.lon1 = std::max(b.lon1, g.lon);
      b.lat0 = std::min(b.lat0, g.lat), b.lat1 = std::max(b.lat1, g.lat);
    }
  return b;
}

// Hills of about 1 km wavelength (slopes up to about 40 degrees) on posts of
// `arcsec` seconds over the box and a margin of 0.01 degree, EPSG:4326,
// Float32 GeoTIFF; false when GDAL cannot write it.
inline bool write_hills_dem(const std::string& path, const LonLatBox& b, int arcsec) {
  const double d = arcsec / 3600.0, m = 0.01;
  const int nx = static_cast<int>((b.lon1 - b.lon0 + 2 * m) / d) + 1,
            ny = static_cast<int>((b.lat1 - b.lat0 + 2 * m) / d) + 1;
  std::vector<float> h(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double e = i * arcsec, n = j * arcsec;  // in 1" steps
      h[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(
          703 + 120 * std::sin(e * 0.21) * std::cos(n * 0.17) + 60 * std::sin(0.05 * (e + n)));
    }
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  if (!ds) return false;
  double dgt[6] = {b.lon0 - m, d, 0, b.lat1 + m, 0, -d};
  GDALSetGeoTransform(ds, dgt);
  GDALSetProjection(ds, wgs84_wkt().c_str());
  const CPLErr err = GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, nx, ny, h.data(), nx,
                                  ny, GDT_Float32, 0, 0);
  GDALClose(ds);
  return err == CE_None;
}

}  // namespace rfm::bench
