// rfm ortho's own nearest-neighbour warp: the pixels GDAL 3.6's warper
// writes (GDALChunkAndWarpImage with GRA_NearestNeighbour), bit for bit, in
// less time. GDAL's operation itself chooses the chunks and their source
// windows (its CollectChunkList), so every pixel is taken from the window
// GDAL would read; per chunk this code reads that window, initializes the
// destination as INIT_DEST says, masks source nodata with GDAL's own
// GDALWarpNoDataMasker, calls the transformer with each row's pixel centres
// (x + 0.5, y + 0.5) and writes the chunk through RasterIO. The per-pixel
// rule is GDAL's (GWKCheckAndComputeSrcOffsets): a coordinate within one
// pixel outside the window is transformed again alone, then truncated after
// + 1e-10, the window's far edge belonging to its last pixel.
//
// Anything else (other resampling, masks and alpha bands, unified nodata,
// warp options other than rfm's own, complex or 64-bit integer types,
// another GDAL version) is left to GDAL's warper: nearest_warp_limitation
// says why.
#pragma once

#include <gdalwarper.h>

#include <string>

namespace rfm::gdal {

/// Why nearest_warp cannot warp what `operation` (GDALCreateWarpOperation's,
/// hDstDS set) would; empty when it can.
std::string nearest_warp_limitation(GDALWarpOperationH operation);

/// Warps the whole WIDTH x HEIGHT output of `operation` (made by
/// GDALCreateWarpOperation from options that nearest_warp_limitation
/// accepts) as GDALChunkAndWarpImage would; `threads` > 1 splits each
/// chunk's rows over that many threads, each with its own copy of the
/// transformer. Returns CE_Failure with a CPLError on a read, write or
/// transformer-copy failure, or when the progress function stops it.
CPLErr nearest_warp(GDALWarpOperationH operation, int width, int height, int threads);

}  // namespace rfm::gdal
