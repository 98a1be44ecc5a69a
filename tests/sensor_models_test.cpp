// Rigorous sensor models: closed forms (nadir frame camera scale f/H, a DLT
// built from a known camera, a pushbroom moving along track), round trips,
// the JSON reader's errors and the committed samples.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/sensors/dlt_camera.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/linear_pushbroom.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/sensors/sensor_model.hpp"
#include "rfm/util/error.hpp"
#include "support/error_message.hpp"
#include "support/text_edit.hpp"

namespace rfm {
namespace {

using rfm::test::replaced;

using test::message_of;

constexpr double kPi = 3.14159265358979323846;

CartesianCrs utm50() {
  return resolve_cartesian_crs("EPSG:32650", "test");
}
CartesianCrs ecef() {
  return resolve_cartesian_crs("EPSG:4978", "test");
}

FrameCamera nadir_camera(double flying_height, double f = 152.0) {
  InteriorOrientation io;
  io.focal_length_mm = f;
  io.pixel_size_mm = 0.025;
  ExteriorOrientation eo;
  eo.position = {400000.0, 3270000.0, flying_height};
  return FrameCamera(utm50(), 9200, 9200, io, eo);
}

double distance(const CartesianPoint& a, const CartesianPoint& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   (a.z - b.z) * (a.z - b.z));
}

TEST(CartesianCrs, ResolvesProjectedAndGeocentricAndRejectsGeographic) {
  const CartesianCrs u = utm50();
  EXPECT_FALSE(u.geocentric);
  EXPECT_NEAR(u.semi_major, 6378137.0, 1e-9);
  const CartesianCrs g = ecef();
  EXPECT_TRUE(g.geocentric);
  EXPECT_NEAR(g.semi_minor, 6356752.314245179, 1e-6);
  const std::string m = message_of([] { resolve_cartesian_crs("EPSG:4326", "m.json, key crs"); });
  EXPECT_NE(m.find("m.json, key crs"), std::string::npos) << m;
  EXPECT_NE(m.find("not Cartesian"), std::string::npos) << m;
  const std::string feet =
      message_of([] { resolve_cartesian_crs("EPSG:2227", "m.json, key crs"); });  // US ft
  EXPECT_NE(feet.find("expected metres"), std::string::npos) << feet;
}

TEST(Rotation, MatchesTheStatedProductsOfElementaryRotations) {
  const double o = 10.0, p = -20.0, k = 30.0;
  const double co = std::cos(o * kPi / 180), so = std::sin(o * kPi / 180);
  const double cp = std::cos(p * kPi / 180), sp = std::sin(p * kPi / 180);
  const double ck = std::cos(k * kPi / 180), sk = std::sin(k * kPi / 180);
  // Rx(o) Ry(p) Rz(k), written out.
  const Matrix3 r = rotation_from_angles({o, p, k}, AngleConvention::OmegaPhiKappa);
  EXPECT_NEAR(r[0][0], cp * ck, 1e-15);
  EXPECT_NEAR(r[0][1], -cp * sk, 1e-15);
  EXPECT_NEAR(r[0][2], sp, 1e-15);
  EXPECT_NEAR(r[1][2], -so * cp, 1e-15);
  EXPECT_NEAR(r[2][2], co * cp, 1e-15);
  EXPECT_NEAR(r[1][0], co * sk + so * sp * ck, 1e-15);
  // Ry(p) Rx(o) Rz(k): first row is (cp ck + sp so sk, -cp sk + sp so ck, sp co).
  const Matrix3 q = rotation_from_angles({o, p, k}, AngleConvention::PhiOmegaKappa);
  EXPECT_NEAR(q[0][0], cp * ck + sp * so * sk, 1e-15);
  EXPECT_NEAR(q[0][2], sp * co, 1e-15);
  EXPECT_NEAR(q[1][2], -so, 1e-15);
  EXPECT_NEAR(q[2][2], cp * co, 1e-15);
}

TEST(FrameCamera, NadirOverFlatGroundHasScaleFOverH) {
  const double H = 418.0;  // flying height above the plane Z = 0
  const FrameCamera cam = nadir_camera(H);
  // A ground offset (dx, dy) maps to image-plane (f dx / H, f dy / H).
  for (const auto& d : {std::pair<double, double>{100.0, 0.0}, {-37.5, 210.25}, {0.0, -300.0}}) {
    const CartesianPoint g{400000.0 + d.first, 3270000.0 + d.second, 0.0};
    const ImagePoint ip = cam.ground_to_image(g);
    const double x = 152.0 * d.first / H, y = 152.0 * d.second / H;
    EXPECT_NEAR(ip.col, 4600.0 + x / 0.025, 1e-9);
    EXPECT_NEAR(ip.row, 4600.0 - y / 0.025, 1e-9);
    const CartesianPoint back = cam.image_to_ground(ip, 0.0);
    EXPECT_LT(distance(back, g), 1e-6);
  }
  // At height h the scale is f / (H - h).
  const CartesianPoint g{400050.0, 3270000.0, 150.0};
  EXPECT_NEAR(cam.ground_to_image(g).col, 4600.0 + 152.0 * 50.0 / (H - 150.0) / 0.025, 1e-9);
}

TEST(FrameCamera, KappaNinetyTurnsEastIntoDownTheImage) {
  InteriorOrientation io;
  io.focal_length_mm = 100.0;
  io.pixel_size_mm = 0.01;
  io.x0_mm = 0.1;
  io.y0_mm = -0.2;
  ExteriorOrientation eo;
  eo.position = {500000.0, 0.0, 1000.0};
  eo.angles_deg = {0.0, 0.0, 90.0};
  const FrameCamera cam(utm50(), 2000, 1000, io, eo);
  // (u, v, w) = Rz(90)^T (d, 0, -H) = (0, -d, -H): x = x0, y = y0 - f d / H.
  const ImagePoint ip = cam.ground_to_image({500000.0 + 100.0, 0.0, 0.0});
  EXPECT_NEAR(ip.col, 1000.0 + 0.1 / 0.01, 1e-9);
  EXPECT_NEAR(ip.row, 500.0 - (-0.2 - 100.0 * 100.0 / 1000.0) / 0.01, 1e-9);
}

TEST(FrameCamera, BehindTheCameraIsAnError) {
  const FrameCamera cam = nadir_camera(400.0);
  const std::string m = message_of([&] { cam.ground_to_image({400000.0, 3270000.0, 500.0}); });
  EXPECT_NE(m.find("not in front"), std::string::npos) << m;
  const std::string up = message_of([&] { cam.image_to_ground({10.0, 10.0}, 600.0); });
  EXPECT_NE(up.find("behind the camera"), std::string::npos) << up;
}

FrameCamera distorted_camera() {
  InteriorOrientation io;
  io.focal_length_mm = 24.0;
  io.pixel_size_mm = 0.006;
  io.x0_mm = 0.05;
  io.y0_mm = -0.03;
  io.distortion = {-0.05, 0.01, -0.001, 2e-4, -1e-4};
  ExteriorOrientation eo;
  eo.position = {400000.0, 3270000.0, 1220.0};
  eo.angles_deg = {2.0, -1.5, 33.0};
  eo.convention = AngleConvention::PhiOmegaKappa;
  return FrameCamera(utm50(), 6000, 4000, io, eo);
}

TEST(FrameCamera, DistortionFollowsTheStatedFormula) {
  const FrameCamera cam = distorted_camera();
  const ImagePlanePoint ideal{10.0, -6.0};
  const double xn = (10.0 - 0.05) / 24.0, yn = (-6.0 + 0.03) / 24.0, r2 = xn * xn + yn * yn;
  const double radial = 1 - 0.05 * r2 + 0.01 * r2 * r2 - 0.001 * r2 * r2 * r2;
  const double xd = xn * radial + 2 * 2e-4 * xn * yn - 1e-4 * (r2 + 2 * xn * xn);
  const double yd = yn * radial + 2e-4 * (r2 + 2 * yn * yn) + 2 * -1e-4 * xn * yn;
  const ImagePlanePoint obs = cam.distort(ideal);
  EXPECT_NEAR(obs.x, 0.05 + 24.0 * xd, 1e-13);
  EXPECT_NEAR(obs.y, -0.03 + 24.0 * yd, 1e-13);
  // Strong: about 100 pixels near the corner of the 36 x 24 mm frame.
  const ImagePlanePoint corner{17.9, 11.9};
  const ImagePlanePoint moved = cam.distort(corner);
  EXPECT_GT(std::hypot(moved.x - corner.x, moved.y - corner.y) / 0.006, 90.0);
  const ImagePlanePoint back = cam.undistort(obs);
  EXPECT_NEAR(back.x, ideal.x, 1e-12);
  EXPECT_NEAR(back.y, ideal.y, 1e-12);
}

TEST(FrameCamera, RoundTripsWithDistortion) {
  const FrameCamera cam = distorted_camera();
  double worst_px = 0.0, worst_m = 0.0;
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i)
      for (double h : {650.0, 800.0, 950.0}) {
        const ImagePoint ip{600.0 * i, 400.0 * j};
        const CartesianPoint g = cam.image_to_ground(ip, h);
        EXPECT_NEAR(g.z, h, 1e-9);
        const ImagePoint back = cam.ground_to_image(g);
        worst_px = std::max(worst_px, std::hypot(back.col - ip.col, back.row - ip.row));
        const CartesianPoint again = cam.image_to_ground(back, h);
        worst_m = std::max(worst_m, distance(again, g));
      }
  // 1e-9 px is below what doubles hold here: one ulp of a UTM northing of
  // 3.27e6 m is 4.7e-10 m, i.e. 4.5e-9 px at this camera's 0.1 m pixels.
  EXPECT_LT(worst_px, 2e-8);
  EXPECT_LT(worst_m, 1e-6);
}

// The DLT of a frame camera without distortion (col, row in GDAL pixels).
DltParameters dlt_of(const FrameCamera& cam) {
  const Matrix3& r = cam.rotation();
  const InteriorOrientation& io = cam.interior();
  const CartesianPoint& s = cam.exterior().position;
  const double p = io.pixel_size_mm, f = io.focal_length_mm;
  const double ac = 0.5 * cam.width() + io.x0_mm / p, ar = 0.5 * cam.height() - io.y0_mm / p;
  // u, v, w are the columns of R dotted with (P - S).
  auto col = [&](int k) { return CartesianPoint{r[0][k], r[1][k], r[2][k]}; };
  auto dot = [](const CartesianPoint& a, const CartesianPoint& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
  };
  const CartesianPoint c1 = col(0), c2 = col(1), c3 = col(2);
  const double d0 = -dot(c3, s);
  DltParameters l{};
  // col * w = ac * w - (f/p) u ; row * w = ar * w + (f/p) v.
  const double k = f / p;
  l[0] = (ac * c3.x - k * c1.x) / d0;
  l[1] = (ac * c3.y - k * c1.y) / d0;
  l[2] = (ac * c3.z - k * c1.z) / d0;
  l[3] = (-ac * dot(c3, s) + k * dot(c1, s)) / d0;
  l[4] = (ar * c3.x + k * c2.x) / d0;
  l[5] = (ar * c3.y + k * c2.y) / d0;
  l[6] = (ar * c3.z + k * c2.z) / d0;
  l[7] = (-ar * dot(c3, s) - k * dot(c2, s)) / d0;
  l[8] = c3.x / d0;
  l[9] = c3.y / d0;
  l[10] = c3.z / d0;
  return l;
}

TEST(DltCamera, ReproducesTheCameraItWasBuiltFrom) {
  InteriorOrientation io;
  io.focal_length_mm = 152.0;
  io.pixel_size_mm = 0.025;
  io.x0_mm = 0.02;
  io.y0_mm = -0.01;
  ExteriorOrientation eo;
  // Local coordinates keep the DLT well conditioned (as photogrammetrists do).
  eo.position = {1200.0, -800.0, 1218.0};
  eo.angles_deg = {1.2, -2.1, 31.0};
  const FrameCamera cam(utm50(), 9200, 9200, io, eo);
  const DltCamera dlt(utm50(), 9200, 9200, dlt_of(cam));
  EXPECT_LT(distance(dlt.perspective_centre(), eo.position), 1e-6);
  double worst_px = 0.0, worst_m = 0.0;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 8; ++i)
      for (double h : {650.0, 950.0}) {
        const ImagePoint ip{1150.0 * i, 1150.0 * j};
        const CartesianPoint g = cam.image_to_ground(ip, h);
        const ImagePoint d = dlt.ground_to_image(g);
        worst_px = std::max(worst_px, std::hypot(d.col - ip.col, d.row - ip.row));
        worst_m = std::max(worst_m, distance(dlt.image_to_ground(ip, h), g));
      }
  EXPECT_LT(worst_px, 1e-9);
  EXPECT_LT(worst_m, 1e-6);
}

TEST(DltCamera, SingularParametersAreAnError) {
  DltParameters l{};
  l[0] = 1.0;
  const std::string m = message_of([&] { DltCamera(utm50(), 10, 10, l); });
  EXPECT_NE(m.find("no perspective centre"), std::string::npos) << m;
}

TEST(LinearPushbroom, AlongTrackMotionHasAClosedForm) {
  // Nadir-looking sensor flying north at v metres per row, height H above Z=0:
  // a ground point (X, Y, 0) is on the sensor line when Y = Sy + t v, at
  // column W/2 + f (X - Sx) / (H p).
  InteriorOrientation io;
  io.focal_length_mm = 1082.0;
  io.pixel_size_mm = 0.013;
  ExteriorOrientation eo;
  eo.position = {500000.0, 5000000.0, 832000.0};
  PushbroomMotion m;
  m.position_rate = {0.0, 10.5, 0.0};
  m.reference_row = 3000.0;
  const LinearPushbroom pb(utm50(), 6000, 6000, io, eo, m);
  for (const auto& d : {std::pair<double, double>{1234.5, -20000.0}, {-29000.0, 31000.25}}) {
    const CartesianPoint g{500000.0 + d.first, 5000000.0 + d.second, 0.0};
    const ImagePoint ip = pb.ground_to_image(g);
    EXPECT_NEAR(ip.row, 3000.0 + d.second / 10.5, 1e-9);
    EXPECT_NEAR(ip.col, 3000.0 + 1082.0 * d.first / 832000.0 / 0.013, 1e-9);
    EXPECT_LT(distance(pb.image_to_ground(ip, 0.0), g), 1e-6);
  }
}

TEST(LinearPushbroom, ZeroRatesEqualTheFrameFormulaOnTheLineYZero) {
  InteriorOrientation io;
  io.focal_length_mm = 1082.0;
  io.pixel_size_mm = 0.013;
  io.x0_mm = 0.3;
  io.y0_mm = 0.0;
  ExteriorOrientation eo;
  eo.position = {500000.0, 5000000.0, 832000.0};
  eo.angles_deg = {3.0, 20.0, -8.0};
  const LinearPushbroom pb(utm50(), 6000, 6000, io, eo, PushbroomMotion{});
  // A frame camera of the same orientation, whose row H/2 is the line y = 0.
  const FrameCamera frame(utm50(), 6000, 1000, io, eo);
  for (double col : {0.0, 1234.5, 6000.0})
    for (double row : {0.0, 4321.0}) {
      const CartesianPoint a = pb.image_to_ground({col, row}, 1500.0);
      const CartesianPoint b = frame.image_to_ground({col, 500.0}, 1500.0);
      EXPECT_LT(distance(a, b), 1e-6);
      EXPECT_NEAR(frame.ground_to_image(a).col, col, 1e-9);
    }
}

LinearPushbroom spot_like() {
  // Geocentric: a SPOT-like sensor over 46 N, 7 E rolled 20 degrees.
  const CartesianCrs crs = ecef();
  const auto sat = from_wgs84_geographic(crs, {{6.6, 45.9, 832000.0}})[0];
  InteriorOrientation io;
  io.focal_length_mm = 1082.0;
  io.pixel_size_mm = 0.013;
  ExteriorOrientation eo;
  eo.position = sat;
  // Camera axes from local east/north/up at the satellite.
  const double lat = 45.9 * kPi / 180, lon = 6.6 * kPi / 180;
  const double e[3] = {-std::sin(lon), std::cos(lon), 0.0};
  const double n[3] = {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon),
                       std::cos(lat)};
  const double u[3] = {std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  // x = east, y = north, z = up, then a roll of 20 degrees about y: R = [e n u] Ry(20).
  Matrix3 base{{{e[0], n[0], u[0]}, {e[1], n[1], u[1]}, {e[2], n[2], u[2]}}};
  const Matrix3 roll = rotation_from_angles({0.0, 20.0, 0.0}, AngleConvention::OmegaPhiKappa);
  Matrix3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r[i][j] = base[i][0] * roll[0][j] + base[i][1] * roll[1][j] + base[i][2] * roll[2][j];
  eo.angles_deg = {std::atan2(-r[1][2], r[2][2]) * 180 / kPi, std::asin(r[0][2]) * 180 / kPi,
                   std::atan2(-r[0][1], r[0][0]) * 180 / kPi};
  const Matrix3 check = rotation_from_angles(eo.angles_deg, AngleConvention::OmegaPhiKappa);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(check[i][j], r[i][j], 1e-12);
  PushbroomMotion m;
  m.position_rate = {-11.16 * n[0], -11.16 * n[1], -11.16 * n[2]};  // flying south
  m.angles_rate_deg = {1e-5, -8e-5, 2e-6};
  m.reference_row = 3000.0;
  return LinearPushbroom(crs, 6000, 6000, io, eo, m);
}

TEST(LinearPushbroom, GeocentricRoundTripsAndExactHeights) {
  const LinearPushbroom pb = spot_like();
  double worst_px = 0.0, worst_m = 0.0, worst_h = 0.0;
  for (int j = 0; j <= 6; ++j)
    for (int i = 0; i <= 6; ++i)
      for (double h : {500.0, 4000.0}) {
        const ImagePoint ip{1000.0 * i, 1000.0 * j};
        const CartesianPoint g = pb.image_to_ground(ip, h);
        worst_h = std::max(worst_h, std::abs(pb.height_of(g) - h));
        const ImagePoint back = pb.ground_to_image(g);
        worst_px = std::max(worst_px, std::hypot(back.col - ip.col, back.row - ip.row));
        worst_m = std::max(worst_m, distance(pb.image_to_ground(back, h), g));
      }
  EXPECT_LT(worst_px, 1e-9);
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_LT(worst_h, 1e-6);
  // PROJ agrees on the height.
  const CartesianPoint g = pb.image_to_ground({3000.0, 3000.0}, 2222.0);
  EXPECT_NEAR(to_wgs84_geographic(pb.crs(), {g})[0].height, 2222.0, 1e-6);
  // Roughly 10 m pixels across track at 20 degrees off nadir (11-12 m).
  const double gsd = distance(pb.image_to_ground({3000.0, 3000.0}, 0.0),
                              pb.image_to_ground({3001.0, 3000.0}, 0.0));
  EXPECT_GT(gsd, 10.0);
  EXPECT_LT(gsd, 12.5);
}

TEST(LinearPushbroom, DistortionIsRejected) {
  InteriorOrientation io;
  io.focal_length_mm = 1.0;
  io.pixel_size_mm = 0.01;
  io.distortion.k1 = 0.1;
  const std::string m =
      message_of([&] { LinearPushbroom(utm50(), 10, 10, io, {}, PushbroomMotion{}); });
  EXPECT_NE(m.find("only supported for frame"), std::string::npos) << m;
}

const char* kFrameJson = R"({
  "type": "frame",
  "crs": "EPSG:32650",
  "image": {"width": 9200, "height": 9200},
  "interior": {"focal_length_mm": 152.0, "pixel_size_mm": 0.025,
               "principal_point_mm": [0.01, -0.02],
               "distortion": {"k1": -1e-3}},
  "exterior": {"position": [400000, 3270000, 1218], "angles_deg": [0.5, -1.0, 30.0],
               "convention": "phi-omega-kappa"}
})";

TEST(RigorousModelJson, ReadsAFrameCameraAndFormatsItBack) {
  const auto model = parse_rigorous_model(kFrameJson, "cam.json");
  ASSERT_STREQ(model->type(), "frame");
  const auto& cam = dynamic_cast<const FrameCamera&>(*model);
  EXPECT_EQ(cam.interior().x0_mm, 0.01);
  EXPECT_EQ(cam.interior().distortion.k1, -1e-3);
  EXPECT_EQ(cam.interior().distortion.k2, 0.0);
  EXPECT_EQ(cam.exterior().convention, AngleConvention::PhiOmegaKappa);
  EXPECT_EQ(cam.width(), 9200);
  const auto again = parse_rigorous_model(format_rigorous_model(*model, "x"), "again");
  const ImagePoint ip{123.25, 8000.5};
  const CartesianPoint a = model->image_to_ground(ip, 800.0), b = again->image_to_ground(ip, 800.0);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
}

TEST(RigorousModelJson, PushbroomAndDltFormatRoundTrip) {
  const LinearPushbroom pb = spot_like();
  const auto pb2 = parse_rigorous_model(format_rigorous_model(pb), "pb.json");
  ASSERT_STREQ(pb2->type(), "linear_pushbroom");
  const CartesianPoint g = pb.image_to_ground({10.5, 5999.0}, 100.0);
  const ImagePoint a = pb.ground_to_image(g), b = pb2->ground_to_image(g);
  EXPECT_EQ(a.col, b.col);
  EXPECT_EQ(a.row, b.row);
  const DltCamera dlt(utm50(), 100, 50, {1, 0.1, 0.2, 3, 0.01, 1, 0.3, 4, 1e-4, 2e-4, 1e-3});
  const auto dlt2 = parse_rigorous_model(format_rigorous_model(dlt), "dlt.json");
  EXPECT_EQ(dynamic_cast<const DltCamera&>(*dlt2).parameters(), dlt.parameters());
}

void expect_error(const std::string& json, const std::string& key, const std::string& what) {
  const std::string m = message_of([&] { parse_rigorous_model(json, "bad.json"); });
  EXPECT_NE(m.find("bad.json, key " + key), std::string::npos) << m;
  EXPECT_NE(m.find(what), std::string::npos) << m;
}

TEST(RigorousModelJson, ErrorsNameTheFileTheKeyAndWhatWasExpected) {
  const std::string j = kFrameJson;
  expect_error(replaced(j, "\"focal_length_mm\": 152.0", "\"focal_length_mm\": \"152\""),
               "interior.focal_length_mm", "expected a number");
  expect_error(replaced(j, "\"focal_length_mm\": 152.0", "\"focal_length_mm\": -1"),
               "interior.focal_length_mm", "expected a positive number");
  expect_error(replaced(j, "\"focal_length_mm\": 152.0,", ""), "interior.focal_length_mm",
               "missing");
  expect_error(replaced(j, "\"k1\"", "\"k4\""), "interior.distortion.k4", "unknown key");
  expect_error(replaced(j, "[0.5, -1.0, 30.0]", "[0.5, -1.0]"), "exterior.angles_deg",
               "expected an array of 3 numbers");
  expect_error(replaced(j, "phi-omega-kappa", "kappa-phi-omega"), "exterior.convention",
               "omega-phi-kappa");
  expect_error(replaced(j, "\"frame\"", "\"panoramic\""), "type", "linear_pushbroom");
  expect_error(replaced(j, "EPSG:32650", "EPSG:4326"), "crs", "not Cartesian");
  expect_error(replaced(j, "EPSG:32650", "EPSG:99999999"), "crs", "PROJ does not know");
  expect_error(replaced(j, "\"width\": 9200", "\"width\": 0"), "image.width", "positive integer");
  expect_error(replaced(j, "\"width\": 9200", "\"width\": 92.5"), "image.width",
               "positive integer");
  expect_error(replaced(j, "\"image\"", "\"imag\""), "imag", "unknown key");
  expect_error(
      replaced(replaced(j, "\"frame\"", "\"linear_pushbroom\""), "\"convention\"",
               "\"position_rate\": [1, 2, 3], \"angles_rate_deg\": [0, 0, 0], \"convention\""),
      "interior.distortion", "only supported for \"type\": \"frame\"");
  // (The principal point moves to the distortion's place: one key once.)
  expect_error(replaced(replaced(replaced(j, "\"frame\"", "\"linear_pushbroom\""),
                                 "\"principal_point_mm\": [0.01, -0.02],", ""),
                        "\"distortion\": {\"k1\": -1e-3}", "\"principal_point_mm\": [0, 0]"),
               "exterior.position_rate", "missing");
  // A key twice: refused with both lines.
  const std::string m = message_of([&] {
    parse_rigorous_model(replaced(j, "\"pixel_size_mm\": 0.025,",
                                  "\"pixel_size_mm\": 0.025, \"pixel_size_mm\": 0.02,"),
                         "bad.json");
  });
  EXPECT_NE(
      m.find("bad.json, line 5, key pixel_size_mm: the key appears twice in one object (first "
             "on line 5)"),
      std::string::npos)
      << m;
  const std::string not_json = message_of([] { parse_rigorous_model("{", "bad.json"); });
  EXPECT_NE(not_json.find("bad.json, line 1: not valid JSON"), std::string::npos) << not_json;
  const std::string no_file = message_of([] { read_rigorous_model("/nonexistent/m.json"); });
  EXPECT_NE(no_file.find("/nonexistent/m.json"), std::string::npos) << no_file;
}

}  // namespace
}  // namespace rfm
