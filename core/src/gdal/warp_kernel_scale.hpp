// One resampling-kernel scale for a whole warp. GDAL's warper widens a
// kernel (bilinear, cubic, ...) by the ratio of destination to source pixels
// that it measures on each chunk it warps (XSCALE/YSCALE of the warp
// kernel); a warped VRT warps block by block, so where a lens compresses the
// image the VRT's blocks get other kernels than the GeoTIFF's one chunk, and
// the same ortho differs between -of VRT and GeoTIFF (and with the block
// size). Fixed once from the whole output, every chunk and block samples
// alike.
#pragma once

#include <gdalwarper.h>

namespace rfm::gdal {

/// Sets XSCALE and YSCALE (each unless given) to the scale GDAL computes
/// for the whole WIDTH x HEIGHT output as one chunk (destination pixels over
/// the source window's, the window from a 21 x 21 destination grid through
/// the options' transformer). Does nothing for nearest neighbour or where
/// the window cannot be found.
void fix_kernel_scale(GDALWarpOptions* options, int width, int height);

}  // namespace rfm::gdal
