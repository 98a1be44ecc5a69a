#include "gdal/warp_kernel_scale.hpp"

#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rfm::gdal {
namespace {

// GDALWarpOperation::WarpRegion's scale of one chunk (GDAL 3.6): destination
// over source pixels, snapped to 1/n when close. (GDAL also takes 1 where
// the source window is the destination's size up to its resampling margin.)
double chunk_scale(int dst_size, double src_size) {
  double scale = static_cast<double>(dst_size) / src_size;
  if (scale < 1.0 && scale > dst_size / (dst_size + 2.0)) scale = 1.0;
  if (scale < 1.0) {
    const double reciprocal = 1.0 / scale;
    const int n = static_cast<int>(reciprocal + 0.5);
    if (std::fabs(reciprocal - n) < 0.05) scale = 1.0 / n;
  }
  return scale;
}

}  // namespace

void fix_kernel_scale(GDALWarpOptions* wo, int width, int height) {
  if (wo->eResampleAlg == GRA_NearestNeighbour || !wo->pfnTransformer || !wo->hSrcDS) return;
  const bool has_x = CSLFetchNameValue(wo->papszWarpOptions, "XSCALE") != nullptr;
  const bool has_y = CSLFetchNameValue(wo->papszWarpOptions, "YSCALE") != nullptr;
  if (has_x && has_y) return;
  // The source window of the whole output as GDAL's ComputeSourceWindow
  // finds it with SAMPLE_GRID=YES: a 21 x 21 grid of destination points,
  // edges included, through the transformer (destination -> source).
  const int steps = 21;
  std::vector<double> x, y, z;
  for (int i = 0; i < steps; ++i)
    for (int j = 0; j < steps; ++j) {
      x.push_back(width * static_cast<double>(j) / (steps - 1));
      y.push_back(height * static_cast<double>(i) / (steps - 1));
      z.push_back(0.0);
    }
  std::vector<int> ok(x.size(), 0);
  {
    // A failure here only leaves GDAL's own per-chunk scale: not reported.
    CPLErrorStateBackuper keep_state;
    CPLErrorHandlerPusher quiet(CPLQuietErrorHandler);
    wo->pfnTransformer(wo->pTransformerArg, TRUE, static_cast<int>(x.size()), x.data(), y.data(),
                       z.data(), ok.data());
  }
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!ok[k] || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    min_x = std::min(min_x, x[k]);
    max_x = std::max(max_x, x[k]);
    min_y = std::min(min_y, y[k]);
    max_y = std::max(max_y, y[k]);
  }
  if (!(min_x < max_x) || !(min_y < max_y)) return;
  // Clamped to the source raster, as GDAL's dfSrcXSizeRaw.
  const double raster_w = GDALGetRasterXSize(wo->hSrcDS), raster_h = GDALGetRasterYSize(wo->hSrcDS);
  const double raw_w = std::min(raster_w - std::max(0.0, std::floor(min_x)), max_x - min_x);
  const double raw_h = std::min(raster_h - std::max(0.0, std::floor(min_y)), max_y - min_y);
  if (!(raw_w > 0.0) || !(raw_h > 0.0)) return;
  if (!has_x)
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "XSCALE",
                                           CPLSPrintf("%.17g", chunk_scale(width, raw_w)));
  if (!has_y)
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "YSCALE",
                                           CPLSPrintf("%.17g", chunk_scale(height, raw_h)));
}

}  // namespace rfm::gdal
