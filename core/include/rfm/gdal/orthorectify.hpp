// Orthorectification of an image with its RFM (or any model RfmTransformer
// holds) onto a north-up grid, with GDAL's warper: the exact mapping is
// GenImgProjTransformer(source = RFMTransformer, reprojection, output
// geotransform), and by default RFMApproxTransformer approximates it within
// `max_error` pixels (gdal_rfm_transformer.hpp). The output is a GeoTIFF or a
// warped VRT that GDAL opens through the plugin gdal_RFM.so.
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
  /// "GTiff" or "VRT".
  std::string format = "GTiff";
  std::vector<std::string> creation_options;  ///< -co KEY=VALUE (GTiff)
  std::vector<std::string> warp_options;      ///< -wo KEY=VALUE
  bool multi = false;                         ///< GDALChunkAndWarpMulti
  bool overwrite = false;
  /// Geometric tolerance (source pixels) of the approximation; 0 = exact.
  double max_error = 0.01;
  /// Exact points at least every this many output pixels of a row; 0 = 16
  /// with a DEM (its cell edges bend the mapping), 64 with a constant height.
  int knot_spacing = 0;
  /// The approximation's terrain mode (gdal_rfm_transformer.hpp).
  bool terrain_approx = false;
  GDALProgressFunc progress = nullptr;
  void* progress_arg = nullptr;
};

struct OrthoResult {
  int width = 0, height = 0;
  std::array<double, 6> geotransform{};
  std::string srs_wkt;
  /// Points the warper asked for and exact evaluations made (approximation).
  unsigned long long points = 0, exact_points = 0;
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
