// Writes the project's rigorous-model samples (samples/README.md) into a
// folder, deterministically: the same bytes on every run.
//   rfm_make_samples [OUTPUT_DIR]     (default: the source samples/ folder)
#include <gdal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/sensors/dlt_camera.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/error.hpp"
#include "sample_dem.hpp"

namespace {

using namespace rfm;
using rfm::samples::write_dem;

constexpr double kPi = 3.14159265358979323846;

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw Error(ErrorKind::Io, path, "cannot write");
  std::printf("wrote %s\n", path.c_str());
}

double gauss(double x, double y, double cx, double cy, double s) {
  return std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * s * s));
}

// Smooth synthetic terrain on [-1, 1]^2: a summit and a valley near the
// centre (so the extremes lie inside every footprint) and gentle
// undulations; rescaled so that the grid spans exactly [lo, hi].
std::vector<float> terrain(int nx, int ny, double lo, double hi) {
  std::vector<double> raw(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = -1.0 + 2.0 * (i + 0.5) / nx, y = 1.0 - 2.0 * (j + 0.5) / ny;
      raw[static_cast<std::size_t>(j) * nx + i] =
          gauss(x, y, -0.15, 0.12, 0.22) - gauss(x, y, 0.18, -0.12, 0.22) +
          0.12 * std::sin(3.1 * x + 0.4) * std::cos(2.3 * y - 0.2) + 0.05 * std::sin(7.0 * x * y);
    }
  const auto [mn, mx] = std::minmax_element(raw.begin(), raw.end());
  const double a = *mn, b = *mx;
  std::vector<float> out(raw.size());
  for (std::size_t k = 0; k < raw.size(); ++k)
    out[k] = static_cast<float>(lo + (hi - lo) * (raw[k] - a) / (b - a));
  // The float rounding must keep the exact extremes.
  out[static_cast<std::size_t>(mn - raw.begin())] = static_cast<float>(lo);
  out[static_cast<std::size_t>(mx - raw.begin())] = static_cast<float>(hi);
  return out;
}

Matrix3 multiply(const Matrix3& a, const Matrix3& b) {
  Matrix3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return c;
}

// Rotation by `angle` (rad) about the unit axis k (Rodrigues).
Matrix3 axis_rotation(const std::array<double, 3>& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), v = 1.0 - c;
  return {{{c + k[0] * k[0] * v, k[0] * k[1] * v - k[2] * s, k[0] * k[2] * v + k[1] * s},
           {k[1] * k[0] * v + k[2] * s, c + k[1] * k[1] * v, k[1] * k[2] * v - k[0] * s},
           {k[2] * k[0] * v - k[1] * s, k[2] * k[1] * v + k[0] * s, c + k[2] * k[2] * v}}};
}

// omega, phi, kappa (degrees) of R = Rx(omega) Ry(phi) Rz(kappa).
std::array<double, 3> omega_phi_kappa(const Matrix3& r) {
  return {std::atan2(-r[1][2], r[2][2]) * 180.0 / kPi, std::asin(r[0][2]) * 180.0 / kPi,
          std::atan2(-r[0][1], r[0][0]) * 180.0 / kPi};
}

std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

void print_footprint(const SensorModel& m, double h) {
  std::vector<CartesianPoint> corners;
  for (const ImagePoint& ip :
       {ImagePoint{0, 0}, ImagePoint{double(m.width()), 0},
        ImagePoint{double(m.width()), double(m.height())}, ImagePoint{0, double(m.height())},
        ImagePoint{0.5 * m.width(), 0.5 * m.height()}})
    corners.push_back(m.image_to_ground(ip, h));
  const auto geo = to_wgs84_geographic(m.crs(), corners);
  std::printf("  footprint at %.0f m (UL, UR, LR, LL, centre):", h);
  for (std::size_t i = 0; i < corners.size(); ++i)
    std::printf(" (%.3f %.3f | %.6f %.6f)", corners[i].x, corners[i].y, geo[i].lon, geo[i].lat);
  std::printf("\n");
}

// Writes MODEL as rigorous-model JSON with its DESCRIPTION, then prints its
// footprint at each of `heights`.
void write_sample(const std::string& path, const SensorModel& model, const std::string& description,
                  std::initializer_list<double> heights) {
  write_text(path, format_rigorous_model(model, description));
  for (const double h : heights) print_footprint(model, h);
}

void aerial(const std::string& dir) {
  const CartesianCrs crs = resolve_cartesian_crs("EPSG:32650", "aerial");
  // 1:2750 with f = 152 mm: 418 m above the mean terrain (800 m).
  InteriorOrientation film;
  film.focal_length_mm = 152.0;
  film.pixel_size_mm = 0.025;  // a 23 cm film frame scanned at 25 um
  film.x0_mm = 0.008;
  film.y0_mm = -0.012;
  ExteriorOrientation eo;
  eo.position = {400000.0, 3270000.0, 800.0 + 418.0};
  eo.angles_deg = {0.8, -1.2, 12.0};
  eo.convention = AngleConvention::OmegaPhiKappa;
  const FrameCamera frame(crs, 9200, 9200, film, eo);
  write_sample(dir + "/aerial_frame.json", frame,
               "Gong & Zhang (2003) aerial case: 152 mm film camera at 1:2750 (418 m above "
               "the 800 m mean terrain), 23 cm frame scanned at 25 um, over 300 m of relief "
               "(DEM aerial_dem.tif); UTM 50N near 29.556 N 115.968 E (Lushan, Jiangxi). "
               "Synthetic.",
               {650.0, 950.0});

  // The same camera as 11 DLT parameters (eq. 8) in the same CRS.
  const Matrix3& r = frame.rotation();
  const CartesianPoint& s = eo.position;
  const double k = film.focal_length_mm / film.pixel_size_mm;
  const double ac = 0.5 * frame.width() + film.x0_mm / film.pixel_size_mm;
  const double ar = 0.5 * frame.height() - film.y0_mm / film.pixel_size_mm;
  const std::array<double, 3> c1{r[0][0], r[1][0], r[2][0]}, c2{r[0][1], r[1][1], r[2][1]},
      c3{r[0][2], r[1][2], r[2][2]};
  auto dot_s = [&](const std::array<double, 3>& c) { return c[0] * s.x + c[1] * s.y + c[2] * s.z; };
  const double d0 = -dot_s(c3);
  DltParameters l{};
  for (int i = 0; i < 3; ++i) {
    l[static_cast<std::size_t>(i)] = (ac * c3[i] - k * c1[i]) / d0;
    l[static_cast<std::size_t>(4 + i)] = (ar * c3[i] + k * c2[i]) / d0;
    l[static_cast<std::size_t>(8 + i)] = c3[i] / d0;
  }
  l[3] = (-ac * dot_s(c3) + k * dot_s(c1)) / d0;
  l[7] = (-ar * dot_s(c3) - k * dot_s(c2)) / d0;
  const DltCamera dlt(crs, 9200, 9200, l);
  write_sample(dir + "/aerial_dlt.json", dlt,
               "The camera of aerial_frame.json as a DLT (eq. 8): col, row "
               "(GDAL convention) from UTM 50N X, Y, Z. Synthetic.",
               {});

  // A digital frame with strong lens distortion (about 100 px at the corners).
  InteriorOrientation digital;
  digital.focal_length_mm = 24.0;
  digital.pixel_size_mm = 0.006;  // 6000 x 4000, 36 x 24 mm
  digital.x0_mm = 0.05;
  digital.y0_mm = -0.03;
  digital.distortion = {-0.05, 0.01, -0.001, 2e-4, -1e-4};
  ExteriorOrientation eo2;
  eo2.position = {400020.0, 3269980.0, 800.0 + 420.0};
  eo2.angles_deg = {2.0, -1.5, 33.0};
  eo2.convention = AngleConvention::PhiOmegaKappa;
  const FrameCamera distorted(crs, 6000, 4000, digital, eo2);
  write_sample(dir + "/aerial_distorted.json", distorted,
               "A 24 mm digital frame camera (6000 x 4000, 6 um) with strong Brown "
               "distortion, 420 m above the 800 m mean terrain, over the same 300 m of "
               "relief (DEM aerial_dem.tif); UTM 50N. Synthetic.",
               {650.0, 950.0});

  // DEM: 1400 m x 1400 m at 7 m, heights 650..950 m (ellipsoidal).
  const int n = 200;
  write_dem(dir + "/aerial_dem.tif", "EPSG:32650", 400000.0 - 700.0, 3270000.0 + 700.0, 7.0, 7.0, n,
            n, terrain(n, n, 650.0, 950.0));
}

void spot(const std::string& dir) {
  const CartesianCrs crs = resolve_cartesian_crs("EPSG:4978", "spot");
  // Sub-satellite point at t = 0 and the satellite 832 km above it; a
  // descending sun-synchronous pass, heading 190 degrees (no Earth rotation).
  const double lat = 46.1 * kPi / 180.0, lon = 3.45 * kPi / 180.0, heading = 190.0 * kPi / 180.0;
  const CartesianPoint sat = from_wgs84_geographic(crs, {{3.45, 46.1, 832000.0}})[0];
  const std::array<double, 3> east{-std::sin(lon), std::cos(lon), 0.0};
  const std::array<double, 3> north{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon),
                                    std::cos(lat)};
  const std::array<double, 3> up{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                                 std::sin(lat)};
  std::array<double, 3> along{};
  for (int i = 0; i < 3; ++i) along[i] = std::cos(heading) * north[i] + std::sin(heading) * east[i];
  // Camera axes: x across track (east, so that columns run west to east),
  // y against the flight (rows run forward in time), z up.
  const std::array<double, 3> across = cross(up, along);
  const Matrix3 body{{{across[0], -along[0], up[0]},
                      {across[1], -along[1], up[1]},
                      {across[2], -along[2], up[2]}}};
  // Rolled -20 degrees about y: looks 20 degrees off nadir, to the east.
  const Matrix3 r0 =
      multiply(body, rotation_from_angles({0.0, -20.0, 0.0}, AngleConvention::OmegaPhiKappa));
  // Circular orbit speed at this radius, 1.5 ms per row.
  const double radius = std::sqrt(sat.x * sat.x + sat.y * sat.y + sat.z * sat.z);
  const double speed = std::sqrt(3.986004418e14 / radius), row_time = 1.5e-3;
  const double step = speed * row_time;  // metres per row
  PushbroomMotion motion;
  motion.position_rate = {step * along[0], step * along[1], step * along[2]};
  motion.reference_row = 3000.0;
  // The attitude follows the orbit (stays nadir-referenced): it turns by
  // step / radius per row about up x along. The linear model takes the mean
  // rate of the angles over the 6000 rows.
  const std::array<double, 3> axis = cross(up, along);
  auto angles_at = [&](double t) {
    return omega_phi_kappa(multiply(axis_rotation(axis, t * step / radius), r0));
  };
  ExteriorOrientation eo;
  eo.position = sat;
  eo.angles_deg = angles_at(0.0);
  eo.convention = AngleConvention::OmegaPhiKappa;
  const auto a_first = angles_at(-3000.0), a_last = angles_at(3000.0);
  for (int i = 0; i < 3; ++i) motion.angles_rate_deg[i] = (a_last[i] - a_first[i]) / 6000.0;
  InteriorOrientation io;
  io.focal_length_mm = 1082.0;
  io.pixel_size_mm = 0.013;
  const LinearPushbroom pb(crs, 6000, 6000, io, eo, motion);
  std::printf("spot: speed %.3f m/s, %.6f m/row, ground speed %.1f m/s\n", speed, step,
              speed * 6371000.0 / radius);
  write_sample(dir + "/spot_pushbroom.json", pb,
               "Gong & Zhang (2003) SPOT case: a SPOT-like linear pushbroom, 6000 x 6000 px "
               "of about 10 m, 832 km orbit, f = 1082 mm, 13 um detectors, 1.5 ms per row, "
               "rolled 20 degrees off nadir, over 3500 m of relief (DEM spot_dem.tif), "
               "geocentric EPSG:4978, western Alps. Synthetic; Earth rotation ignored.",
               {500.0, 4000.0});

  // DEM in WGS84 longitude/latitude around the footprint (0.05 degree margin).
  double lon0 = 1e9, lon1 = -1e9, lat0 = 1e9, lat1 = -1e9;
  for (double h : {500.0, 4000.0})
    for (int j = 0; j <= 10; ++j)
      for (int i = 0; i <= 10; ++i) {
        const CartesianPoint g = pb.image_to_ground({600.0 * i, 600.0 * j}, h);
        const GroundPoint geo = to_wgs84_geographic(crs, {g})[0];
        lon0 = std::min(lon0, geo.lon), lon1 = std::max(lon1, geo.lon);
        lat0 = std::min(lat0, geo.lat), lat1 = std::max(lat1, geo.lat);
      }
  // Round the box outwards to 0.01 degree so that the file does not depend on
  // the last bits of the footprint.
  lon0 = std::floor((lon0 - 0.05) * 100.0) / 100.0, lon1 = std::ceil((lon1 + 0.05) * 100.0) / 100.0;
  lat0 = std::floor((lat0 - 0.05) * 100.0) / 100.0, lat1 = std::ceil((lat1 + 0.05) * 100.0) / 100.0;
  const int n = 200;
  std::printf("spot DEM: lon %.2f..%.2f lat %.2f..%.2f\n", lon0, lon1, lat0, lat1);
  write_dem(dir + "/spot_dem.tif", "EPSG:4326", lon0, lat1, (lon1 - lon0) / n, (lat1 - lat0) / n, n,
            n, terrain(n, n, 500.0, 4000.0));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : RFM_SAMPLES_DIR;
  try {
    GDALAllRegister();
    aerial(dir);
    spot(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rfm_make_samples: %s\n", e.what());
    return 1;
  }
  return 0;
}
