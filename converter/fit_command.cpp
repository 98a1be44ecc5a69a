// `rfm fit`: an RFM from a rigorous sensor model by the terrain-independent
// scheme (Gong & Zhang 2003): control points on an image grid x height
// layers, check points on a denser offset grid, the fit of one variant (or
// all nine for the accuracy tables), the model written to every -o. The job
// is the library's (rfm/fit/sensor_fit.hpp); this file parses and prints.
#include <cpl_progress.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "error_output.hpp"
#include "fit_gcps.hpp"
#include "option_table.hpp"
#include "rfm/fit/fit_job_json.hpp"
#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/sensor_fit.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "standard_input.hpp"

namespace rfm::cli {
namespace {

const CommandSpec& fit_spec() {
  static const CommandSpec spec{
      "fit",
      {"--model MODEL -o OUT [-o OUT2 ...] [--model-format F] [--interior FILE]",
       "        [--grid 10x10] [--layers 5] [--height-range MIN MAX | --dem DEM]",
       "        [--check-grid 18x18] [--check-dem DEM]",
       "        [--order 1|2|3] [--denominator separate|common|none]",
       "        [--regularization none|auto|VALUE] [--all-variants] [--inverse]",
       "        [--pixel-size-mm MM] [--report FILE.json] [--json] [-q] [-overwrite]",
       "--gcps GCPS -o OUT ...   (from GCPs: rfm fit --gcps --help)"},
      "Fits a Rational Function Model to a rigorous sensor model (frame camera, linear\n"
      "pushbroom or DLT; JSON, docs/rigorous-model-json.md) by the terrain-independent\n"
      "scheme of Gong & Zhang (2003): control points on a G x G image grid intersected\n"
      "with L height layers, check points on a denser grid offset from it (at DEM heights\n"
      "with --dem/--check-dem, otherwise between the layers).",
      {{"Options",
        {text({"--model"}, "FILE",
              "the rigorous model: rfm JSON (docs/rigorous-model-json.md), or "
              "vendor/photogrammetry metadata (docs/sensor-metadata.md): DigitalGlobe XML, "
              "Pleiades PHR DIMAP v1, SPOT5 METADATA.DIM, SPOT6/7 DIMAP v2, CNES location grid, "
              "OpenSfM/ODM reconstruction.json, orthority exterior CSV/GeoJSON; '-' reads it "
              "from standard input"),
         choice({"--model-format"}, "F",
                {"auto", "json", "dg-xml", "phr-dimap", "spot5-dimap", "dimap-v2", "location-grid",
                 "opensfm"},
                "auto (default), json, dg-xml, phr-dimap, spot5-dimap, dimap-v2, location-grid, "
                "opensfm"),
         text({"--interior"}, "FILE",
              "with an orthority exterior file: its interior parameters (orthority YAML or "
              "OpenSfM cameras)"),
         repeated(text({"-o", "--output"}, "FILE",
                       "output model; the format follows the name: .RPB, _RPC.TXT (or _rpc.txt), "
                       ".json. Repeatable. A file with several images gives one RPC per image: "
                       "put {name} in FILE (and in --report), e.g. -o out/{name}.RPB")),
         text({"--grid"}, "GxG", "control grid (default 10x10)"),
         number({"--layers"}, "L", "height layers (default 5)"),
         numbers({"--height-range"}, "MIN MAX", 2, "ellipsoidal heights of the layers, metres"),
         text({"--dem"}, "DEM", "height range from the DEM under the footprint; check heights"),
         text({"--check-grid"}, "GxG", "check grid (default 2 (G - 1) per side)"),
         text({"--check-dem"}, "DEM", "check-point heights from this DEM"),
         number({"--order"}, "N", "polynomial order 1, 2 or 3 (default 3)"),
         choice({"--denominator"}, "D", {"separate", "common", "none"},
                "separate (p2 != p4, default), common (p2 = p4) or none"),
         text({"--regularization"}, "R",
              "none, auto (default: lambda by GCV, raised if a denominator would change sign) "
              "or a fixed lambda >= 0"),
         flag({"--all-variants"}, "also fit the other eight variants for the report (Tables 2-5)"),
         flag({"--inverse"},
              "also fit the image -> ground form (eq. 4); stored in .json outputs as the start "
              "of the exact inverse"),
         number({"--pixel-size-mm"}, "MM",
                "pixel size for the report in mm (default: from the model)"),
         text({"--report"}, "FILE.json", "write the accuracy report as JSON"),
         flag({"--json"}, "print the report as JSON instead of text (and no progress bar)"),
         flag({"-q", "--quiet"},
              "no progress bar and no report: only errors, warnings (stderr) and --json"),
         flag({"-overwrite", "--overwrite"}, "replace existing outputs")}}},
      "ERR_RAND of the written model is the check-point RMS per horizontal axis (metres)."};
  return spec;
}

int parse_grid(const std::string& text, const char* option) {
  // "10", "10x10": the grid is square.
  const std::size_t x = text.find_first_of("xX");
  const std::string a = x == std::string::npos ? text : text.substr(0, x);
  const std::string b = x == std::string::npos ? text : text.substr(x + 1);
  const double n = parse_number(a, option);
  const double m = parse_number(b, option);
  if (n != m)
    throw UsageError(std::string(option) + " expects a square grid such as 10x10, got '" + text +
                     "'");
  if (n < 1 || n > 100000 || n != std::floor(n))
    throw UsageError(std::string(option) + " expects a whole number of points per side, got '" +
                     text + "'");
  return static_cast<int>(n);
}

void print_json(const SensorFitResult& result) {
  print_fit_warnings(result.warnings);
  if (!result.batch) {
    std::printf("%s\n", sensor_fit_image_json(result.images.front()).c_str());
    return;
  }
  std::printf("[\n");
  for (std::size_t i = 0; i < result.images.size(); ++i)
    std::printf("%s%s\n", sensor_fit_image_json(result.images[i]).c_str(),
                i + 1 < result.images.size() ? "," : "");
  std::printf("]\n");
}

void print_text(const SensorFitResult& result) {
  for (const SensorFitImage& image : result.images) {
    std::fputs(format_fit_report_text(image.report).c_str(), stdout);
    if (image.inverse_check)
      std::printf(
          "\nInverse RFM (eq. 4, image + height -> ground), %s points: RMS %.3g m per "
          "axis, max %.3g m\n",
          image.inverse_check->at_check_points ? "check" : "control", image.inverse_check->rms_m,
          image.inverse_check->max_m);
    for (const std::string& out : image.outputs) std::printf("wrote %s\n", out.c_str());
  }
}

int run_fit(const ParsedArgs& a) {
  SensorFitOptions job;
  if (a.given("--height-range")) {
    const std::vector<double> r = a.numbers("--height-range");
    if (r[1] < r[0])
      throw UsageError("--height-range expects MIN <= MAX, got " + format_double(r[0]) + " " +
                       format_double(r[1]));
    job.height_range = HeightRange{r[0], r[1]};
  }
  const std::optional<std::string> model_path = a.value("--model");
  const std::optional<std::string> model_format = a.value("--model-format");
  const std::optional<std::string> interior = a.value("--interior");
  const std::vector<std::string> outputs = a.values("-o");
  const std::optional<std::string> grid = a.value("--grid");
  const std::optional<double> layers = a.number("--layers");
  job.dem = a.value("--dem");
  const std::optional<std::string> check_grid = a.value("--check-grid");
  job.check_dem = a.value("--check-dem");
  const std::optional<double> order = a.number("--order");
  const std::optional<std::string> denominator = a.value("--denominator");
  const std::optional<std::string> regularization = a.value("--regularization");
  job.all_variants = a.flag("--all-variants");
  job.inverse = a.flag("--inverse");
  job.pixel_size_mm = a.number("--pixel-size-mm");
  const std::optional<std::string> report_path = a.value("--report");
  const bool json = a.flag("--json");
  const bool quiet = a.flag("--quiet");
  job.overwrite = a.flag("--overwrite");
  const std::vector<std::string>& rest = a.positionals();
  if (!rest.empty()) throw UsageError("unexpected argument '" + rest.front() + "'");
  if (!model_path) throw UsageError("--model MODEL is required");
  if (outputs.empty()) throw UsageError("at least one -o OUTPUT is required");
  if (job.height_range && job.dem)
    throw UsageError("give either --height-range or --dem for the layers, not both");
  if (interior && model_format)
    throw UsageError("--interior goes with an orthority exterior file; drop --model-format");

  FitOptions& fit = job.fit;
  if (order) {
    if (*order != 1 && *order != 2 && *order != 3)
      throw UsageError("--order expects 1, 2 or 3, got " + format_double(*order));
    fit.order = static_cast<int>(*order);
  }
  if (denominator) fit.denominator = denominator_from_string(*denominator);
  try {
    if (regularization) fit.regularization = regularization_from_string(*regularization);
  } catch (const Error& e) {
    throw usage_error("--regularization", e);
  }
  const SensorModelFormat format =
      model_format ? sensor_model_format_from_string(*model_format) : SensorModelFormat::Auto;
  if (job.pixel_size_mm && !(*job.pixel_size_mm > 0.0))
    throw UsageError("--pixel-size-mm expects a positive number");
  if (grid) job.control_grid = parse_grid(*grid, "--grid");
  if (layers) {
    if (*layers < 1 || *layers != std::floor(*layers))
      throw UsageError("--layers expects a whole number >= 1");
    job.layers = static_cast<int>(*layers);
  }
  if (check_grid) job.check_grid = parse_grid(*check_grid, "--check-grid");
  if (!job.height_range && !job.dem && !job.check_dem)
    throw UsageError("give the heights of the layers: --height-range MIN MAX or --dem DEM");

  job.model_path = input_path(*model_path, StandardInputKind::Sensor, "--model");
  job.title = display_name(job.model_path);
  job.model_format = format;
  job.interior = interior;
  job.outputs = outputs;
  job.report_path = report_path;
  if (!quiet && !json) job.progress = GDALTermProgress;
  const SensorFitResult result = run_sensor_fit(job);

  if (json)
    print_json(result);
  else if (quiet)
    print_fit_warnings(result.warnings);
  else
    print_text(result);
  return 0;
}

}  // namespace

// --gcps selects the fit to GCPs (fit_gcps.cpp), with its own options.
RFM_REGISTER_COMMAND(fit, "fit", "fit an RFM to a rigorous sensor model or to GCPs (--gcps)",
                     {&fit_gcps_spec, &run_fit_gcps, "--gcps"}, {&fit_spec, &run_fit});

}  // namespace rfm::cli
