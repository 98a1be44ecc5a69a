// rfm ortho IMAGE OUT [--model MODEL] (--dem DEM | --height H) [gdalwarp-like
// options]: orthorectification through GDAL's warper (rfm/gdal/orthorectify.hpp).
#include <cpl_conv.h>
#include <gdal.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "option_table.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/json_text.hpp"
#include "rfm/util/number_text.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& ortho_spec() {
  static const CommandSpec spec{
      "ortho",
      {"IMAGE OUT [--model MODEL] (--dem DEM | --height H) [options]"},
      "Orthorectifies IMAGE with MODEL (default: the RPC GDAL finds for IMAGE) onto a north-up\n"
      "grid. Any model rfm reads works, including the image-space-corrected RFM (JSON\n"
      "\"affine_correction\", \"distortion\", \"correction_grid\"). -of VRT writes a warped\n"
      "VRT that GDAL opens with the plugin gdal_RFM.so (docs/plugin.md). IMAGE, MODEL and DEM\n"
      "may be GDAL virtual files (/vsizip/, /vsicurl/, ...); --model - reads the model from\n"
      "standard input.",
      {{"Options",
        {text({"--model"}, "MODEL", "model file (RPB, _RPC.TXT, DIMAP, JSON, ...)"),
         text({"--dem"}, "DEM",
              "heights from any GDAL raster (ellipsoidal, see docs/conventions.md)"),
         number({"--height"}, "H", "a constant height, metres above the WGS84 ellipsoid"),
         choice({"--dem-interpolation"}, "M", {"bilinear", "cubic"}, "bilinear (default) or cubic"),
         number({"--fallback-height"}, "H", "height where the DEM has no data or does not cover"),
         text({"-t_srs", "--t_srs"}, "SRS", "output CRS (default EPSG:4326)"),
         numbers({"-tr"}, "XRES YRES", 2, "output pixel size (default: the image's sampling)"),
         numbers({"-te"}, "XMIN YMIN XMAX YMAX", 4, "output extent (default: the footprint)"),
         choice({"-r"}, "ALG",
                {{"near", {"nearest"}},
                 "bilinear",
                 "cubic",
                 "cubicspline",
                 "lanczos",
                 "average",
                 "rms",
                 "mode",
                 "max",
                 "min",
                 "med",
                 "q1",
                 "q3",
                 "sum"},
                "resampling: near (default), bilinear, cubic, cubicspline, lanczos, average, rms, "
                "mode, max, min, med, q1, q3 or sum"),
         choice({"-of"}, "", {"GTiff", "VRT"}, "output format (default GTiff)"),
         repeated(text({"-co"}, "KEY=VALUE", "creation option (repeatable)")),
         repeated(text({"-wo"}, "KEY=VALUE", "warp option, e.g. NUM_THREADS=2 (repeatable)")),
         flag({"-multi", "--multi"}, "overlap reading and warping (GDALChunkAndWarpMulti)"),
         number({"-et"}, "PX",
                "geometric tolerance, source pixels (default 0.01; 0 = exact mapping for every "
                "pixel)"),
         number({"--knot-spacing"}, "N",
                "exact points at least every N output pixels of a row (default 16 with a DEM, 64 "
                "with a constant height)"),
         flag({"--terrain-approx"},
              "interpolate the RFM and its height derivative, heights from the DEM per pixel "
              "(closer to exact, slower)"),
         flag({"-overwrite", "--overwrite"}, "replace an existing OUT"),
         flag({"-q", "--quiet"}, "no progress bar"),
         flag({"--json"}, "print the output grid as JSON (and no progress bar)")}}},
      ""};
  return spec;
}

int run_ortho(const ParsedArgs& args) {
  rfm::OrthoOptions o;
  const std::vector<double> tr = args.numbers("-tr"), te = args.numbers("-te");
  if (!tr.empty()) o.resolution = std::array<double, 2>{tr[0], tr[1]};
  if (!te.empty()) o.extent = std::array<double, 4>{te[0], te[1], te[2], te[3]};
  const std::optional<std::string> dem = args.value("--dem");
  const std::optional<double> height = args.number("--height");
  if (dem && height) throw UsageError("give --dem or --height, not both");
  if (!dem && !height) throw UsageError("give --dem DEM or --height H");
  if (dem) o.heights.dem_path = *dem;
  if (height) o.heights.constant = *height;
  if (args.value("--dem-interpolation") == std::optional<std::string>("cubic"))
    o.heights.dem.interpolation = rfm::DemInterpolation::Cubic;
  if (const auto f = args.number("--fallback-height")) o.heights.dem.fallback_height = *f;
  o.target_srs = args.value("-t_srs").value_or("EPSG:4326");
  o.resampling = args.value("-r").value_or("near");
  o.format = args.value("-of").value_or("GTiff");
  o.creation_options = args.values("-co");
  o.warp_options = args.values("-wo");
  o.multi = args.flag("-multi");
  o.overwrite = args.flag("-overwrite");
  if (const auto et = args.number("-et")) o.max_error = *et;
  o.terrain_approx = args.flag("--terrain-approx");
  if (const auto k = args.number("--knot-spacing")) {
    if (!(*k >= 1 && *k <= 4096 && *k == std::floor(*k)))
      throw UsageError("--knot-spacing expects an integer 1..4096");
    o.knot_spacing = static_cast<int>(*k);
  }
  const bool quiet = args.flag("--quiet");
  const bool json = args.flag("--json");
  const std::vector<std::string>& pos = args.positionals();
  if (pos.size() != 2) throw UsageError("expected IMAGE and OUT");
  if (pos[0] == "-") throw UsageError("IMAGE cannot be '-': GDAL opens the image by its name");
  if (const auto m = args.value("--model"))
    o.model_path = input_path(*m, StandardInputKind::Model, "--model");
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
}  // namespace rfm::cli

RFM_REGISTER_COMMAND(ortho, "ortho", "orthorectify an image with its RFM and a DEM or height",
                     {&rfm::cli::ortho_spec, &rfm::cli::run_ortho});
