// The one inverse-RFM evaluator (Gong & Zhang 2003, eq. 4) and the plain
// RPC00B test. Before they were merged, DIMAP's direct-model evaluator gave
// 180.25 where the fit's gave -179.75 for the same inverse near the
// antimeridian; the one evaluator wraps, consistently with the forward model
// and the exact inverse.
#include "rfm/model/inverse_rfm.hpp"

#include <gdal.h>
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/transform/rfm_transformer.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

// samp = L + 0.15 H, line = -P + 0.05 H (normalized): a linear model whose
// exact inverse is an inverse RFM.
RfmModel linear_model(const Normalization& n) {
  RfmModel m;
  m.norm = n;
  m.samp_num = {0.0, 1.0, 0.0, 0.15};
  m.line_num = {0.0, 0.0, -1.0, 0.05};
  m.samp_den = m.line_den = {1.0};
  return m;
}

// Its exact inverse: L = u - 0.15 h, P = -(v - 0.05 h), with (u, v, h) in
// place of (L, P, H).
InverseRfm linear_inverse() {
  InverseRfm inv;
  inv.lon_num = {0.0, 1.0, 0.0, -0.15};
  inv.lat_num = {0.0, 0.0, -1.0, 0.05};
  inv.lon_den = inv.lat_den = {1.0};
  return inv;
}

// A scene whose longitude domain (179.75 +- 0.5) crosses the antimeridian;
// binary-exact values so that the expected longitudes are exact. Fields in
// the order of Normalization: line, samp, lat, lon, height offsets, then the
// scales.
Normalization antimeridian_norm() {
  return {499.5, 499.5, 10.0, 179.75, 0.0, 500.0, 500.0, 0.5, 0.5, 100.0};
}

// With the exact inverse as its start the transformer's Newton takes no step,
// and it finds what it finds without one.
void expect_exact_newton_start(const RfmModel& plain, double height,
                               std::initializer_list<ImagePoint> points, double tolerance) {
  RfmModel with = plain;
  with.inverse = linear_inverse();
  RfmTransformerOptions o;
  o.heights.constant = height;
  const RfmTransformer t0(plain, o), t1(with, o);
  for (const ImagePoint& p : points) {
    SCOPED_TRACE(std::to_string(p.col) + ", " + std::to_string(p.row));
    const InverseResult r = t1.solve_inverse(p.col, p.row, height);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.iterations, 0);
    GroundPoint g0, g1;
    ASSERT_TRUE(t0.image_to_ground(p.col, p.row, 0.0, g0));
    ASSERT_TRUE(t1.image_to_ground(p.col, p.row, 0.0, g1));
    EXPECT_NEAR(g1.lon, g0.lon, tolerance);
    EXPECT_NEAR(g1.lat, g0.lat, tolerance);
  }
}

TEST(InverseRfm, EvaluatorWrapsTheLongitudeAcrossTheAntimeridian) {
  const Normalization n = antimeridian_norm();
  const InverseRfm inv = linear_inverse();
  // GDAL pixel = RPC pixel + 0.5: u = (col - 0.5 - 499.5) / 500.
  const double row = 500.0;  // v = 0
  // u = 1: 179.75 + 0.5 = 180.25 east of Greenwich, reported as -179.75.
  GroundPoint g = evaluate_inverse_rfm(inv, n, {1000.0, row}, 0.0);
  EXPECT_EQ(g.lon, -179.75);
  EXPECT_EQ(g.lat, 10.0);
  EXPECT_EQ(g.height, 0.0);
  // u = 0.5: exactly 180 stays 180; u = -1: 179.25 is in range.
  EXPECT_EQ(evaluate_inverse_rfm(inv, n, {750.0, row}, 0.0).lon, 180.0);
  EXPECT_EQ(evaluate_inverse_rfm(inv, n, {0.0, row}, 0.0).lon, 179.25);
  // The height enters through H: at h = 1 (100 m) the sample shifts by 0.15.
  g = evaluate_inverse_rfm(inv, n, {1000.0, row}, 100.0);
  EXPECT_DOUBLE_EQ(g.lon, wrap180(179.75 + 0.5 * (1.0 - 0.15)));
  EXPECT_DOUBLE_EQ(g.lat, 10.0 + 0.5 * 0.05);
  EXPECT_LT(g.lon, -179.0);
  // The wrapped longitude is the same ground point for the forward model.
  const RfmModel m = linear_model(n);
  for (double col : {0.0, 400.0, 750.0, 999.0, 1000.0})
    for (double h : {-50.0, 0.0, 100.0}) {
      const GroundPoint q = evaluate_inverse_rfm(inv, n, {col, 321.0}, h);
      EXPECT_TRUE(q.lon > -180.0 && q.lon <= 180.0) << q.lon;
      const ImagePoint back = ground_to_image(m, q);
      EXPECT_NEAR(back.col, col, 1e-9);
      EXPECT_NEAR(back.row, 321.0, 1e-9);
    }
}

TEST(InverseRfm, TransformerStartsNewtonFromTheWrappedInverse) {
  GDALAllRegister();
  const RfmModel plain = linear_model(antimeridian_norm());
  // The exact inverse and its start agree on the side of the antimeridian.
  expect_exact_newton_start(plain, 0.0, {{0.0, 500.0}, {750.0, 500.0}, {1000.0, 500.0}}, 1e-12);
  RfmModel with = plain;
  with.inverse = linear_inverse();
  const RfmTransformer t(with, RfmTransformerOptions{});
  GroundPoint east;
  ASSERT_TRUE(t.image_to_ground(1000.0, 500.0, 0.0, east));
  EXPECT_NEAR(east.lon, -179.75, 1e-12);
  EXPECT_EQ(evaluate_inverse_rfm(*with.inverse, with.norm, {1000.0, 500.0}, 0.0).lon, -179.75);
}

// With a projected ground CRS the inverse gives metres: the start must be
// taken in the evaluators' normalization, where the longitude wrap cannot
// touch it (wrapping 342369 m "east" would throw the start away).
TEST(InverseRfm, ProjectedGroundCrsStartIsNotWrapped) {
  GDALAllRegister();
  RfmModel m =
      linear_model({199.5, 299.5, 4984896.17, 342369.36, 500.0, 200.0, 300.0, 400.0, 600.0, 500.0});
  m.ground_crs = "EPSG:32632";
  expect_exact_newton_start(
      m, 600.0,
      {{10.0, 20.0}, {300.0, 20.0}, {590.0, 20.0}, {10.0, 380.0}, {300.0, 380.0}, {590.0, 380.0}},
      1e-10);
}

TEST(PlainRpc00b, WhatGdalsRpcCanHold) {
  RfmModel m = linear_model(antimeridian_norm());
  EXPECT_TRUE(is_plain_rpc00b(m));
  // The fitted inverse is only the Newton start: still plain.
  m.inverse = linear_inverse();
  EXPECT_TRUE(is_plain_rpc00b(m));
  RfmModel crs = m;
  crs.ground_crs = "EPSG:32632";
  EXPECT_FALSE(is_plain_rpc00b(crs));
  RfmModel affine = m;
  affine.affine_correction = AffineCorrection{};
  EXPECT_FALSE(is_plain_rpc00b(affine));
  // Writers follow it: RPB takes the plain model, not the others.
  test::TempDir dir;
  write_model(m, dir.file("plain.RPB"), false);
  const RfmModel back = read_model(dir.file("plain.RPB"));
  EXPECT_EQ(back.samp_num[1], 1.0);
  EXPECT_FALSE(back.inverse.has_value());
  EXPECT_THROW(write_model(crs, dir.file("crs.RPB"), false), Error);
  EXPECT_THROW(write_model(affine, dir.file("affine.RPB"), false), Error);
  write_model(affine, dir.file("affine.json"), false);
  EXPECT_FALSE(is_plain_rpc00b(read_model(dir.file("affine.json"))));
}

}  // namespace
}  // namespace rfm
