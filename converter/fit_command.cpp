// `rfm fit`: an RFM from a rigorous sensor model by the terrain-independent
// scheme (Gong & Zhang 2003): control points on an image grid x height
// layers, check points on a denser offset grid, the fit of one variant (or
// all nine for the accuracy tables), the model written to every -o.
#include <cpl_progress.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "arguments.hpp"
#include "commands.hpp"
#include "error_output.hpp"
#include "fit_gcps.hpp"
#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/readers/frame_camera_readers.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm::cli {
namespace {

const char* const kUsage =
    "Usage: rfm fit --model MODEL -o OUT [-o OUT2 ...] [--model-format F] [--interior FILE]\n"
    "               [--grid 10x10] [--layers 5] [--height-range MIN MAX | --dem DEM]\n"
    "               [--check-grid 18x18] [--check-dem DEM]\n"
    "               [--order 1|2|3] [--denominator separate|common|none]\n"
    "               [--regularization none|auto|VALUE] [--all-variants] [--inverse]\n"
    "               [--pixel-size-mm MM] [--report FILE.json] [--json] [--quiet] [--overwrite]\n"
    "       rfm fit --gcps GCPS -o OUT ...   (from GCPs: rfm fit --gcps --help)\n"
    "\n"
    "Fits a Rational Function Model to a rigorous sensor model (frame camera, linear\n"
    "pushbroom or DLT; JSON, docs/rigorous-model-json.md) by the terrain-independent\n"
    "scheme of Gong & Zhang (2003): control points on a G x G image grid intersected\n"
    "with L height layers, check points on a denser grid offset from it (at DEM heights\n"
    "with --dem/--check-dem, otherwise between the layers).\n"
    "\n"
    "  --model FILE         the rigorous model: rfm JSON (docs/rigorous-model-json.md), or\n"
    "                       vendor/photogrammetry metadata (docs/sensor-metadata.md):\n"
    "                       DigitalGlobe XML, Pleiades PHR DIMAP v1, SPOT5 METADATA.DIM,\n"
    "                       SPOT6/7 DIMAP v2, CNES location grid, OpenSfM/ODM\n"
    "                       reconstruction.json, orthority exterior CSV/GeoJSON\n"
    "  --model-format F     auto (default), json, dg-xml, phr-dimap, spot5-dimap,\n"
    "                       dimap-v2, location-grid, opensfm\n"
    "  --interior FILE      with an orthority exterior file: its interior parameters\n"
    "                       (orthority YAML or OpenSfM cameras)\n"
    "  -o, --output FILE    output model; the format follows the name: .RPB, _RPC.TXT\n"
    "                       (or _rpc.txt), .json. Repeatable. A file with several\n"
    "                       images gives one RPC per image: put {name} in FILE\n"
    "                       (and in --report), e.g. -o out/{name}.RPB\n"
    "  --grid GxG           control grid (default 10x10)\n"
    "  --layers L           height layers (default 5)\n"
    "  --height-range MIN MAX  ellipsoidal heights of the layers, metres\n"
    "  --dem DEM            height range from the DEM under the footprint; check heights\n"
    "  --check-grid GxG     check grid (default 2 (G - 1) per side)\n"
    "  --check-dem DEM      check-point heights from this DEM\n"
    "  --order N            polynomial order 1, 2 or 3 (default 3)\n"
    "  --denominator D      separate (p2 != p4, default), common (p2 = p4) or none\n"
    "  --regularization R   none, auto (default: lambda by GCV, raised if a denominator\n"
    "                       would change sign) or a fixed lambda >= 0\n"
    "  --all-variants       also fit the other eight variants for the report (Tables 2-5)\n"
    "  --inverse            also fit the image -> ground form (eq. 4); stored in .json\n"
    "                       outputs as the start of the exact inverse\n"
    "  --pixel-size-mm MM   pixel size for the report in mm (default: from the model)\n"
    "  --report FILE.json   write the accuracy report as JSON\n"
    "  --json               print the report as JSON instead of text\n"
    "  --quiet              no progress\n"
    "  --overwrite          replace existing outputs\n"
    "\n"
    "ERR_RAND of the written model is the check-point RMS per horizontal axis (metres).\n";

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

// Takes "--height-range MIN MAX" out of the arguments (two values).
std::optional<HeightRange> take_height_range(std::vector<std::string>& args) {
  std::optional<HeightRange> range;
  for (std::size_t i = 0; i < args.size();) {
    if (args[i] != "--height-range") {
      ++i;
      continue;
    }
    if (range) throw UsageError("--height-range given more than once");
    if (i + 2 >= args.size()) throw UsageError("--height-range expects two values, MIN MAX");
    HeightRange r;
    r.min = parse_number(args[i + 1], "--height-range MIN");
    r.max = parse_number(args[i + 2], "--height-range MAX");
    if (r.max < r.min)
      throw UsageError("--height-range expects MIN <= MAX, got " + args[i + 1] + " " + args[i + 2]);
    range = r;
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + 3));
  }
  return range;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::optional<double> model_pixel_size_mm(const SensorModel& model) {
  if (auto* f = dynamic_cast<const FrameCamera*>(&model)) return f->interior().pixel_size_mm;
  if (auto* p = dynamic_cast<const LinearPushbroom*>(&model)) return p->interior().pixel_size_mm;
  return std::nullopt;
}

// The ground box the control points span: the model's validity domain.
GroundBox control_box(const FitPoints& pts, const Normalization& n) {
  GroundBox b{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const FitPoint& p : pts) {
    const double lon = n.lon_off + wrapped_longitude_difference(p.lon, n.lon_off);
    b.min_lon = std::min(b.min_lon, lon);
    b.max_lon = std::max(b.max_lon, lon);
    b.min_lat = std::min(b.min_lat, p.lat);
    b.max_lat = std::max(b.max_lat, p.lat);
    b.min_height = std::min(b.min_height, p.height);
    b.max_height = std::max(b.max_height, p.height);
  }
  return b;
}

/// Replaces every "{name}" in `pattern` by `name`.
std::string expand_name(std::string pattern, const std::string& name) {
  for (std::size_t at = pattern.find("{name}"); at != std::string::npos;
       at = pattern.find("{name}", at + name.size()))
    pattern.replace(at, 6, name);
  return pattern;
}

/// What one fit needs besides the sensor model: the parsed options.
struct FitJob {
  FitOptions fit;
  TerrainPointOptions points;
  std::optional<HeightRange> height_range;
  std::optional<std::string> dem, check_dem;
  std::optional<double> pixel_size;
  bool all_variants = false, json = false, overwrite = false;
  bool inverse = false;  ///< also fit the image -> ground form (eq. 4)
};

/// The inverse RFM's accuracy at check points: metres east and north, from
/// the WGS84 radii at each point.
struct InverseAccuracy {
  double rms_m = 0.0, max_m = 0.0;
};
InverseAccuracy inverse_accuracy(const InverseRfmModel& inv, const FitPoints& pts) {
  InverseAccuracy a;
  double sum = 0.0;
  for (const FitPoint& p : pts) {
    const GroundPoint g = image_to_ground_direct(inv, {p.col, p.row}, p.height);
    const MetresPerDegree mpd = metres_per_degree(p.lat, p.height);
    const double dx = wrapped_longitude_difference(g.lon, p.lon) * mpd.east;
    const double dy = (g.lat - p.lat) * mpd.north;
    sum += dx * dx + dy * dy;
    a.max_m = std::max({a.max_m, std::fabs(dx), std::fabs(dy)});
  }
  if (!pts.empty()) a.rms_m = std::sqrt(sum / (2.0 * static_cast<double>(pts.size())));
  return a;
}

/// Fits one sensor model and writes its outputs; returns the JSON summary.
std::string fit_one(const SensorModel& sensor, const std::string& title, const FitJob& job,
                    const std::vector<std::string>& outputs,
                    const std::optional<std::string>& report_path, GDALProgressFunc progress,
                    void* progress_data) {
  TerrainPointOptions tp = job.points;
  if (job.height_range) tp.heights = *job.height_range;
  if (job.dem) {
    tp.heights = height_range_from_dem(sensor, *job.dem);
    tp.dem_path = *job.dem;
  }
  if (job.check_dem) tp.dem_path = *job.check_dem;
  if (!tp.heights && tp.dem_path.empty())
    throw UsageError("give the heights of the layers: --height-range MIN MAX or --dem DEM");
  if (!tp.heights) tp.heights = height_range_from_dem(sensor, tp.dem_path);

  const TerrainIndependentPoints points =
      make_terrain_independent_points(sensor, tp, progress, progress_data);

  const FitOptions& fit = job.fit;
  FitReport report;
  report.title = title;
  report.pixel_size_mm = job.pixel_size ? job.pixel_size : model_pixel_size_mm(sensor);
  RfmModel model;
  VariantReport chosen = fit_and_evaluate(points.control, points.check, fit, &model);
  if (!chosen.fitted) throw Error(ErrorKind::Numerical, title, chosen.error);
  if (job.all_variants) {
    for (const auto& [o, d] : all_fit_variants()) {
      if (o == fit.order && d == fit.denominator) {
        report.variants.push_back(chosen);
        continue;
      }
      FitOptions other = fit;
      other.order = o;
      other.denominator = d;
      report.variants.push_back(fit_and_evaluate(points.control, points.check, other));
    }
  } else {
    report.variants.push_back(chosen);
  }

  if (chosen.check && chosen.check->object_failures < chosen.check->points)
    model.err_rand = chosen.check->horizontal_rms_per_axis_m();
  std::optional<InverseAccuracy> inverse_check;
  if (job.inverse) {
    // eq. 4, fitted on the same control points: the same normalization, so
    // it is stored as the model's "inverse" (the start of the exact Newton
    // inverse; JSON only, RPB and _RPC.TXT have no place for it).
    const InverseFitResult inv = fit_inverse_rfm(points.control, fit);
    model.inverse = static_cast<const InverseRfm&>(inv.model);
    inverse_check =
        inverse_accuracy(inv.model, points.check.empty() ? points.control : points.check);
  }
  model.ground_validity = control_box(points.control, model.norm);
  model.image_validity =
      ImageBox{0.0, static_cast<double>(sensor.width()), 0.0, static_cast<double>(sensor.height())};
  for (const std::string& out : outputs) write_model(model, out, job.overwrite);

  const std::string report_json = format_fit_report_json(report);
  if (report_path) write_file_atomically(*report_path, report_json, job.overwrite);

  std::ostringstream os;
  if (job.json) {
    os << "{\n\"name\": " << json_string(title) << ",\n\"outputs\": [";
    for (std::size_t i = 0; i < outputs.size(); ++i)
      os << (i ? ", " : "") << json_string(outputs[i]);
    os << "],\n\"order\": " << fit.order << ",\n\"denominator\": \"" << to_string(fit.denominator)
       << "\",\n\"err_rand_m\": " << (model.err_rand >= 0 ? format_double(model.err_rand) : "null")
       << ",\n\"inverse_check_m\": "
       << (inverse_check ? "{\"rms\": " + format_double(inverse_check->rms_m) +
                               ", \"max\": " + format_double(inverse_check->max_m) + "}"
                         : std::string("null"))
       << ",\n\"report\": " << report_json << "}";
    // The text report lists the warnings; with --json they also go to stderr.
    for (const std::string& w : chosen.diagnostics.warnings)
      std::fprintf(stderr, "rfm fit: warning: %s: %s\n", title.c_str(), w.c_str());
  } else {
    std::fputs(format_fit_report_text(report).c_str(), stdout);
    if (inverse_check)
      std::printf(
          "\nInverse RFM (eq. 4, image + height -> ground), %s points: RMS %.3g m per "
          "axis, max %.3g m\n",
          points.check.empty() ? "control" : "check", inverse_check->rms_m, inverse_check->max_m);
    for (const std::string& out : outputs) std::printf("wrote %s\n", out.c_str());
  }
  return os.str();
}

int run_fit(const std::vector<std::string>& raw) {
  // The terrain-dependent fit from GCPs has its own options (fit_gcps.cpp).
  if (has_gcps_option(raw)) return run_fit_gcps(raw);
  std::vector<std::string> args = raw;
  FitJob job;
  job.height_range = take_height_range(args);
  Arguments a(args);
  if (a.flag({"--help", "-h"})) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const std::optional<std::string> model_path = a.value({"--model"});
  const std::optional<std::string> model_format = a.value({"--model-format"});
  const std::optional<std::string> interior = a.value({"--interior"});
  const std::vector<std::string> outputs = a.values({"-o", "--output"});
  const std::optional<std::string> grid = a.value({"--grid"});
  const std::optional<double> layers = a.number({"--layers"});
  job.dem = a.value({"--dem"});
  const std::optional<std::string> check_grid = a.value({"--check-grid"});
  job.check_dem = a.value({"--check-dem"});
  const std::optional<double> order = a.number({"--order"});
  const std::optional<std::string> denominator = a.value({"--denominator"});
  const std::optional<std::string> regularization = a.value({"--regularization"});
  job.all_variants = a.flag({"--all-variants"});
  job.inverse = a.flag({"--inverse"});
  job.pixel_size = a.number({"--pixel-size-mm"});
  const std::optional<std::string> report_path = a.value({"--report"});
  job.json = a.flag({"--json"});
  const bool quiet = a.flag({"--quiet", "-q"});
  job.overwrite = a.flag({"--overwrite"});
  const std::vector<std::string> rest = a.positionals();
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
  SensorModelFormat format = SensorModelFormat::Auto;
  try {
    if (denominator) fit.denominator = denominator_from_string(*denominator);
    if (regularization) fit.regularization = regularization_from_string(*regularization);
  } catch (const Error& e) {
    throw usage_error(flag_for_option(e.location().key), e);
  }
  if (model_format) {
    try {
      format = sensor_model_format_from_string(*model_format);
    } catch (const Error& e) {
      throw usage_error("--model-format", e);
    }
  }
  if (job.pixel_size && !(*job.pixel_size > 0.0))
    throw UsageError("--pixel-size-mm expects a positive number");
  if (grid) job.points.control_grid = parse_grid(*grid, "--grid");
  if (layers) {
    if (*layers < 1 || *layers != std::floor(*layers))
      throw UsageError("--layers expects a whole number >= 1");
    job.points.layers = static_cast<int>(*layers);
  }
  if (check_grid) job.points.check_grid = parse_grid(*check_grid, "--check-grid");
  if (!job.height_range && !job.dem && !job.check_dem)
    throw UsageError("give the heights of the layers: --height-range MIN MAX or --dem DEM");

  // One file may hold several images (OpenSfM, orthority): one fit each.
  std::vector<NamedSensorModel> models;
  if (interior) {
    for (NamedFrameCamera& c : read_orthority_frame_cameras(*model_path, *interior))
      models.push_back({c.name, std::move(c.model)});
  } else {
    models = read_sensor_models(*model_path, format);
  }
  if (models.empty()) throw Error(ErrorKind::NotAModel, *model_path, "holds no image model");
  const bool batch = models.size() > 1;
  if (batch) {
    for (const std::string& out : outputs)
      if (out.find("{name}") == std::string::npos)
        throw UsageError(*model_path + " holds " + std::to_string(models.size()) +
                         " images: put {name} in every -o (e.g. -o out/{name}.RPB) to get one "
                         "RPC per image");
    if (report_path && report_path->find("{name}") == std::string::npos)
      throw UsageError("with several images, put {name} in --report too");
  }

  // Everything that can be refused is refused before the work starts.
  auto outputs_of = [&](const std::string& name) {
    std::vector<std::string> o;
    for (const std::string& out : outputs) o.push_back(batch ? expand_name(out, name) : out);
    return o;
  };
  auto report_of = [&](const std::string& name) -> std::optional<std::string> {
    if (!report_path) return std::nullopt;
    return batch ? expand_name(*report_path, name) : *report_path;
  };
  for (const NamedSensorModel& m : models) {
    for (const std::string& out : outputs_of(m.name)) {
      format_for_destination(out);
      const std::filesystem::path folder = std::filesystem::path(out).parent_path();
      if (!folder.empty() && !std::filesystem::is_directory(folder))
        throw Error(ErrorKind::Io, out,
                    "the folder " + folder.string() + " does not exist; create it first");
      if (!job.overwrite && std::filesystem::exists(out))
        throw Error(ErrorKind::Io, ErrorLocation(out).with_option("overwrite"),
                    "the output exists; refusing to replace it");
    }
    const std::optional<std::string> rp = report_of(m.name);
    if (rp && !job.overwrite && std::filesystem::exists(*rp))
      throw Error(ErrorKind::Io, ErrorLocation(*rp).with_option("overwrite"),
                  "the report exists; refusing to replace it");
  }

  const bool progress = !quiet && !job.json;
  std::vector<std::string> summaries;
  const double count = static_cast<double>(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    const NamedSensorModel& m = models[i];
    void* scaled = progress ? GDALCreateScaledProgress(static_cast<double>(i) / count,
                                                       static_cast<double>(i + 1) / count,
                                                       GDALTermProgress, nullptr)
                            : nullptr;
    const std::string title = batch ? m.name : *model_path;
    summaries.push_back(fit_one(*m.model, title, job, outputs_of(m.name), report_of(m.name),
                                progress ? GDALScaledProgress : nullptr, scaled));
    if (scaled) GDALDestroyScaledProgress(scaled);
  }
  if (job.json) {
    if (!batch) {
      std::printf("%s\n", summaries.front().c_str());
    } else {
      std::printf("[\n");
      for (std::size_t i = 0; i < summaries.size(); ++i)
        std::printf("%s%s\n", summaries[i].c_str(), i + 1 < summaries.size() ? "," : "");
      std::printf("]\n");
    }
  }
  return 0;
}

}  // namespace

RFM_REGISTER_COMMAND(fit, "fit", "fit an RFM to a rigorous sensor model or to GCPs (--gcps)",
                     &run_fit);

}  // namespace rfm::cli
