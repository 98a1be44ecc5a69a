// Orthorectification of an image with its RFM (or any model RfmTransformer
// holds) onto a north-up grid, with GDAL's warper: the exact mapping is
// GenImgProjTransformer(source = RFMTransformer, reprojection, output
// geotransform), and by default RFMApproxTransformer approximates it within
// `max_error` pixels (gdal_rfm_transformer.hpp). The output is any raster
// format GDAL writes, or a warped VRT: with GDAL's own RPC transformer for a
// plain RPC00B model (it opens everywhere), else with the plugin gdal_RFM.so's.
//
// Outputs are written to a temporary file in the destination folder and
// renamed; on any failure nothing is left behind, and an existing output is
// replaced only with `overwrite`.
#pragma once

#include <gdal.h>
#include <gdal_alg.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rfm/transform/rfm_transformer.hpp"

namespace rfm {

struct OrthoOptions {
  std::string image_path;
  std::string output_path;
  /// The model; empty: the RPC GDAL finds for the image (read_model).
  std::string model_path;
  /// Heights: the DEM when heights.dem_path is set, else heights.constant.
  HeightSource heights;
  /// Output CRS, anything GDAL's SetFromUserInput accepts.
  std::string target_srs = "EPSG:4326";
  /// Output pixel size (x, y > 0) in target units; default: the image's
  /// ground sampling at its centre.
  std::optional<std::array<double, 2>> resolution;
  /// Output extent xmin, ymin, xmax, ymax in target units; default: the
  /// footprint of the image on the heights.
  std::optional<std::array<double, 4>> extent;
  /// GDAL's names: near, bilinear, cubic, cubicspline, lanczos, average, ...
  std::string resampling = "near";
  /// Output pixel count (-ts WIDTH HEIGHT; 0 for one of them keeps square
  /// pixels), instead of `resolution`.
  std::optional<std::array<int, 2>> size;
  /// The CRS of `extent` (-te_srs); empty: target_srs.
  std::string extent_srs;
  /// -tap: the extent snapped outwards to multiples of `resolution`.
  bool target_aligned = false;
  /// Any GDAL raster driver that can Create or CreateCopy (GTiff, COG, PNG,
  /// ...), or "VRT" for a warped VRT.
  std::string format = "GTiff";
  /// -ot: the output band type (Byte, UInt16, Float32, ...); empty: the
  /// source's.
  std::string output_type;
  /// -srcnodata: "None" (ignore the bands' nodata) or values, one per band
  /// (the last one repeats); empty: the bands' own.
  std::string src_nodata;
  /// -dstnodata: "None" or values as above; empty: the source nodata.
  std::string dst_nodata;
  /// -dstalpha: an alpha band after the image bands (0 where no source). A
  /// source whose last band is alpha gets one anyway: that band is the
  /// source alpha, as in gdalwarp, unless `no_src_alpha` (-nosrcalpha).
  bool dst_alpha = false;
  bool no_src_alpha = false;
  /// The source's dataset and band metadata (default domain) and band
  /// descriptions go to the output, as in gdalwarp; false = -nomd.
  bool copy_metadata = true;
  /// -wm: warp memory, MB when below 10000, bytes otherwise; 0: GDAL's.
  double warp_memory = 0.0;
  /// -to NAME=VALUE with the names of GDAL's RPC transformer: RPC_HEIGHT,
  /// RPC_DEM, RPC_DEMINTERPOLATION, RPC_DEM_MISSING_VALUE,
  /// RPC_DEM_APPLY_VDATUM_SHIFT (they set `heights`), METHOD=RPC.
  std::vector<std::string> transformer_options;
  /// A warped VRT stores GDAL's own RPC transformer when it holds the model
  /// and heights exactly (a plain RPC00B model; gdal_rpc_warp.hpp), so that it
  /// opens without the plugin; otherwise, or with `vrt_plugin_transformer`,
  /// the plugin's RFMApproxTransformer.
  bool vrt_plugin_transformer = false;
  /// The DEM path in a warped VRT relative to the VRT's folder (GDAL 3.6
  /// resolves it against the current directory, so the VRT then opens from
  /// its folder only); default: absolute.
  bool vrt_relative_dem = false;
  std::vector<std::string> creation_options;  ///< -co KEY=VALUE
  std::vector<std::string> warp_options;      ///< -wo KEY=VALUE
  bool multi = false;                         ///< GDALChunkAndWarpMulti
  bool overwrite = false;
  /// Geometric tolerance (source pixels) of the approximation; 0 = exact.
  double max_error = 0.01;
  /// Exact points at least every this many output pixels of a row, the
  /// bisection's first intervals; 0 = 256 (16 with a DEM without the terrain
  /// mode: its cell edges bend the mapping).
  int knot_spacing = 0;
  /// The approximation's terrain mode with a DEM (gdal_rfm_transformer.hpp):
  /// the image position of every pixel from its own DEM height, so that DEM
  /// cell edges cannot break the error bound; false interpolates the image
  /// position (max_error is then only checked at interval midpoints).
  bool terrain_approx = true;
  GDALProgressFunc progress = nullptr;
  void* progress_arg = nullptr;
};

struct OrthoResult {
  int width = 0, height = 0;
  std::array<double, 6> geotransform{};
  std::string srs_wkt;
  /// Points the warper asked for and exact evaluations made (approximation).
  unsigned long long points = 0, exact_points = 0;
  /// The transformer a warped VRT stores: "RPC" (GDAL's own) or "RFM" (the
  /// plugin's); with "RFM", why GDAL's RPC transformer could not be used.
  std::string vrt_transformer, vrt_plugin_reason;
  /// The warp of a raster output: "rfm-nearest" (rfm's own kernel, GDAL's
  /// pixels bit for bit, docs/ortho-kernel.md) or "gdal" (GDAL's warper),
  /// with why rfm's could not be used; empty for a warped VRT.
  std::string warp_kernel, warp_kernel_reason;
};

/// Runs it. Throws rfm::Error naming the file at fault: unreadable image,
/// no model, a DEM that does not cover the footprint, a model whose domain
/// misses the output area, an existing output without `overwrite`.
OrthoResult orthorectify(const OrthoOptions& options);

/// The GDAL transformer (dst pixel <-> src pixel) orthorectify() warps with,
/// for a given output grid: GenImgProj with the RFM source, wrapped in
/// RFMApproxTransformer when max_error > 0. Free with GDALDestroyTransformer.
void* create_ortho_transformer(const RfmTransformer& transformer, const std::string& target_wkt,
                               const std::array<double, 6>& geotransform, double max_error,
                               int knot_spacing, GDALTransformerFunc* function,
                               bool terrain_approx = false);

}  // namespace rfm
