// The job of `rfm fit --model` as a library call, as GDAL keeps gdalwarp's
// job in gdalwarp_lib.cpp: read the rigorous model(s) of a file, make the
// terrain-independent control and check points (Gong & Zhang 2003, section
// 3), fit the chosen variant (and the other eight for Tables 2-5), the
// inverse form (eq. 4) when asked, finish each model (fitted_model_finish.hpp)
// and write it to every output. A front end parses its options into
// SensorFitOptions, calls run_sensor_fit and prints the result.
#pragma once

#include <cpl_progress.h>

#include <optional>
#include <string>
#include <vector>

#include "rfm/fit/fit_report.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
#include "rfm/terrain/dem.hpp"

namespace rfm {

struct SensorFitOptions {
  /// The rigorous model: any file read_sensor_models reads, or an orthority
  /// exterior file when `interior` is given.
  std::string model_path;
  SensorModelFormat model_format = SensorModelFormat::Auto;
  /// The interior parameters of an orthority exterior file (orthority YAML
  /// or OpenSfM cameras).
  std::optional<std::string> interior;
  /// The report's title for a file with one image (a batch uses the image
  /// names); empty: model_path. A front end reading standard input into a
  /// temporary file names it here.
  std::string title;

  int control_grid = 10;  ///< G: G x G image points per layer
  int layers = 5;         ///< L height layers
  int check_grid = 0;     ///< Gc x Gc check points; 0: 2 (G - 1)
  /// The heights of the layers (ellipsoidal, metres). Give this, `dem` or
  /// `check_dem`, and not both this and `dem`.
  std::optional<HeightRange> height_range;
  /// The layers span this DEM under the footprint; the check points lie on it.
  std::optional<std::string> dem;
  /// The check points lie on this DEM (instead of `dem`).
  std::optional<std::string> check_dem;
  DemOptions dem_options;  ///< how rfm::Dem reads `dem` and `check_dem`

  FitOptions fit;             ///< the variant written
  bool all_variants = false;  ///< also fit the other eight for the report
  bool inverse = false;       ///< also fit eq. 4, stored in .json outputs
  /// Pixel size for the report's millimetre columns; default: the model's.
  std::optional<double> pixel_size_mm;

  /// Model outputs, the format from the name (.RPB, _RPC.TXT, .json). A
  /// file with several images needs "{name}" in each (and in report_path).
  /// None: the models are only returned.
  std::vector<std::string> outputs;
  std::optional<std::string> report_path;  ///< the accuracy report as JSON
  bool overwrite = false;

  /// Progress over the whole job (several images share it); may be null.
  GDALProgressFunc progress = nullptr;
  void* progress_data = nullptr;
};

/// The inverse RFM's accuracy (metres east and north from the WGS84 radii at
/// each point) at the check points, or the control points without them.
struct InverseAccuracy {
  double rms_m = 0.0, max_m = 0.0;
  bool at_check_points = true;
};

/// The fit of one image.
struct SensorFitImage {
  std::string name;         ///< the image's name in its file
  std::string title;        ///< the report's title: the name in a batch, else the model path
  RfmModel model;           ///< finished and written
  VariantReport chosen;     ///< the written variant on control and check points
  FitReport report;         ///< the chosen variant (and the others with all_variants)
  std::string report_json;  ///< format_fit_report_json(report)
  std::optional<InverseAccuracy> inverse_check;
  std::vector<std::string> outputs;        ///< the model files written
  std::optional<std::string> report_path;  ///< the report written
};

struct SensorFitResult {
  std::vector<SensorFitImage> images;  ///< in the order of the file
  bool batch = false;                  ///< the file held several images
  std::vector<std::string> written;    ///< every file written, in order
  /// The warnings of the written variants, each "title: warning".
  std::vector<std::string> warnings;
};

/// Runs the job. Refuses before any work (rfm::Error of kind Usage for
/// contradictory or missing options; otherwise naming the file) missing
/// heights, several images without "{name}" in the outputs, an output name
/// that implies no format, a missing output folder and an existing output
/// without `overwrite`. Other errors name the model or the DEM.
SensorFitResult run_sensor_fit(const SensorFitOptions& options);

}  // namespace rfm
