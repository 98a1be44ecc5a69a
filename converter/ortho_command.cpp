// rfm ortho IMAGE OUT [--model MODEL] (--dem DEM | --height H) [gdalwarp-like
// options]: orthorectification through GDAL's warper (rfm/gdal/orthorectify.hpp).
#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "option_table.hpp"
#include "rfm/gdal/ortho_report.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/util/error.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

// --config KEY VALUE (GDAL's): a configuration option for this run.
Option config_option() {
  Option o = repeated(text({"--config"}, "KEY VALUE", "GDAL configuration option (repeatable)"));
  o.count = 2;
  return o;
}

const CommandSpec& ortho_spec() {
  static const CommandSpec spec{
      "ortho",
      {"IMAGE OUT [--model MODEL] (--dem DEM | --height H) [options]"},
      "Orthorectifies IMAGE with MODEL (default: the RPC GDAL finds for IMAGE) onto a north-up\n"
      "grid. Any model rfm reads works, including the image-space-corrected RFM (JSON\n"
      "\"affine_correction\", \"distortion\", \"correction_grid\"). -of VRT writes a warped\n"
      "VRT: with GDAL's own RPC transformer for a plain RPC00B model (it opens everywhere),\n"
      "else with the plugin gdal_RFM.so's (docs/plugin.md). Options shared with gdalwarp mean\n"
      "what they mean there. IMAGE, MODEL and DEM may be GDAL virtual files\n"
      "(/vsizip/, /vsicurl/, ...); --model - reads the model from standard input.",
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
         text({"-te_srs"}, "SRS", "the CRS of -te (default: the output CRS)"),
         numbers({"-ts"}, "WIDTH HEIGHT", 2,
                 "output size in pixels (0 for one of them: square pixels); not with -tr"),
         flag({"-tap"}, "align the extent to multiples of -tr"),
         text({"-ot"}, "TYPE",
              "output band type: Byte, UInt16, Int16, Float32, ... (default: the "
              "source's)"),
         text({"-srcnodata"}, "\"V...\"|None",
              "source nodata, one value per band (default: the bands'); None ignores it"),
         text({"-dstnodata"}, "\"V...\"|None",
              "output nodata, one value per band (default: the source's); None: none"),
         flag({"-dstalpha"}, "add an alpha band (transparent where no source pixel)"),
         flag({"-nosrcalpha"}, "warp a last alpha band of the source as data, not as its alpha"),
         flag({"-nomd"}, "do not copy the source's metadata and band descriptions"),
         number({"-wm"}, "MEM", "warp memory: MB below 10000, bytes otherwise"),
         repeated(text({"-to"}, "NAME=VALUE",
                       "GDAL RPC transformer option: RPC_HEIGHT, RPC_DEM, RPC_DEMINTERPOLATION, "
                       "RPC_DEM_MISSING_VALUE, RPC_DEM_APPLY_VDATUM_SHIFT, METHOD=RPC")),
         config_option(),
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
         text({"-of"}, "FORMAT",
              "any GDAL raster driver that can write: GTiff (default), COG, VRT, PNG, ..."),
         flag({"--vrt-plugin"},
              "-of VRT: store the plugin's transformer even where GDAL's RPC one would do"),
         flag({"--vrt-relative-dem"},
              "-of VRT: the DEM path relative to the VRT (GDAL 3.6 resolves it from the current "
              "folder)"),
         repeated(text({"-co"}, "KEY=VALUE", "creation option (repeatable)")),
         repeated(text({"-wo"}, "KEY=VALUE", "warp option, e.g. NUM_THREADS=2 (repeatable)")),
         flag({"-multi", "--multi"}, "overlap reading and warping (GDALChunkAndWarpMulti)"),
         number({"-et"}, "PX",
                "geometric tolerance, source pixels (default 0.01; 0 = exact mapping for every "
                "pixel; a plain-RPC -of VRT over a DEM is always exact)"),
         number(
             {"--knot-spacing"}, "N",
             "exact points at least every N output pixels of a row, then bisection (default 256; "
             "16 with --no-terrain-approx)"),
         flag({"--terrain-approx"},
              "with a DEM: interpolate the RFM and its height derivative, heights from the DEM "
              "per pixel (the default)"),
         flag({"--no-terrain-approx"},
              "with a DEM: interpolate the image position itself (exact points where the DEM "
              "bends it; its error can exceed -et at DEM cell edges)"),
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
  bool to_heights = false;
  for (const std::string& kv : args.values("-to"))
    to_heights |= EQUALN(kv.c_str(), "RPC_DEM=", 8) || EQUALN(kv.c_str(), "RPC_HEIGHT=", 11);
  if (!dem && !height && !to_heights)
    throw UsageError("give --dem DEM or --height H (or -to RPC_DEM=DEM / -to RPC_HEIGHT=H)");
  if (dem) o.heights.dem_path = *dem;
  if (height) o.heights.constant = *height;
  if (args.value("--dem-interpolation") == std::optional<std::string>("cubic"))
    o.heights.dem.interpolation = rfm::DemInterpolation::Cubic;
  if (const auto f = args.number("--fallback-height")) o.heights.dem.fallback_height = *f;
  const std::vector<std::string> config = args.values("--config");
  for (std::size_t i = 0; i + 1 < config.size(); i += 2)
    CPLSetConfigOption(config[i].c_str(), config[i + 1].c_str());
  const std::vector<double> ts = args.numbers("-ts");
  if (!ts.empty()) {
    for (double v : ts)
      if (!(v >= 0 && v <= 1e6 && v == std::floor(v)))
        throw UsageError("-ts expects two integers >= 0");
    o.size = std::array<int, 2>{static_cast<int>(ts[0]), static_cast<int>(ts[1])};
  }
  o.extent_srs = args.value("-te_srs").value_or("");
  o.target_aligned = args.flag("-tap");
  o.output_type = args.value("-ot").value_or("");
  o.src_nodata = args.value("-srcnodata").value_or("");
  o.dst_nodata = args.value("-dstnodata").value_or("");
  o.dst_alpha = args.flag("-dstalpha");
  o.copy_metadata = !args.flag("-nomd");
  o.no_src_alpha = args.flag("-nosrcalpha");
  if (const auto wm = args.number("-wm")) {
    if (!(*wm > 0)) throw UsageError("-wm expects a positive amount of memory");
    o.warp_memory = *wm;
  }
  o.transformer_options = args.values("-to");
  o.vrt_plugin_transformer = args.flag("--vrt-plugin");
  o.vrt_relative_dem = args.flag("--vrt-relative-dem");
  o.target_srs = args.value("-t_srs").value_or("EPSG:4326");
  o.resampling = args.value("-r").value_or("near");
  o.format = args.value("-of").value_or("GTiff");
  o.creation_options = args.values("-co");
  o.warp_options = args.values("-wo");
  o.multi = args.flag("-multi");
  o.overwrite = args.flag("-overwrite");
  if (const auto et = args.number("-et")) o.max_error = *et;
  if (args.flag("--terrain-approx") && args.flag("--no-terrain-approx"))
    throw UsageError("give --terrain-approx or --no-terrain-approx, not both");
  o.terrain_approx = !args.flag("--no-terrain-approx");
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
  if (json) std::printf("%s\n", rfm::ortho_result_json(r, o.output_path).c_str());
  return 0;
}

}  // namespace
}  // namespace rfm::cli

RFM_REGISTER_COMMAND(ortho, "ortho", "orthorectify an image with its RFM and a DEM or height",
                     {&rfm::cli::ortho_spec, &rfm::cli::run_ortho});
