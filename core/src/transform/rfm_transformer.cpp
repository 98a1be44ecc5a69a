// RfmTransformer: heights (DEM or constant), the RFM, the image-space correction
// and the overview ratios in one image <-> ground mapping.
#include "rfm/transform/rfm_transformer.hpp"

#include <proj.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_correction.hpp"
#include "rfm/model/inverse_rfm.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename Scratch>
__attribute__((noinline)) Scratch& thread_scratch() {
  thread_local Scratch s;
  return s;
}
}  // namespace

struct RfmTransformer::GroundCrs {
  PJ_CONTEXT* ctx = nullptr;
  PJ* pj = nullptr;  // EPSG:4979 (lon, lat, h) -> ground CRS (x, y, h)
  std::mutex mutex;
  GroundCrs() : ctx(proj_context_create()) { proj_log_level(ctx, PJ_LOG_NONE); }
  ~GroundCrs() {
    if (pj) proj_destroy(pj);
    proj_context_destroy(ctx);
  }
};

void RfmTransformer::set_up_ground_crs() {
  if (model_->ground_crs.empty()) return;
  ground_ = std::make_unique<GroundCrs>();
  PJ* raw = proj_create_crs_to_crs(ground_->ctx, "EPSG:4979", model_->ground_crs.c_str(), nullptr);
  PJ* norm = raw ? proj_normalize_for_visualization(ground_->ctx, raw) : nullptr;
  if (raw) proj_destroy(raw);
  if (!norm)
    throw Error(ErrorKind::Unsupported, ErrorLocation(model_->source_path).with_key("ground_crs"),
                "PROJ cannot transform EPSG:4979 to '" + model_->ground_crs + "'");
  ground_->pj = norm;
  eval_ = *model_;
  x_off_ = model_->norm.lon_off;
  x_div_ = std::fabs(model_->norm.lon_scale);
  eval_.norm.lon_off = 0.0;
  eval_.norm.lon_scale = model_->norm.lon_scale / x_div_;
  if (eval_.ground_validity) {
    eval_.ground_validity->min_lon = (eval_.ground_validity->min_lon - x_off_) / x_div_;
    eval_.ground_validity->max_lon = (eval_.ground_validity->max_lon - x_off_) / x_div_;
  }
}

bool RfmTransformer::to_model(double lon, double lat, double h, GroundPoint& m) const {
  if (!ground_) {
    m = {lon, lat, h};
    return true;
  }
  PJ_COORD c;
  {
    std::lock_guard<std::mutex> lock(ground_->mutex);
    c = proj_trans(ground_->pj, PJ_FWD, proj_coord(lon, lat, h, 0));
  }
  if (!std::isfinite(c.xyz.x) || !std::isfinite(c.xyz.y) || c.xyz.x == HUGE_VAL) return false;
  m = {(c.xyz.x - x_off_) / x_div_, c.xyz.y, std::isfinite(c.xyz.z) ? c.xyz.z : h};
  return true;
}

bool RfmTransformer::from_model(const GroundPoint& m, GroundPoint& out) const {
  if (!ground_) {
    out = m;
    return true;
  }
  PJ_COORD c;
  {
    std::lock_guard<std::mutex> lock(ground_->mutex);
    c = proj_trans(ground_->pj, PJ_INV, proj_coord(m.lon * x_div_ + x_off_, m.lat, m.height, 0));
  }
  if (!std::isfinite(c.xyz.x) || !std::isfinite(c.xyz.y) || c.xyz.x == HUGE_VAL) return false;
  out = {c.lpz.lam, c.lpz.phi, std::isfinite(c.xyz.z) ? c.xyz.z : m.height};
  return true;
}

GroundBox RfmTransformer::lonlat_domain() const {
  const GroundBox d = model_->ground_domain();
  if (!ground_) return d;
  GroundBox b{1e300, -1e300, 1e300, -1e300, d.min_height, d.max_height};
  for (int i = 0; i <= 4; ++i)
    for (int j = 0; j <= 4; ++j) {
      if (i != 0 && i != 4 && j != 0 && j != 4) continue;  // the border
      const double x = d.min_lon + (d.max_lon - d.min_lon) * i / 4.0;
      const double y = d.min_lat + (d.max_lat - d.min_lat) * j / 4.0;
      GroundPoint g;
      if (!from_model({(x - x_off_) / x_div_, y, 0.5 * (d.min_height + d.max_height)}, g)) continue;
      b.min_lon = std::min(b.min_lon, g.lon);
      b.max_lon = std::max(b.max_lon, g.lon);
      b.min_lat = std::min(b.min_lat, g.lat);
      b.max_lat = std::max(b.max_lat, g.lat);
    }
  return b;
}

InverseResult RfmTransformer::solve_inverse(double col, double row, double height) const {
  if (model_->inverse) {
    // In the evaluators' normalization: with a ground CRS, x relative to the
    // offset (set_up_ground_crs), which the longitude wrap leaves alone.
    const RfmModel& m = eval();
    const GroundPoint start = evaluate_inverse_rfm(*m.inverse, m.norm, {col, row}, height);
    if (std::isfinite(start.lon) && std::isfinite(start.lat))
      return inverse_->solve_from({col, row}, height, start);
  }
  return inverse_->solve({col, row}, height);
}

bool RfmTransformer::intersect_by_iteration(double col, double row, GroundPoint& out) const {
  double h = 0.5 * (dem_->min_height() + dem_->max_height());
  for (int it = 0; it < 100; ++it) {
    const InverseResult r = solve_inverse(col, row, h);
    GroundPoint g;
    if (!r.ok() || !from_model(r.ground, g)) return false;
    const DemSample s = dem_->sample(g.lon, g.lat);
    if (!s.ok()) return false;
    if (std::fabs(s.height - h) <= options_.intersection.height_tolerance_m) {
      out = {g.lon, g.lat, h};
      return true;
    }
    h = s.height;
  }
  return false;
}

RfmTransformer::RfmTransformer(RfmModel model, RfmTransformerOptions options)
    : options_(std::move(options)) {
  model.validate(model.source_path);
  if (model.affine_correction && !(std::fabs(model.affine_correction->determinant()) > 0.0))
    throw Error(ErrorKind::InvalidContent,
                ErrorLocation(model.source_path).with_key("affine_correction"),
                "the affine correction is singular");
  if (!(options_.ratio_x > 0.0) || !(options_.ratio_y > 0.0) || !std::isfinite(options_.ratio_x) ||
      !std::isfinite(options_.ratio_y))
    throw Error(ErrorKind::Usage, ErrorLocation().with_option("RfmTransformerOptions.ratio_x"),
                "the overview ratios must be positive and finite");
  if (!std::isfinite(options_.heights.constant))
    throw Error(ErrorKind::Usage,
                ErrorLocation().with_option("RfmTransformerOptions.heights.constant"),
                "the constant height must be finite");
  model_ = std::make_shared<const RfmModel>(std::move(model));
  correction_ = ImageCorrectionKernel(*model_);
  set_up_ground_crs();
  inverse_ = std::make_shared<const ImageToGround>(eval(), options_.inverse);
  if (!options_.heights.dem_path.empty()) {
    dem_ = std::make_unique<Dem>(options_.heights.dem_path, options_.heights.dem);
    if (!ground_)
      intersector_ = std::make_unique<DemIntersector>(*inverse_, *dem_, options_.intersection);
  }
}

RfmTransformer::RfmTransformer(const RfmTransformer& from, double ratio_x, double ratio_y)
    : model_(from.model_),
      correction_(from.correction_),
      options_(from.options_),
      inverse_(from.inverse_) {
  options_.ratio_x *= ratio_x;
  options_.ratio_y *= ratio_y;
  set_up_ground_crs();
  if (from.dem_) {
    dem_ = from.dem_->clone();
    if (!ground_)
      intersector_ = std::make_unique<DemIntersector>(*inverse_, *dem_, options_.intersection);
  }
}

RfmTransformer::~RfmTransformer() = default;

std::unique_ptr<RfmTransformer> RfmTransformer::similar(double ratio_x, double ratio_y) const {
  if (!(ratio_x > 0.0) || !(ratio_y > 0.0) || !std::isfinite(ratio_x) || !std::isfinite(ratio_y))
    throw Error(ErrorKind::Usage, {},
                "RfmTransformer::similar: the overview ratios must be positive and finite");
  return std::unique_ptr<RfmTransformer>(new RfmTransformer(*this, ratio_x, ratio_y));
}

std::unique_ptr<RfmTransformer> RfmTransformer::clone() const {
  return std::unique_ptr<RfmTransformer>(new RfmTransformer(*this, 1.0, 1.0));
}

bool RfmTransformer::to_rfm_pixel(double pixel, double line, double& col, double& row) const {
  col = pixel * options_.ratio_x;
  row = line * options_.ratio_y;
  if (has_image_correction(*model_)) {
    // The correction works on RPC00B (centre based) pixels.
    double r = 0, c = 0;
    if (!rfm_from_image_pixel(*model_, row - kRpcToGdalPixelShift, col - kRpcToGdalPixelShift, r,
                              c))
      return false;
    row = r + kRpcToGdalPixelShift;
    col = c + kRpcToGdalPixelShift;
  }
  return std::isfinite(col) && std::isfinite(row);
}

bool RfmTransformer::from_rfm_pixel(double col, double row, double& pixel, double& line) const {
  if (correction_.active()) {
    double r = 0, c = 0;
    if (!correction_.image_from_rfm(row - kRpcToGdalPixelShift, col - kRpcToGdalPixelShift, r, c))
      return false;
    row = r + kRpcToGdalPixelShift;
    col = c + kRpcToGdalPixelShift;
  }
  pixel = col / options_.ratio_x;
  line = row / options_.ratio_y;
  return std::isfinite(pixel) && std::isfinite(line);
}

bool RfmTransformer::ground_to_image_at(double lon, double lat, double height, double& pixel,
                                        double& line) const {
  pixel = line = kNaN;
  if (!std::isfinite(lon) || !std::isfinite(lat) || !std::isfinite(height)) return false;
  GroundPoint m;
  if (!to_model(lon, lat, height, m)) return false;
  const ImagePoint p = rfm::ground_to_image(eval(), m);
  if (!std::isfinite(p.col) || !std::isfinite(p.row)) return false;
  if (!from_rfm_pixel(p.col, p.row, pixel, line)) {
    pixel = line = kNaN;
    return false;
  }
  return true;
}

bool RfmTransformer::ground_to_image(double lon, double lat, double z, double& pixel,
                                     double& line) const {
  double h = options_.heights.constant;
  if (dem_) {
    const DemSample s = dem_->sample(lon, lat);
    if (!s.ok()) {
      pixel = line = kNaN;
      return false;
    }
    h = s.height;
  }
  return ground_to_image_at(lon, lat, h + (std::isfinite(z) ? z : 0.0), pixel, line);
}

bool RfmTransformer::image_to_ground(double pixel, double line, double z, GroundPoint& out) const {
  out = {kNaN, kNaN, kNaN};
  double col = 0, row = 0;
  if (!std::isfinite(pixel) || !std::isfinite(line) || !to_rfm_pixel(pixel, line, col, row))
    return false;
  if (intersector_) {
    const IntersectionResult r = intersector_->intersect({col, row});
    if (!r.ok()) return false;
    out = r.ground;
    return true;
  }
  if (dem_) return intersect_by_iteration(col, row, out);
  const double h = options_.heights.constant + (std::isfinite(z) ? z : 0.0);
  const InverseResult r = solve_inverse(col, row, h);
  if (!r.ok()) return false;
  GroundPoint g;
  if (!from_model(r.ground, g)) return false;
  out = g;
  return true;
}

void RfmTransformer::ground_to_image_at(std::size_t n, const double* lon, const double* lat,
                                        const double* height, double* pixel, double* line,
                                        int* success) const {
  std::copy(lon, lon + n, pixel);
  std::copy(lat, lat + n, line);
  ground_to_image_batch(n, pixel, line, nullptr, height, success);
}

void RfmTransformer::ground_to_image_batch(std::size_t n, double* x, double* y, const double* z,
                                           const double* heights, int* success) const {
  // Ground -> image in one vectorized RFM evaluation per call (ground_to_image's
  // batch form: each point's value does not depend on the others). Failed
  // points go through the kernel as NaN and are masked at the end, so that the
  // per-point loops have no branches and no compaction.
  struct Scratch {
    std::vector<double> lon, lat, h, col, row, h_in;
  };
  // Bound once through a call that is not inlined: a thread_local access is
  // a call in a shared library, which the compiler would repeat per use.
  Scratch& sc = thread_scratch<Scratch>();
  if (sc.h.size() < n)
    for (auto* v : {&sc.lon, &sc.lat, &sc.h, &sc.col, &sc.row, &sc.h_in}) v->resize(n);
  double* const lon = sc.lon.data();
  double* const lat = sc.lat.data();
  double* const h = sc.h.data();
  double* const col = sc.col.data();
  double* const row = sc.row.data();
  // The DEM's heights in one batch (one lock and one PROJ call per chunk
  // when the DEM needs them); NaN where it fails.
  if (heights)
    std::copy(heights, heights + n, h);
  else if (dem_)
    dem_->sample(n, x, y, h, nullptr);
  else
    std::fill(h, h + n, options_.heights.constant);
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite = std::isfinite(x[i]) && std::isfinite(y[i]);
    const double zi = z && std::isfinite(z[i]) ? z[i] : 0.0;
    lon[i] = finite ? x[i] : kNaN;
    lat[i] = finite ? y[i] : kNaN;
    h[i] = h[i] + zi;  // NaN stays NaN
  }
  if (ground_) {
    // One lock and one PROJ call for the whole batch; heights PROJ leaves
    // non-finite pass through (to_model()).
    double* const h_in = sc.h_in.data();
    std::copy(h, h + n, h_in);
    {
      std::lock_guard<std::mutex> lock(ground_->mutex);
      proj_trans_generic(ground_->pj, PJ_FWD, lon, sizeof(double), n, lat, sizeof(double), n, h,
                         sizeof(double), n, nullptr, 0, 0);
    }
    for (std::size_t i = 0; i < n; ++i) {
      // to_model(): a failed point is HUGE_VAL or non-finite.
      const bool good = std::isfinite(lon[i]) && std::isfinite(lat[i]) && lon[i] != HUGE_VAL;
      lon[i] = good ? (lon[i] - x_off_) / x_div_ : kNaN;
      h[i] = std::isfinite(h[i]) ? h[i] : h_in[i];
    }
  }
  rfm::ground_to_image(eval(), n, lon, lat, h, col, row);
  if (correction_.active()) {
    for (std::size_t i = 0; i < n; ++i) {
      double pixel = 0, line = 0;
      const bool good = std::isfinite(h[i]) && std::isfinite(lon[i]) && std::isfinite(lat[i]) &&
                        std::isfinite(col[i]) && std::isfinite(row[i]) &&
                        from_rfm_pixel(col[i], row[i], pixel, line);
      x[i] = good ? pixel : HUGE_VAL;
      y[i] = good ? line : HUGE_VAL;
      success[i] = good;
    }
    return;
  }
  // from_rfm_pixel() without a correction: a division by the ratios.
  const double rx = options_.ratio_x, ry = options_.ratio_y;
  for (std::size_t i = 0; i < n; ++i) {
    const double pixel = col[i] / rx, line = row[i] / ry;
    const bool good = std::isfinite(h[i]) && std::isfinite(lon[i]) && std::isfinite(lat[i]) &&
                      std::isfinite(pixel) && std::isfinite(line);
    x[i] = good ? pixel : HUGE_VAL;
    y[i] = good ? line : HUGE_VAL;
    success[i] = good;
  }
}

void RfmTransformer::transform(bool dst_to_src, std::size_t n, double* x, double* y, double* z,
                               int* success) const {
  if (dst_to_src) {
    ground_to_image_batch(n, x, y, z, nullptr, success);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double zi = z ? z[i] : 0.0;
    GroundPoint g;
    const bool ok = image_to_ground(x[i], y[i], zi, g);
    x[i] = ok ? g.lon : HUGE_VAL;
    y[i] = ok ? g.lat : HUGE_VAL;
    success[i] = ok ? 1 : 0;
  }
}

}  // namespace rfm
