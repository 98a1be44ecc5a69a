// rfm ortho IMAGE OUT [--model MODEL] (--dem DEM | --height H) [gdalwarp-like
// options]: orthorectification through GDAL's warper (core/orthorectify.hpp).
#include <cpl_conv.h>
#include <gdal.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/json_text.hpp"
#include "rfm/util/number_text.hpp"

namespace {

void print_help() {
  std::printf(
      "Usage: rfm ortho IMAGE OUT [--model MODEL] (--dem DEM | --height H) [options]\n\n"
      "Orthorectifies IMAGE with MODEL (default: the RPC GDAL finds for IMAGE) onto a north-up\n"
      "grid. Any model rfm reads works, including the affine-corrected RFM (JSON\n"
      "\"affine_correction\"). -of VRT writes a warped VRT that GDAL opens with the plugin\n"
      "gdal_RFM.so (docs/plugin.md).\n\n"
      "  --model MODEL              model file (RPB, _RPC.TXT, DIMAP, JSON, ...)\n"
      "  --dem DEM                  heights from any GDAL raster (ellipsoidal, see docs)\n"
      "  --height H                 a constant height, metres above the WGS84 ellipsoid\n"
      "  --dem-interpolation M      bilinear (default) or cubic\n"
      "  --fallback-height H        height where the DEM has no data or does not cover\n"
      "  -t_srs SRS                 output CRS (default EPSG:4326)\n"
      "  -tr XRES YRES              output pixel size (default: the image's sampling)\n"
      "  -te XMIN YMIN XMAX YMAX    output extent (default: the footprint)\n"
      "  -r ALG                     near (default), bilinear, cubic, lanczos, average, ...\n"
      "  -of GTiff|VRT              output format (default GTiff)\n"
      "  -co KEY=VALUE              creation option (repeatable)\n"
      "  -wo KEY=VALUE              warp option, e.g. NUM_THREADS=2 (repeatable)\n"
      "  -multi                     overlap reading and warping (GDALChunkAndWarpMulti)\n"
      "  -et PX                     geometric tolerance, source pixels (default 0.01; 0 =\n"
      "                             exact mapping for every pixel)\n"
      "  --knot-spacing N           exact points at least every N output pixels of a row\n"
      "                             (default 16 with a DEM, 64 with a constant height)\n"
      "  --terrain-approx           interpolate the RFM and its height derivative, heights\n"
      "                             from the DEM per pixel (closer to exact, slower)\n"
      "  -overwrite, --overwrite    replace an existing OUT\n"
      "  -q, --quiet                no progress bar\n"
      "  --json                     print the output grid as JSON\n");
}

// Takes OPTION and its `count` values out of `args`.
std::vector<double> take_numbers(std::vector<std::string>& args, const char* option, int count) {
  std::vector<double> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] != option) continue;
    if (!out.empty()) throw rfm::cli::UsageError(std::string(option) + " given more than once");
    if (i + count >= args.size())
      throw rfm::cli::UsageError(std::string(option) + " expects " + std::to_string(count) +
                                 " numbers");
    for (int k = 1; k <= count; ++k) out.push_back(rfm::cli::parse_number(args[i + k], option));
    args.erase(args.begin() + static_cast<long>(i),
               args.begin() + static_cast<long>(i) + count + 1);
    --i;
  }
  return out;
}

int run_ortho(const std::vector<std::string>& argv) {
  std::vector<std::string> raw = argv;
  const std::vector<double> tr = take_numbers(raw, "-tr", 2);
  const std::vector<double> te = take_numbers(raw, "-te", 4);
  rfm::cli::Arguments args(raw);
  if (args.flag({"--help", "-h"})) {
    print_help();
    return 0;
  }
  rfm::OrthoOptions o;
  if (!tr.empty()) o.resolution = std::array<double, 2>{tr[0], tr[1]};
  if (!te.empty()) o.extent = std::array<double, 4>{te[0], te[1], te[2], te[3]};
  o.model_path = args.value({"--model"}).value_or("");
  const std::optional<std::string> dem = args.value({"--dem"});
  const std::optional<double> height = args.number({"--height"});
  if (dem && height) throw rfm::cli::UsageError("give --dem or --height, not both");
  if (!dem && !height) throw rfm::cli::UsageError("give --dem DEM or --height H");
  if (dem) o.heights.dem_path = *dem;
  if (height) o.heights.constant = *height;
  if (const auto m = args.value({"--dem-interpolation"})) {
    if (*m == "cubic")
      o.heights.dem.interpolation = rfm::DemInterpolation::Cubic;
    else if (*m != "bilinear")
      throw rfm::cli::UsageError("--dem-interpolation expects bilinear or cubic, got '" + *m + "'");
  }
  if (const auto f = args.number({"--fallback-height"})) o.heights.dem.fallback_height = *f;
  o.target_srs = args.value({"-t_srs", "--t_srs"}).value_or("EPSG:4326");
  o.resampling = args.value({"-r"}).value_or("near");
  o.format = args.value({"-of"}).value_or("GTiff");
  o.creation_options = args.values({"-co"});
  o.warp_options = args.values({"-wo"});
  o.multi = args.flag({"-multi", "--multi"});
  o.overwrite = args.flag({"-overwrite", "--overwrite"});
  if (const auto et = args.number({"-et"})) o.max_error = *et;
  o.terrain_approx = args.flag({"--terrain-approx"});
  if (const auto k = args.number({"--knot-spacing"})) {
    if (!(*k >= 1 && *k <= 4096 && *k == std::floor(*k)))
      throw rfm::cli::UsageError("--knot-spacing expects an integer 1..4096");
    o.knot_spacing = static_cast<int>(*k);
  }
  const bool quiet = args.flag({"-q", "--quiet"});
  const bool json = args.flag({"--json"});
  const std::vector<std::string> pos = args.positionals();
  if (pos.size() != 2) throw rfm::cli::UsageError("expected IMAGE and OUT");
  if (o.format != "GTiff" && o.format != "VRT")
    throw rfm::cli::UsageError("-of expects GTiff or VRT, got '" + o.format + "'");
  o.image_path = pos[0];
  o.output_path = pos[1];
  if (!quiet && !json) o.progress = GDALTermProgress;
  const rfm::OrthoResult r = rfm::orthorectify(o);
  if (json) {
    std::printf(
        "{\"output\": %s, \"width\": %d, \"height\": %d, \"geotransform\": [%s, %s, %s, %s, "
        "%s, %s], \"points\": %llu, \"exact_points\": %llu}\n",
        rfm::json_quoted(o.output_path).c_str(), r.width, r.height,
        rfm::format_double(r.geotransform[0]).c_str(),
        rfm::format_double(r.geotransform[1]).c_str(),
        rfm::format_double(r.geotransform[2]).c_str(),
        rfm::format_double(r.geotransform[3]).c_str(),
        rfm::format_double(r.geotransform[4]).c_str(),
        rfm::format_double(r.geotransform[5]).c_str(), r.points, r.exact_points);
  }
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(ortho, "ortho", "orthorectify an image with its RFM and a DEM or height",
                     &run_ortho);
