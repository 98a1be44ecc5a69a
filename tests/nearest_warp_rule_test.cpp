// rfm's nearest warp kernel (gdal/nearest_warp.hpp) against GDAL's warper on
// in-memory rasters with a transformer made to hit every branch of GDAL's
// per-pixel rule: coordinates just below and beyond the window, a second try
// that lands inside or outside, the +1e-10 truncation and the far edge, NaN
// and failed transforms, and a window GDAL chose smaller than the raster.
#include <cpl_string.h>
#include <gdal.h>
#include <gdalwarper.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gdal/nearest_warp.hpp"

namespace {

constexpr int kSrc = 10, kDstW = 16, kDstH = 4;
// The destination of a warp.
int g_w = kDstW, g_h = kDstH;
const double kNan = std::numeric_limits<double>::quiet_NaN();

// Row 0 asks for these x (y = 5), row 1 for these y (x = 5); rows 2 and 3
// for both at once, mirrored. A value the kernel transforms again alone gets
// (2.5, 3.5) for odd columns, (-3, -3) for even ones.
const double kCoords[kDstW] = {-0.5,       -1.5,           10 - 5e-11, 10.0,   10.5, 11.5,
                               5.0,        9.9999999998,   0.0,        -1e-12, kNan, 3.2,
                               10 - 1e-10, 0.999999999995, -0.99,      10.99};

bool is_row_call(int n, const double* x, const double* y) {
  if (n != kDstW || y[0] != std::floor(y[0]) + 0.5) return false;
  for (int i = 0; i < n; ++i)
    if (x[i] != i + 0.5 || y[i] != y[0]) return false;
  return true;
}

int crafted(void* /*arg*/, int /*dst_to_src*/, int n, double* x, double* y, double* /*z*/,
            int* ok) {
  if (is_row_call(n, x, y)) {
    const int row = static_cast<int>(y[0]);
    for (int i = 0; i < n; ++i) {
      const double v = kCoords[row < 2 ? i : kDstW - 1 - i];
      ok[i] = !(row == 3 && i == 5);  // one failed transform
      x[i] = row == 1 ? 5.0 : v;
      y[i] = row == 0 ? 5.0 : v;
    }
    return TRUE;
  }
  if (n == 1 && x[0] == std::floor(x[0]) + 0.5 && y[0] == std::floor(y[0]) + 0.5 && y[0] < kDstH) {
    const bool odd = static_cast<int>(x[0]) % 2 == 1;
    x[0] = odd ? 2.5 : -3.0;
    y[0] = odd ? 3.5 : -3.0;
    ok[0] = TRUE;
    return TRUE;
  }
  // The warper's sampling of the destination (and the rows of larger
  // outputs): a wavy map over the source, its extremes between the samples.
  for (int i = 0; i < n; ++i) {
    const double u = x[i] / g_w, v = y[i] / g_h;
    x[i] = u * kSrc + 1.5 * std::sin(40 * v);
    y[i] = v * kSrc + 1.5 * std::sin(40 * u);
    ok[i] = TRUE;
  }
  return TRUE;
}

// Source value of (x, y): 1 + x + 10 y (never 0, the initial value).
GDALDatasetH make_source() {
  GDALDatasetH src = GDALCreate(GDALGetDriverByName("MEM"), "", kSrc, kSrc, 1, GDT_Byte, nullptr);
  std::vector<GByte> v(kSrc * kSrc);
  for (int i = 0; i < kSrc * kSrc; ++i) v[static_cast<std::size_t>(i)] = static_cast<GByte>(i + 1);
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(src, 1), GF_Write, 0, 0, kSrc, kSrc, v.data(), kSrc,
                         kSrc, GDT_Byte, 0, 0),
            CE_None);
  return src;
}

std::vector<GByte> warp(bool rfm_kernel, GDALTransformerFunc f, int w = kDstW, int h = kDstH,
                        double memory = 0) {
  g_w = w;
  g_h = h;
  GDALDatasetH src = make_source();
  GDALDatasetH dst = GDALCreate(GDALGetDriverByName("MEM"), "", w, h, 1, GDT_Byte, nullptr);
  GDALWarpOptions* wo = GDALCreateWarpOptions();
  wo->hSrcDS = src;
  wo->hDstDS = dst;
  wo->nBandCount = 1;
  wo->panSrcBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panDstBands = static_cast<int*>(CPLMalloc(sizeof(int)));
  wo->panSrcBands[0] = wo->panDstBands[0] = 1;
  wo->pfnTransformer = f;
  wo->eResampleAlg = GRA_NearestNeighbour;
  wo->papszWarpOptions = CSLSetNameValue(nullptr, "INIT_DEST", "0");
  wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "SAMPLE_GRID", "YES");
  if (memory > 0) wo->dfWarpMemoryLimit = memory;
  GDALWarpOperationH op = GDALCreateWarpOperation(wo);
  EXPECT_NE(op, nullptr);
  if (rfm_kernel) {
    EXPECT_EQ(rfm::gdal::nearest_warp_limitation(op), "");
    EXPECT_EQ(rfm::gdal::nearest_warp(op, w, h, 1), CE_None);
  } else {
    EXPECT_EQ(GDALChunkAndWarpImage(op, 0, 0, w, h), CE_None);
  }
  std::vector<GByte> out(static_cast<std::size_t>(w) * h);
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(dst, 1), GF_Read, 0, 0, w, h, out.data(), w, h, GDT_Byte,
                         0, 0),
            CE_None);
  GDALDestroyWarpOperation(op);
  GDALDestroyWarpOptions(wo);
  GDALClose(dst);
  GDALClose(src);
  return out;
}

TEST(NearestWarpRule, EveryBranchAsGdal) {
  GDALAllRegister();
  const std::vector<GByte> ours = warp(true, crafted), gdal = warp(false, crafted);
  EXPECT_EQ(ours, gdal);
  // Row 0 (y = 5, value 51 + x). Tried again alone: -0.5, 10 - 5e-11
  // (beyond once + 1e-10), 10.0, 10.5, -1e-12, -0.99 and 10.99, landing on
  // (2, 3) (value 33) in odd columns and outside in even ones; left at once:
  // -1.5, 11.5, NaN; 9.9999999998 is pixel 9, 10 - 1e-10 the far edge
  // (pixel 9), 0.999999999995 pixel 1 (+ 1e-10).
  const GByte expected_row0[kDstW] = {0, 0, 0, 33, 0, 0, 56, 60, 51, 33, 0, 54, 60, 52, 0, 33};
  for (int i = 0; i < kDstW; ++i)
    EXPECT_EQ(ours[static_cast<std::size_t>(i)], expected_row0[i]) << i;
}

// 900 x 700 pixels in 100 kB of warp memory: the operation splits the output
// in chunks whose sampled windows miss the wavy map's extremes; the pixels
// beyond a chunk's window stay as GDAL leaves them.
TEST(NearestWarpRule, ChunkWindowsAsGdal) {
  GDALAllRegister();
  const std::vector<GByte> gdal = warp(false, crafted, 900, 700, 1e5);
  EXPECT_EQ(warp(true, crafted, 900, 700, 1e5), gdal);
  std::size_t written = 0;
  for (GByte v : gdal) written += v != 0;
  EXPECT_GT(written, gdal.size() / 2);
  // One chunk (the default memory) differs: the windows matter.
  EXPECT_NE(warp(false, crafted, 900, 700), gdal);
}

}  // namespace
