#include "rfm/fit/sensor_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "fit/output_checks.hpp"
#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/denominator_poles.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/readers/frame_camera_readers.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/metres_per_degree.hpp"

namespace rfm {
namespace {

// Contradictory or missing options, named by their field of SensorFitOptions.
[[noreturn]] void usage_error(const char* field, const std::string& message) {
  throw Error(ErrorKind::Usage,
              ErrorLocation().with_option(std::string("SensorFitOptions.") + field), message);
}

void require_complete_options(const SensorFitOptions& o) {
  if (o.model_path.empty()) usage_error("model_path", "a model is required");
  if (o.height_range && o.dem)
    usage_error("height_range", "give either a height range or a DEM for the layers, not both");
  if (!o.height_range && !o.dem && !o.check_dem)
    usage_error("height_range",
                "give the heights of the layers: a height range (min, max) or a DEM");
}

// One file may hold several images (OpenSfM, orthority): one fit each.
std::vector<NamedSensorModel> read_models(const SensorFitOptions& o) {
  std::vector<NamedSensorModel> models;
  if (o.interior) {
    for (NamedFrameCamera& c : read_orthority_frame_cameras(o.model_path, *o.interior))
      models.push_back({c.name, std::move(c.model)});
  } else {
    models = read_sensor_models(o.model_path, o.model_format);
  }
  if (models.empty()) throw Error(ErrorKind::NotAModel, o.model_path, "holds no image model");
  return models;
}

void require_name_placeholders(const SensorFitOptions& o, std::size_t images) {
  for (const std::string& out : o.outputs)
    if (out.find("{name}") == std::string::npos)
      usage_error("outputs", o.model_path + " holds " + std::to_string(images) +
                                 " images: put {name} in every output (e.g. out/{name}.RPB) to "
                                 "get one RPC per image");
  if (o.report_path && o.report_path->find("{name}") == std::string::npos)
    usage_error("report_path", "with several images, put {name} in the report path too");
}

/// Replaces every "{name}" in `pattern` by `name`.
std::string expand_name(std::string pattern, const std::string& name) {
  for (std::size_t at = pattern.find("{name}"); at != std::string::npos;
       at = pattern.find("{name}", at + name.size()))
    pattern.replace(at, 6, name);
  return pattern;
}

// The files of one image.
struct ImageFiles {
  std::vector<std::string> outputs;
  std::optional<std::string> report;
};
ImageFiles files_of(const SensorFitOptions& o, const std::string& name, bool batch) {
  ImageFiles f;
  for (const std::string& out : o.outputs)
    f.outputs.push_back(batch ? expand_name(out, name) : out);
  if (o.report_path) f.report = batch ? expand_name(*o.report_path, name) : *o.report_path;
  return f;
}

void require_writable_files(const SensorFitOptions& o, const ImageFiles& f, bool overwrite) {
  detail::require_distinct_outputs({{o.model_path, "the sensor model"},
                                    {o.interior.value_or(""), "the interior orientation"},
                                    {o.dem.value_or(""), "the DEM"},
                                    {o.check_dem.value_or(""), "the check DEM"}},
                                   f.outputs, f.report);
  for (const std::string& out : f.outputs) detail::require_writable_model_output(out, overwrite);
  if (f.report) detail::require_writable_report(*f.report, overwrite);
}

// The layers' range and the check heights: --height-range, or the DEM under
// the footprint; check points on --check-dem, else on --dem.
TerrainPointOptions point_options(const SensorFitOptions& o, const SensorModel& sensor) {
  TerrainPointOptions tp;
  tp.control_grid = o.control_grid;
  tp.layers = o.layers;
  tp.check_grid = o.check_grid;
  tp.dem = o.dem_options;
  if (o.height_range) tp.heights = *o.height_range;
  if (o.dem) {
    tp.heights = height_range_from_dem(sensor, *o.dem, o.dem_options);
    tp.dem_path = *o.dem;
  }
  if (o.check_dem) tp.dem_path = *o.check_dem;
  if (!tp.heights) tp.heights = height_range_from_dem(sensor, tp.dem_path, o.dem_options);
  return tp;
}

std::optional<double> model_pixel_size_mm(const SensorModel& model) {
  if (auto* f = dynamic_cast<const FrameCamera*>(&model)) return f->interior().pixel_size_mm;
  if (auto* p = dynamic_cast<const LinearPushbroom*>(&model)) return p->interior().pixel_size_mm;
  return std::nullopt;
}

// The chosen variant into `image` (model and report row), then the other
// eight for the report when asked, in the order of the paper's tables.
void fit_variants(const TerrainIndependentPoints& points, const SensorFitOptions& o,
                  SensorFitImage& image) {
  const FitOptions& fit = o.fit;
  image.chosen = fit_and_evaluate(points.control, points.check, fit, &image.model);
  if (!image.chosen.fitted) {
    const Error& e = *image.chosen.failure;
    throw e.restated(e.location().with_file(image.title), e.message());
  }
  if (!o.all_variants) {
    image.report.variants.push_back(image.chosen);
    return;
  }
  for (const auto& [order, denominator] : all_fit_variants()) {
    if (order == fit.order && denominator == fit.denominator) {
      image.report.variants.push_back(image.chosen);
      continue;
    }
    FitOptions other = fit;
    other.order = order;
    other.denominator = denominator;
    image.report.variants.push_back(fit_and_evaluate(points.control, points.check, other));
  }
}

InverseAccuracy inverse_accuracy(const InverseFitResult& inv, const FitPoints& pts) {
  InverseAccuracy a;
  double sum = 0.0;
  for (const FitPoint& p : pts) {
    const GroundPoint g = evaluate_inverse_rfm(inv.inverse, inv.norm, {p.col, p.row}, p.height);
    const MetresPerDegree mpd = metres_per_degree(p.lat, p.height);
    const double dx = wrapped_longitude_difference(g.lon, p.lon) * mpd.east;
    const double dy = (g.lat - p.lat) * mpd.north;
    sum += dx * dx + dy * dy;
    a.max_m = std::max({a.max_m, std::fabs(dx), std::fabs(dy)});
  }
  if (!pts.empty()) a.rms_m = std::sqrt(sum / (2.0 * static_cast<double>(pts.size())));
  return a;
}

// eq. 4, fitted on the same control points: the same normalization, so it
// is stored as the model's "inverse" (the start of the exact Newton inverse;
// JSON only, RPB and _RPC.TXT have no place for it).
void fit_inverse(const TerrainIndependentPoints& points, const FitOptions& fit,
                 SensorFitImage& image) {
  const InverseFitResult inv = fit_inverse_rfm(points.control, fit);
  image.model.inverse = inv.inverse;
  const bool at_check = !points.check.empty();
  image.inverse_check = inverse_accuracy(inv, at_check ? points.check : points.control);
  image.inverse_check->at_check_points = at_check;
}

SensorFitImage fit_image(const SensorModel& sensor, const std::string& name,
                         const std::string& title, const SensorFitOptions& o,
                         const ImageFiles& files, GDALProgressFunc progress, void* progress_data) {
  SensorFitImage image;
  image.name = name;
  image.title = title;
  const TerrainIndependentPoints points =
      make_terrain_independent_points(sensor, point_options(o, sensor), progress, progress_data);
  image.report.title = title;
  image.report.pixel_size_mm = o.pixel_size_mm ? o.pixel_size_mm : model_pixel_size_mm(sensor);
  fit_variants(points, o, image);
  image.correction = fit_image_correction(sensor, points, point_options(o, sensor), o.fit,
                                          image.model, o.image_correction, o.inverse);
  if (image.correction.applied != ImageCorrectionMode::None)
    image.corrected_model = image.correction.model;
  if (o.inverse) fit_inverse(points, o.fit, image);

  FittedModelFinish finish;
  finish.fitted_points = &points.control;
  finish.image_validity =
      ImageBox{0.0, static_cast<double>(sensor.width()), 0.0, static_cast<double>(sensor.height())};
  finish.err_rand = err_rand_from_check(image.chosen.check);
  finish_fitted_model(image.model, finish);
  if (image.corrected_model) {
    image.corrected_model->inverse = image.correction.inverse;
    finish.err_rand =
        image.correction.err_rand >= 0.0 ? image.correction.err_rand : finish.err_rand;
    finish_fitted_model(*image.corrected_model, finish);
  }

  // Formats that cannot hold the correction get the plain RFM (the report
  // states its error); .json gets the corrected model.
  const auto written_to = [&](const std::string& out) -> const RfmModel& {
    const bool json = format_for_destination(out) == ModelFormat::Json;
    return json && image.corrected_model ? *image.corrected_model : image.model;
  };
  if (!o.allow_poles)
    for (const std::string& out : files.outputs) require_no_pole(written_to(out), out);
  for (const std::string& out : files.outputs) write_model(written_to(out), out, o.overwrite);
  image.outputs = files.outputs;
  image.report_json = format_fit_report_json(image.report);
  if (files.report) write_file_atomically(*files.report, image.report_json, o.overwrite);
  image.report_path = files.report;
  return image;
}

}  // namespace

SensorFitResult run_sensor_fit(const SensorFitOptions& o) {
  require_complete_options(o);
  const std::vector<NamedSensorModel> models = read_models(o);
  SensorFitResult result;
  result.batch = models.size() > 1;
  if (result.batch) require_name_placeholders(o, models.size());
  // Everything that can be refused is refused before the work starts.
  for (const NamedSensorModel& m : models)
    require_writable_files(o, files_of(o, m.name, result.batch), o.overwrite);

  const double count = static_cast<double>(models.size());
  for (std::size_t i = 0; i < models.size(); ++i) {
    const NamedSensorModel& m = models[i];
    void* scaled = o.progress ? GDALCreateScaledProgress(static_cast<double>(i) / count,
                                                         static_cast<double>(i + 1) / count,
                                                         o.progress, o.progress_data)
                              : nullptr;
    struct ScaledProgressCloser {
      void* p;
      ~ScaledProgressCloser() {
        if (p) GDALDestroyScaledProgress(p);
      }
    } closer{scaled};
    const std::string title = result.batch ? m.name : (o.title.empty() ? o.model_path : o.title);
    result.images.push_back(fit_image(*m.model, m.name, title, o, files_of(o, m.name, result.batch),
                                      o.progress ? GDALScaledProgress : nullptr, scaled));
    const SensorFitImage& image = result.images.back();
    result.written.insert(result.written.end(), image.outputs.begin(), image.outputs.end());
    if (image.report_path) result.written.push_back(*image.report_path);
    for (const std::string& w : image.chosen.diagnostics.warnings)
      result.warnings.push_back(title + ": " + w);
    if (image.corrected_model)
      for (const std::string& out : image.outputs)
        if (format_for_destination(out) != ModelFormat::Json) {
          char errors[128];
          std::snprintf(
              errors, sizeof errors, "check points: max %.3g px; with the correction %.3g",
              image.correction.plain_check.max_px, image.correction.corrected_check.max_px);
          result.warnings.push_back(title + ": " + out + " holds the plain RFM (" + errors +
                                    " px): this format cannot hold the image-space correction; "
                                    "write .json for it");
        }
  }
  return result;
}

}  // namespace rfm
