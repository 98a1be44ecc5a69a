#include "rfm/fit/image_correction_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "rfm/fit/fitted_model_finish.hpp"
#include "rfm/model/image_correction.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/util/number_text.hpp"

namespace rfm {

const char* to_string(ImageCorrectionMode m) {
  switch (m) {
    case ImageCorrectionMode::None:
      return "none";
    case ImageCorrectionMode::Distortion:
      return "distortion";
    case ImageCorrectionMode::Grid:
      return "grid";
    case ImageCorrectionMode::Auto:
      return "auto";
  }
  return "auto";
}

ImageCorrectionMode image_correction_mode_from_string(const std::string& s) {
  for (ImageCorrectionMode m : {ImageCorrectionMode::None, ImageCorrectionMode::Distortion,
                                ImageCorrectionMode::Grid, ImageCorrectionMode::Auto})
    if (s == to_string(m)) return m;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("SensorFitOptions.image_correction"),
              "expected none, distortion, grid or auto, found '" + s + "'");
}

ImageCorrectionMode resolve_image_correction(ImageCorrectionMode mode, const SensorModel& sensor) {
  if (mode != ImageCorrectionMode::Auto) return mode;
  if (const auto* f = dynamic_cast<const FrameCamera*>(&sensor))
    return f->interior().distortion.is_zero() ? ImageCorrectionMode::None
                                              : ImageCorrectionMode::Distortion;
  const std::string type = sensor.type();
  if (type == "orbital_pushbroom" || type == "location_grid") return ImageCorrectionMode::Grid;
  return ImageCorrectionMode::None;
}

CorrectionAccuracy correction_accuracy(const RfmModel& model, const FitPoints& points) {
  CorrectionAccuracy a;
  double sr = 0.0, sc = 0.0;
  for (const FitPoint& p : points) {
    const ImagePoint q = ground_to_corrected_image(model, {p.lon, p.lat, p.height});
    const double dr = q.row - p.row, dc = q.col - p.col;
    if (!std::isfinite(dr) || !std::isfinite(dc)) {
      a.max_px = std::numeric_limits<double>::infinity();
      continue;
    }
    sr += dr * dr;
    sc += dc * dc;
    a.row_px.max = std::max(a.row_px.max, std::fabs(dr));
    a.col_px.max = std::max(a.col_px.max, std::fabs(dc));
    a.max_px = std::max(a.max_px, std::hypot(dr, dc));
    ++a.points;
  }
  if (a.points) {
    a.row_px.rms = std::sqrt(sr / static_cast<double>(a.points));
    a.col_px.rms = std::sqrt(sc / static_cast<double>(a.points));
  }
  return a;
}

namespace {

// ---- distortion: carried over from the camera, the RFM fitted to the ideal
// central projection.

// The camera's distortion in the image-space form (brown_conrady_distortion.hpp):
// GDAL col = W/2 + x/p, row = H/2 - y/p, so the principal point is
// (W/2 + x0/p, H/2 - y0/p) (minus 0.5 for RPC00B pixels), the scale f/p, and
// p1 changes sign with the y axis (row down).
BrownConradyDistortion image_space_distortion(const FrameCamera& camera) {
  const InteriorOrientation& io = camera.interior();
  const double p = io.pixel_size_mm;
  BrownConradyDistortion d;
  d.principal_col = camera.width() / 2.0 + io.x0_mm / p - kRpcToGdalPixelShift;
  d.principal_row = camera.height() / 2.0 - io.y0_mm / p - kRpcToGdalPixelShift;
  d.scale_col = d.scale_row = io.focal_length_mm / p;
  d.k1 = io.distortion.k1;
  d.k2 = io.distortion.k2;
  d.k3 = io.distortion.k3;
  d.p1 = -io.distortion.p1;
  d.p2 = io.distortion.p2;
  return d;
}

FitPoints undistorted(const FitPoints& points, const BrownConradyDistortion& d) {
  FitPoints out = points;
  for (FitPoint& p : out) {
    double r = 0.0, c = 0.0;
    if (!d.undistort(p.row - kRpcToGdalPixelShift, p.col - kRpcToGdalPixelShift, r, c))
      throw Error(ErrorKind::Numerical, {},
                  "the lens distortion cannot be inverted at image point (" + format_double(p.col) +
                      ", " + format_double(p.row) + ")");
    p.row = r + kRpcToGdalPixelShift;
    p.col = c + kRpcToGdalPixelShift;
  }
  return out;
}

void fit_distortion(const FrameCamera& camera, const TerrainIndependentPoints& points,
                    const FitOptions& fit, bool with_inverse, ImageCorrectionResult& r) {
  const BrownConradyDistortion d = image_space_distortion(camera);
  const FitPoints control = undistorted(points.control, d);
  const FitPoints check = undistorted(points.check, d);
  RfmModel model;
  const VariantReport v = fit_and_evaluate(control, check, fit, &model);
  if (!v.fitted) throw *v.failure;
  if (with_inverse) r.inverse = fit_inverse_rfm(control, fit).inverse;
  r.err_rand = err_rand_from_check(v.check);
  model.distortion = d;
  r.model = std::move(model);
  r.applied = ImageCorrectionMode::Distortion;
}

// ---- grid: fitted to the residuals of the RFM.

// Residuals (rigorous - model, RPC00B pixels) on an image grid at heights.
// Sample points of the rigorous model: an image grid at heights, with their
// ground positions (computed once, shared by both passes).
struct SamplePoints {
  int rows = 0, cols = 0;  // samples per axis
  std::vector<double> row_at, col_at;
  std::vector<std::vector<GroundPoint>> at_height;  // row-major per height
};

SamplePoints sample_points(const SensorModel& sensor, int rows, int cols, double offset,
                           const std::vector<double>& heights) {
  SamplePoints s;
  s.rows = rows;
  s.cols = cols;
  const double w = sensor.width(), h = sensor.height();
  // offset 0: edges included; 0.5: cell centres.
  auto at = [&](int i, int n, double size) {
    return offset == 0.0 ? size * i / (n - 1.0) : size * (i + offset) / n;
  };
  for (int i = 0; i < rows; ++i) s.row_at.push_back(at(i, rows, h));
  for (int j = 0; j < cols; ++j) s.col_at.push_back(at(j, cols, w));
  for (double height : heights) {
    std::vector<CartesianPoint> ground;
    ground.reserve(static_cast<std::size_t>(rows) * cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j)
        ground.push_back(sensor.image_to_ground({s.col_at[j], s.row_at[i]}, height));
    s.at_height.push_back(to_wgs84_geographic(sensor.crs(), ground));
  }
  return s;
}

// Residuals (rigorous - model, RPC00B pixels) at the sample points.
struct ResidualSamples {
  int rows = 0, cols = 0;
  std::vector<double> row_at, col_at;
  /// Per height, per sample (row-major): the residual and the model's
  /// (corrected) position, where the grid is evaluated.
  struct Sample {
    double dr, dc, qr, qc;
  };
  std::vector<std::vector<Sample>> at_height;
};

ResidualSamples residual_samples(const SamplePoints& p, const RfmModel& model) {
  ResidualSamples s;
  s.rows = p.rows;
  s.cols = p.cols;
  s.row_at = p.row_at;
  s.col_at = p.col_at;
  for (const std::vector<GroundPoint>& geo : p.at_height) {
    std::vector<ResidualSamples::Sample> layer;
    layer.reserve(geo.size());
    for (int i = 0; i < p.rows; ++i)
      for (int j = 0; j < p.cols; ++j) {
        const ImagePoint q = ground_to_corrected_image(
            model, geo[static_cast<std::size_t>(i) * p.cols + static_cast<std::size_t>(j)]);
        if (!std::isfinite(q.col) || !std::isfinite(q.row))
          throw Error(ErrorKind::Numerical, {},
                      "the fitted RFM fails at image point (" + format_double(p.col_at[j]) + ", " +
                          format_double(p.row_at[i]) + ")");
        layer.push_back({p.row_at[i] - q.row, p.col_at[j] - q.col, q.row - kRpcToGdalPixelShift,
                         q.col - kRpcToGdalPixelShift});
      }
    s.at_height.push_back(std::move(layer));
  }
  return s;
}

// The lattice of `segments` B-spline segments over an axis of `size` pixels
// (RPC00B: -0.5 .. size - 0.5); 0 segments: one node (constant along it).
struct Axis {
  double origin = 0.0, spacing = 1.0;
  int nodes = 1;
};
Axis axis_lattice(int segments, double size) {
  Axis a;
  if (segments == 0) {
    a.spacing = size;
    return a;
  }
  a.spacing = size / segments;
  a.origin = -kRpcToGdalPixelShift - a.spacing;
  a.nodes = segments + 3;
  return a;
}

// The least-squares operator (B^T B + lambda I)^-1 B^T of an axis' basis at
// the sample positions (RPC00B pixels).
Eigen::MatrixXd axis_operator(const Axis& a, const std::vector<double>& at_gdal) {
  const int n = static_cast<int>(at_gdal.size());
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, a.nodes);
  for (int i = 0; i < n; ++i) {
    int idx[4];
    double wt[4];
    CorrectionGrid::axis_weights((at_gdal[i] - kRpcToGdalPixelShift - a.origin) / a.spacing,
                                 a.nodes, idx, wt);
    for (int k = 0; k < 4; ++k) b(i, idx[k]) += wt[k];
  }
  Eigen::MatrixXd n_mat = b.transpose() * b;
  // A light ridge for nodes the samples barely reach.
  n_mat.diagonal().array() += 1e-9 * std::max(1.0, n_mat.diagonal().maxCoeff());
  return n_mat.ldlt().solve(b.transpose());
}

// One axis' lattice and least-squares operator.
struct AxisFit {
  Axis axis;
  Eigen::MatrixXd op;
};
AxisFit axis_fit(int segments, double size, const std::vector<double>& at_gdal) {
  AxisFit f;
  f.axis = axis_lattice(segments, size);
  f.op = axis_operator(f.axis, at_gdal);
  return f;
}

// The samples' residuals averaged over the heights (rows x cols): least
// squares over every height = least squares to the mean residual, the basis
// depending on the image position only.
struct MeanResiduals {
  Eigen::MatrixXd row, col;
};
MeanResiduals mean_residuals(const ResidualSamples& s) {
  MeanResiduals m{Eigen::MatrixXd::Zero(s.rows, s.cols), Eigen::MatrixXd::Zero(s.rows, s.cols)};
  for (const auto& layer : s.at_height)
    for (int i = 0; i < s.rows; ++i)
      for (int j = 0; j < s.cols; ++j) {
        const auto& v = layer[static_cast<std::size_t>(i) * s.cols + static_cast<std::size_t>(j)];
        m.row(i, j) += v.dr;
        m.col(i, j) += v.dc;
      }
  m.row /= static_cast<double>(s.at_height.size());
  m.col /= static_cast<double>(s.at_height.size());
  return m;
}

CorrectionGrid fit_grid(const MeanResiduals& m, const AxisFit& rows, const AxisFit& cols) {
  const Eigen::MatrixXd xr = rows.op * m.row * cols.op.transpose();
  const Eigen::MatrixXd xc = rows.op * m.col * cols.op.transpose();
  CorrectionGrid g;
  g.row_origin = rows.axis.origin;
  g.row_spacing = rows.axis.spacing;
  g.rows = rows.axis.nodes;
  g.col_origin = cols.axis.origin;
  g.col_spacing = cols.axis.spacing;
  g.cols = cols.axis.nodes;
  g.d_row.resize(static_cast<std::size_t>(g.rows) * g.cols);
  g.d_col.resize(g.d_row.size());
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) {
      g.d_row[static_cast<std::size_t>(i) * g.cols + j] = xr(i, j);
      g.d_col[static_cast<std::size_t>(i) * g.cols + j] = xc(i, j);
    }
  return g;
}

// Largest Euclidean residual left at the samples by a grid (none: nullptr).
double max_left(const ResidualSamples& s, const CorrectionGrid* g) {
  double worst = 0.0;
  for (const auto& layer : s.at_height)
    for (const auto& v : layer) {
      double dr = 0.0, dc = 0.0;
      if (g) g->displacement(v.qr, v.qc, dr, dc);
      worst = std::max(worst, std::hypot(v.dr - dr, v.dc - dc));
    }
  return worst;
}

// Heights between adjacent layers (one layer: itself) for the check samples.
std::vector<double> between(const std::vector<double>& layers) {
  if (layers.size() < 2) return layers;
  std::vector<double> h;
  for (std::size_t i = 0; i + 1 < layers.size(); ++i)
    h.push_back(0.5 * (layers[i] + layers[i + 1]));
  return h;
}

// The grid chosen for the residuals of `model`, with the largest residual
// left at the check samples (and without any grid).
struct GridChoice {
  std::optional<CorrectionGrid> grid;
  double check_max = 0.0, plain_max = 0.0;
};

// The samples of the grid fit and of its resolution choice.
struct GridSamples {
  SamplePoints fit, check;
};

GridSamples grid_samples(const SensorModel& sensor, const std::vector<double>& layers) {
  // Dense enough for a node every 16 rows and 128 columns, at most 1537 x 49;
  // the layers' lowest, middle and highest heights. The check samples lie
  // half a cell off, at the heights between the layers.
  const double w = sensor.width(), h = sensor.height();
  const int rows = std::clamp(static_cast<int>(h / 16.0) + 1, 16, 1537);
  const int cols = std::clamp(static_cast<int>(w / 128.0) + 1, 8, 49);
  std::vector<double> fit_heights = {layers.front()};
  if (layers.size() > 2) fit_heights.push_back(layers[layers.size() / 2]);
  if (layers.size() > 1) fit_heights.push_back(layers.back());
  GridSamples g;
  g.fit = sample_points(sensor, rows, cols, 0.0, fit_heights);
  g.check = sample_points(sensor, rows / 2, std::max(4, cols / 2), 0.5, between(layers));
  return g;
}

GridChoice choose_grid(const SensorModel& sensor, const GridSamples& points,
                       const RfmModel& model) {
  const double w = sensor.width(), h = sensor.height();
  const int rows = points.fit.rows, cols = points.fit.cols;
  const ResidualSamples samples = residual_samples(points.fit, model);
  const ResidualSamples check = residual_samples(points.check, model);

  GridChoice choice;
  choice.plain_max = max_left(check, nullptr);
  const MeanResiduals mean = mean_residuals(samples);
  std::vector<AxisFit> row_fits, col_fits;
  for (int rs = 1; rs * 3 <= rows; rs *= 2) row_fits.push_back(axis_fit(rs, h, samples.row_at));
  for (int cs = 0; cs == 0 || cs * 3 <= cols; cs = cs == 0 ? 1 : cs * 2)
    col_fits.push_back(axis_fit(cs, w, samples.col_at));
  struct Candidate {
    CorrectionGrid grid;
    double check_max;
    std::size_t nodes;
  };
  std::vector<Candidate> candidates;
  for (const AxisFit& c : col_fits)
    for (const AxisFit& k : row_fits) {
      CorrectionGrid g = fit_grid(mean, k, c);
      if (!(g.slope_bound() < 0.5)) continue;
      const double left = max_left(check, &g);
      const std::size_t nodes = static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols);
      candidates.push_back({std::move(g), left, nodes});
    }
  if (candidates.empty()) return choice;
  double best = std::numeric_limits<double>::infinity();
  for (const Candidate& c : candidates) best = std::min(best, c.check_max);
  // The smallest grid within 5% (or 1e-4 px) of the best at the check samples.
  const Candidate* chosen = nullptr;
  for (const Candidate& c : candidates)
    if (c.check_max <= best * 1.05 + 1e-4 && (!chosen || c.nodes < chosen->nodes)) chosen = &c;
  choice.grid = chosen->grid;
  choice.check_max = chosen->check_max;
  return choice;
}

// Points with the grid's displacement taken out of their image positions:
// what the RFM under the grid should give.
FitPoints without_grid(const FitPoints& points, const CorrectionGrid& grid) {
  RfmModel only;
  only.correction_grid = grid;
  FitPoints out = points;
  for (FitPoint& p : out) {
    double r = 0.0, c = 0.0;
    if (rfm_from_image_pixel(only, p.row - kRpcToGdalPixelShift, p.col - kRpcToGdalPixelShift, r,
                             c)) {
      p.row = r + kRpcToGdalPixelShift;
      p.col = c + kRpcToGdalPixelShift;
    }
  }
  return out;
}

void fit_residual_grid(const SensorModel& sensor, const TerrainIndependentPoints& points,
                       const FitOptions& fit, const RfmModel& plain, bool asked, bool with_inverse,
                       ImageCorrectionResult& r) {
  const GridSamples samples = grid_samples(sensor, points.layer_heights);
  const GridChoice first = choose_grid(sensor, samples, plain);
  if (!first.grid) {
    r.note = "no correction grid fits the residuals smoothly enough";
    return;
  }
  // Auto adds a grid only where it pays: 10% less at the check samples.
  const double needed = asked ? first.plain_max : 0.9 * first.plain_max;
  if (!(first.check_max < needed)) {
    r.note = "a correction grid does not improve the check points (plain max " +
             format_double(first.plain_max) + " px, with the grid " +
             format_double(first.check_max) + " px): none is added";
    return;
  }
  RfmModel model = plain;
  model.correction_grid = first.grid;
  // The plain RFM has absorbed part of what the grid carries: a second pass
  // refits the RFM to the points without the grid's displacement, then the
  // grid to the new RFM's residuals (each solved alone, as the paper
  // advises); kept when it leaves less at the check samples.
  const FitPoints control = without_grid(points.control, *first.grid);
  const FitPoints check = without_grid(points.check, *first.grid);
  RfmModel refit;
  const VariantReport v = fit_and_evaluate(control, check, fit, &refit);
  bool second_pass = false;
  if (v.fitted) {
    const GridChoice second = choose_grid(sensor, samples, refit);
    if (second.grid && second.check_max < first.check_max) {
      refit.correction_grid = second.grid;
      model = std::move(refit);
      second_pass = true;
      r.err_rand = err_rand_from_check(v.check);
    }
  }
  if (with_inverse)
    r.inverse = fit_inverse_rfm(second_pass ? control : points.control, fit).inverse;
  r.grid_rows = model.correction_grid->rows;
  r.grid_cols = model.correction_grid->cols;
  r.model = std::move(model);
  r.applied = ImageCorrectionMode::Grid;
}

void add_stats(nlohmann::ordered_json& j, const char* key, const CorrectionAccuracy& a) {
  j[key] = {{"points", a.points},         {"row_rms_px", a.row_px.rms},
            {"col_rms_px", a.col_px.rms}, {"row_max_px", a.row_px.max},
            {"col_max_px", a.col_px.max}, {"max_px", a.max_px}};
}

std::string stats_line(const CorrectionAccuracy& a) {
  std::ostringstream o;
  char buf[160];
  std::snprintf(buf, sizeof buf, "RMS row %.3g col %.3g, max %.3g px (%zu points)", a.row_px.rms,
                a.col_px.rms, a.max_px, a.points);
  o << buf;
  return o.str();
}

}  // namespace

ImageCorrectionResult fit_image_correction(const SensorModel& sensor,
                                           const TerrainIndependentPoints& points,
                                           const TerrainPointOptions& /*options*/,
                                           const FitOptions& fit, const RfmModel& plain,
                                           ImageCorrectionMode mode, bool with_inverse) {
  ImageCorrectionResult r;
  r.requested = mode;
  const ImageCorrectionMode resolved = resolve_image_correction(mode, sensor);
  r.plain_control = correction_accuracy(plain, points.control);
  r.plain_check = correction_accuracy(plain, points.check);
  if (resolved == ImageCorrectionMode::Distortion) {
    const auto* camera = dynamic_cast<const FrameCamera*>(&sensor);
    if (!camera || camera->interior().distortion.is_zero())
      throw Error(ErrorKind::Unsupported,
                  ErrorLocation().with_option("SensorFitOptions.image_correction"),
                  std::string("a distortion correction needs a frame camera with lens "
                              "distortion; this model is a ") +
                      sensor.type() + (camera ? " without distortion" : ""));
    fit_distortion(*camera, points, fit, with_inverse, r);
  } else if (resolved == ImageCorrectionMode::Grid) {
    fit_residual_grid(sensor, points, fit, plain, mode == ImageCorrectionMode::Grid, with_inverse,
                      r);
  } else if (mode == ImageCorrectionMode::Auto) {
    r.note = "no image-space correction for a " + std::string(sensor.type()) + " model";
  }
  if (r.applied != ImageCorrectionMode::None) {
    r.corrected_control = correction_accuracy(r.model, points.control);
    r.corrected_check = correction_accuracy(r.model, points.check);
  }
  return r;
}

std::string format_image_correction_text(const ImageCorrectionResult& r) {
  std::ostringstream o;
  o << "Image-space correction (" << to_string(r.requested) << "): ";
  if (r.applied == ImageCorrectionMode::None) {
    o << "none" << (r.note.empty() ? "" : "; " + r.note) << "\n";
    return o.str();
  }
  if (r.applied == ImageCorrectionMode::Distortion)
    o << "the camera's lens distortion, carried over exactly; the RFM fitted to the ideal "
         "central projection\n";
  else
    o << "a correction grid of " << r.grid_rows << " x " << r.grid_cols
      << " nodes fitted to the RFM's residuals"
      << (r.grid_cols == 1 ? " (a function of the row only)" : "") << "\n";
  o << "  plain RFM      control: " << stats_line(r.plain_control) << "\n";
  o << "                 check:   " << stats_line(r.plain_check) << "\n";
  o << "  corrected RFM  control: " << stats_line(r.corrected_control) << "\n";
  o << "                 check:   " << stats_line(r.corrected_check) << "\n";
  return o.str();
}

std::string format_image_correction_json(const ImageCorrectionResult& r) {
  nlohmann::ordered_json j;
  j["requested"] = to_string(r.requested);
  j["applied"] = to_string(r.applied);
  add_stats(j, "plain_control", r.plain_control);
  add_stats(j, "plain_check", r.plain_check);
  if (r.applied != ImageCorrectionMode::None) {
    add_stats(j, "corrected_control", r.corrected_control);
    add_stats(j, "corrected_check", r.corrected_check);
  }
  if (r.applied == ImageCorrectionMode::Grid) j["grid_nodes"] = {r.grid_rows, r.grid_cols};
  if (!r.note.empty()) j["note"] = r.note;
  return j.dump(2);
}

}  // namespace rfm
