// Frame cameras from photogrammetry outputs (frame_camera_readers.hpp): the
// orthority NGI aerial survey (interior YAML + exterior CSV / legacy text)
// and the OpenDroneMap/OpenSfM reconstruction.json of a DJI drone. Each
// model is checked against an independent implementation of the source's
// own projection (orthority's K [R|t], OpenSfM's Brown camera in its
// topocentric frame), then an RFM fitted to it is checked at independent
// check points (<= 0.01 px).
#include "rfm/sensors/readers/frame_camera_readers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/error_message.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::message_of;

std::string ortho(const std::string& name) {
  return test::shared_data("rigorous/orthority_frame/" + name);
}

constexpr double kPi = 3.14159265358979323846;

// The largest check-point residual (px) of an RFM fitted to the model.
double fitted_check_error(const SensorModel& model, HeightRange heights, double* control_max) {
  const auto fitted = test::fit_terrain_independent(model, heights);
  const FitResult& fit = fitted.fit;
  const TerrainIndependentPoints& points = fitted.points;
  auto worst = [&](const FitPoints& pts) {
    double m = 0.0;
    for (const FitPoint& p : pts) {
      const ImagePoint q = ground_to_image(fit.model, {p.lon, p.lat, p.height});
      m = std::max(m, std::hypot(q.col - p.col, q.row - p.row));
    }
    return m;
  };
  if (control_max) *control_max = worst(points.control);
  return worst(points.check);
}

TEST(OrthorityFrameCameras, MatchOrthorityProjection) {
  const auto cams =
      read_orthority_frame_cameras(ortho("ngi_xyz_opk.csv"), ortho("ngi_int_param.yaml"));
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_EQ(cams[0].name, "3324c_2015_1004_05_0182_RGB");
  EXPECT_EQ(cams[0].model->width(), 640);
  EXPECT_EQ(cams[0].model->height(), 1152);
  EXPECT_FALSE(cams[0].model->crs().geocentric);
  // orthority: K = [[f, 0, (w-1)/2], [0, f, (h-1)/2], [0, 0, 1]] with
  // f = 120 * 640 / 92.16 px, R = Rx Ry Rz diag(1, -1, -1); pixel centres at
  // integers, so GDAL = orthority + 0.5.
  const double f = 120.0 * 640.0 / 92.16;
  for (const auto& cam : cams) {
    const auto& eo = cam.model->exterior();
    const Matrix3 r = rotation_from_angles(eo.angles_deg, AngleConvention::OmegaPhiKappa);
    for (const CartesianPoint& g :
         {CartesianPoint{eo.position.x + 300, eo.position.y - 500, 1200.0},
          CartesianPoint{eo.position.x - 900, eo.position.y + 1400, 300.0}}) {
      const double d[3] = {g.x - eo.position.x, g.y - eo.position.y, g.z - eo.position.z};
      double c[3];
      for (int i = 0; i < 3; ++i) c[i] = r[0][i] * d[0] + r[1][i] * d[1] + r[2][i] * d[2];
      c[1] = -c[1];
      c[2] = -c[2];  // OpenCV camera axes
      const double j = f * c[0] / c[2] + (640 - 1) / 2.0, i = f * c[1] / c[2] + (1152 - 1) / 2.0;
      const ImagePoint p = cam.model->ground_to_image(g);
      EXPECT_NEAR(p.col, j + 0.5, 1e-9) << cam.name;
      EXPECT_NEAR(p.row, i + 0.5, 1e-9) << cam.name;
    }
  }
  // The legacy text holds the same orientations with more digits.
  const auto legacy =
      read_orthority_frame_cameras(ortho("camera_pos_ori.txt"), ortho("ngi_int_param.yaml"),
                                   "+proj=tmerc +lon_0=25 +datum=WGS84 +units=m");
  ASSERT_EQ(legacy.size(), 4u);
  EXPECT_EQ(legacy[3].name, "3324c_2015_1004_06_0253_RGB");
  EXPECT_NEAR(legacy[3].model->exterior().position.x, cams[3].model->exterior().position.x, 1e-3);
  EXPECT_NEAR(legacy[3].model->exterior().angles_deg[2], 0.720681, 1e-12);
}

// orthority's GeoJSON exterior (WKT CRS, angles in radians) holds the same
// orientations as the CSV.
TEST(OrthorityFrameCameras, GeoJsonMatchesTheCsv) {
  const auto csv =
      read_orthority_frame_cameras(ortho("ngi_xyz_opk.csv"), ortho("ngi_int_param.yaml"));
  const auto geo =
      read_orthority_frame_cameras(ortho("ngi_ext_param.geojson"), ortho("ngi_int_param.yaml"));
  ASSERT_EQ(geo.size(), csv.size());
  for (std::size_t i = 0; i < csv.size(); ++i) {
    EXPECT_EQ(geo[i].name, csv[i].name);
    const CartesianPoint g = csv[i].model->image_to_ground({100.0, 1000.0}, 300.0);
    const ImagePoint p = geo[i].model->ground_to_image(g);
    // The CSV rounds angles to 1e-3 degree: ~0.015 px at f = 833 px.
    EXPECT_NEAR(p.col, 100.0, 0.05) << geo[i].name;
    EXPECT_NEAR(p.row, 1000.0, 0.05) << geo[i].name;
  }
}

// orthority's ODM exterior CSV (UTM 51N) with the interior from the OpenSfM
// reconstruction: the CSV comes from another georeferencing of the same
// solution (its centres sit 1.5-2.3 m east/north of the reconstruction's,
// heights agree to 3 mm), so the images agree only to ~25 px; wrong axis or
// angle conventions would put them hundreds of pixels apart.
TEST(OrthorityFrameCameras, OdmCsvWithOpenSfmInteriorMatchesTheShots) {
  const auto csv = read_orthority_frame_cameras(ortho("odm_xyz_opk.csv"),
                                                ortho("reconstruction.json"), "EPSG:32651");
  const auto shots = read_opensfm_reconstruction(ortho("reconstruction.json"));
  ASSERT_EQ(csv.size(), 4u);
  for (const auto& cam : csv) {
    const NamedFrameCamera* shot = nullptr;
    for (const auto& s : shots)
      if (s.name == cam.name) shot = &s;
    ASSERT_NE(shot, nullptr) << cam.name;
    double worst = 0.0;
    for (const ImagePoint& p :
         {ImagePoint{200, 150}, ImagePoint{684, 456}, ImagePoint{1200, 800}}) {
      const CartesianPoint ecef = shot->model->image_to_ground(p, 100.0);
      const auto geo = to_wgs84_geographic(shot->model->crs(), {ecef});
      const auto utm = from_wgs84_geographic(cam.model->crs(), geo);
      const ImagePoint q = cam.model->ground_to_image(utm[0]);
      worst = std::max(worst, std::hypot(q.col - p.col, q.row - p.row));
    }
    std::printf("ODM %s: orthority CSV vs OpenSfM shot: max %.3f px\n", cam.name.c_str(), worst);
    EXPECT_LT(worst, 40.0) << cam.name;  // measured 17-25 px
  }
}

TEST(OrthorityFrameCameras, FittedRpcReproducesEachImage) {
  const auto cams =
      read_orthority_frame_cameras(ortho("ngi_xyz_opk.csv"), ortho("ngi_int_param.yaml"));
  for (const auto& cam : cams) {
    double control = 0.0;
    const double check = fitted_check_error(*cam.model, {0.0, 1000.0}, &control);
    std::printf("NGI %s: fitted RPC control max %.2e px, check max %.2e px\n", cam.name.c_str(),
                control, check);
    EXPECT_LT(check, 0.01) << cam.name;
  }
}

TEST(OpenSfmReconstruction, MatchesOpenSfmBrownCamera) {
  const auto cams = read_opensfm_reconstruction(ortho("reconstruction.json"));
  ASSERT_EQ(cams.size(), 4u);
  const NamedFrameCamera* found = nullptr;
  for (const auto& c : cams)
    if (c.name == "100_0005_0142") found = &c;
  ASSERT_NE(found, nullptr);
  const auto& cam = *found;
  EXPECT_EQ(cam.model->width(), 1368);
  EXPECT_TRUE(cam.model->crs().geocentric);
  // OpenSfM in its topocentric frame, independently: a point 150 m in front
  // of the camera, projected by the Brown model, then moved to ECEF.
  const double rot[3] = {2.6377883686995003, 0.04659603116816312, -0.011098950252461201};
  const double tr[3] = {-74.05929513354764, -17.729274677054462, 222.56652676404326};
  const double fx = 0.6664614123723713, cx = -0.0015460447606643697, cy = 0.004751874732641298,
               k1 = -0.2640629100413887, k2 = 0.10188934223670705, p1 = 0.0007345906274317972,
               p2 = 0.0002595206713083041, k3 = -0.02581956399353581;
  const double th = std::sqrt(rot[0] * rot[0] + rot[1] * rot[1] + rot[2] * rot[2]);
  const double k[3] = {rot[0] / th, rot[1] / th, rot[2] / th};
  auto rotate = [&](const double v[3], double out[3]) {  // Rodrigues
    const double c = std::cos(th), s = std::sin(th);
    const double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    const double kxv[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2],
                           k[0] * v[1] - k[1] * v[0]};
    for (int i = 0; i < 3; ++i) out[i] = v[i] * c + kxv[i] * s + k[i] * kv * (1 - c);
  };
  const double lat = 24.680944366323203 * kPi / 180, lon = 120.9505624780138 * kPi / 180;
  const double a = 6378137.0, e2 = 6.69437999014e-3;
  const double n = a / std::sqrt(1 - e2 * std::sin(lat) * std::sin(lat));
  const double o[3] = {n * std::cos(lat) * std::cos(lon), n * std::cos(lat) * std::sin(lon),
                       n * (1 - e2) * std::sin(lat)};
  const std::array<std::array<double, 3>, 3> worlds{
      {{10.0, -20.0, 30.0}, {-60.0, -30.0, 90.0}, {-120.0, 10.0, 60.0}}};
  int checked = 0;
  for (const auto& w : worlds) {
    const double* world = w.data();
    double xc[3];
    rotate(world, xc);
    for (int i = 0; i < 3; ++i) xc[i] += tr[i];
    if (xc[2] <= 0) continue;
    ++checked;
    const double xn = xc[0] / xc[2], yn = xc[1] / xc[2], r2 = xn * xn + yn * yn;
    const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
    const double xd = xn * radial + 2 * p1 * xn * yn + p2 * (r2 + 2 * xn * xn);
    const double yd = yn * radial + p1 * (r2 + 2 * yn * yn) + 2 * p2 * xn * yn;
    const double u = fx * xd + cx, v = fx * yd + cy;  // normalized image coordinates
    const double col = u * 1368 + 1368 / 2.0, row = v * 1368 + 912 / 2.0;  // GDAL convention
    const CartesianPoint ecef{
        o[0] - std::sin(lon) * world[0] - std::sin(lat) * std::cos(lon) * world[1] +
            std::cos(lat) * std::cos(lon) * world[2],
        o[1] + std::cos(lon) * world[0] - std::sin(lat) * std::sin(lon) * world[1] +
            std::cos(lat) * std::sin(lon) * world[2],
        o[2] + std::cos(lat) * world[1] + std::sin(lat) * world[2]};
    const ImagePoint p = cam.model->ground_to_image(ecef);
    EXPECT_NEAR(p.col, col, 1e-6);
    EXPECT_NEAR(p.row, row, 1e-6);
  }
  EXPECT_GE(checked, 2);

  // The same cameras for the delivered 5472 x 3648 images: 4 times the
  // pixel coordinates of the 1368 x 912 working images.
  const auto full = read_opensfm_reconstruction(ortho("reconstruction.json"), 5472, 3648);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const CartesianPoint g = cams[i].model->image_to_ground({300.0, 700.0}, 100.0);
    const ImagePoint p = full[i].model->ground_to_image(g);
    EXPECT_NEAR(p.col, 1200.0, 1e-6);
    EXPECT_NEAR(p.row, 2800.0, 1e-6);
  }
  EXPECT_NE(message_of([&] {
              read_opensfm_reconstruction(ortho("reconstruction.json"), 5472, 5472);
            }).find("has another aspect ratio"),
            std::string::npos);
}

TEST(OpenSfmReconstruction, FittedRpcReproducesEachImage) {
  const auto cams = read_opensfm_reconstruction(ortho("reconstruction.json"));
  for (const auto& cam : cams) {
    const double hc = cam.model->height_of(cam.model->exterior().position);
    double control = 0.0;
    const double check = fitted_check_error(*cam.model, {hc - 150.0, hc - 100.0}, &control);
    // The same camera without lens distortion.
    InteriorOrientation io = cam.model->interior();
    io.distortion = Distortion{};
    const FrameCamera pinhole(cam.model->crs(), cam.model->width(), cam.model->height(), io,
                              cam.model->exterior());
    const double check_pinhole = fitted_check_error(pinhole, {hc - 150.0, hc - 100.0}, nullptr);
    std::printf(
        "ODM %s: camera at %.1f m, fitted RPC control max %.2e px, check max %.2e px; "
        "without distortion check max %.2e px\n",
        cam.name.c_str(), hc, control, check, check_pinhole);
    // A cubic RFM cannot follow the r^5 and r^7 terms of this lens
    // (k1 = -0.26, k2 = 0.10, k3 = -0.026: ~60 px of distortion at the
    // corners): measured 1.8-2.7 px. Without the distortion the fit is exact.
    EXPECT_LT(check, 4.0) << cam.name;
    EXPECT_LT(check_pinhole, 0.01) << cam.name;
  }
}

TEST(FrameCameraReaders, ErrorsNameTheFileAndKey) {
  test::TempDir dir;
  auto write = [&](const std::string& name, const std::string& text) {
    std::FILE* f = std::fopen(dir.file(name).c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return dir.file(name);
  };
  const std::string yaml = write("int.yaml",
                                 "cam:\n  type: fisheye\n  im_size: [10, 10]\n"
                                 "  focal_len: 1.0\n");
  const std::string csv = write("ext.csv", "filename,x,y,z,omega,phi,kappa\na,1,2,3,0,0,0\n");
  EXPECT_NE(message_of([&] {
              read_orthority_frame_cameras(csv, yaml, "EPSG:32633");
            }).find("int.yaml, key cam.type: camera type 'fisheye' is not supported"),
            std::string::npos);
  const std::string yaml_ok = write("ok.yaml",
                                    "cam:\n  type: pinhole\n  im_size: [10, 10]\n"
                                    "  focal_len: 1.0\n");
  const std::string bad = write("bad.csv", "filename,x,y,z,omega,phi\na,1,2,3,0,0\n");
  EXPECT_NE(message_of([&] {
              read_orthority_frame_cameras(bad, yaml_ok, "EPSG:32633");
            }).find("bad.csv, line 1: the header has no 'kappa' column"),
            std::string::npos);
  const std::string nan = write("nan.csv", "filename,x,y,z,omega,phi,kappa\na,1,2,zz,0,0,0\n");
  EXPECT_NE(message_of([&] {
              read_orthority_frame_cameras(nan, yaml_ok, "EPSG:32633");
            }).find("nan.csv, line 2: 'z': expected a number, found 'zz'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              read_orthority_frame_cameras(csv, yaml_ok);
            }).find("no CRS for the camera positions"),
            std::string::npos);
  const std::string rec =
      write("reconstruction.json",
            R"([{"cameras": {"c": {"projection_type": "fisheye", "width": 4,)"
            R"( "height": 3}}, "shots": {"s": {"camera": "c", "rotation": [0,0,0],)"
            R"( "translation": [0,0,0]}}, "reference_lla": {"latitude": 1,)"
            R"( "longitude": 2, "altitude": 0}}])");
  EXPECT_NE(message_of([&] { read_opensfm_reconstruction(rec); })
                .find("reconstruction.json, key [0].cameras.c.projection_type: 'fisheye' is not "
                      "supported"),
            std::string::npos);
}

}  // namespace
}  // namespace rfm
