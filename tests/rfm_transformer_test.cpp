// RfmTransformer and its GDAL glue: round trips, the affine-corrected RFM in
// closed form, overview ratios, XML round trips, GDALTransformerFunc
// per-point failures, and the checked approximation (error bound, chunking
// independence).
#include "rfm/transform/rfm_transformer.hpp"

#include <cpl_conv.h>
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "formats/json_model_format.hpp"
#include "rfm/formats/attach_model.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/gdal/gdal_rfm_transformer.hpp"
#include "rfm/util/error.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;

std::string sample(const std::string& name) {
  return std::string(RFM_SOURCE_DIR) + "/samples/ortho/" + name;
}

RfmTransformerOptions with_dem() {
  RfmTransformerOptions o;
  o.heights.dem_path = sample("ortho_dem.tif");
  return o;
}

TEST(RfmTransformer, ConstantHeightRoundTripAndGdalAgreement) {
  GDALAllRegister();
  const RfmModel model = read_model(sample("ortho_image.RPB"));
  RfmTransformerOptions o;
  o.heights.constant = 650.0;
  const RfmTransformer t(model, o);
  const test::GdalRpcOracle gdal(rpc_metadata_from_model(model),
                                 {"RPC_PIXEL_ERROR_THRESHOLD=1e-9"});
  double worst = 0, worst_gdal = 0;
  for (double line = 0; line <= 400; line += 50)
    for (double pixel = 0; pixel <= 600; pixel += 60) {
      GroundPoint g;
      ASSERT_TRUE(t.image_to_ground(pixel, line, 0.0, g));
      EXPECT_DOUBLE_EQ(g.height, 650.0);
      double p = 0, l = 0;
      ASSERT_TRUE(t.ground_to_image(g.lon, g.lat, 0.0, p, l));
      worst = std::max(worst, std::hypot(p - pixel, l - line));
      ImagePoint q;
      ASSERT_TRUE(gdal.ground_to_image({g.lon, g.lat, 650.0}, q));
      worst_gdal = std::max(worst_gdal, std::hypot(q.col - pixel, q.row - line));
    }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(worst_gdal, 1e-8);  // GDAL's RPC transformer maps our ground point back
}

TEST(RfmTransformer, DemHeightsAreUsedBothWays) {
  GDALAllRegister();
  const RfmModel model = read_model(sample("ortho_image.RPB"));
  const RfmTransformer t(model, with_dem());
  GroundPoint g;
  ASSERT_TRUE(t.image_to_ground(321.5, 188.25, 0.0, g));
  const DemSample s = t.dem()->sample(g.lon, g.lat);
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(g.height, s.height, 1e-5);  // on the terrain
  EXPECT_GT(g.height, 500.0);             // the hill, not the constant
  double p = 0, l = 0;
  ASSERT_TRUE(t.ground_to_image(g.lon, g.lat, 0.0, p, l));
  EXPECT_NEAR(p, 321.5, 1e-6);
  EXPECT_NEAR(l, 188.25, 1e-6);
  // Outside the DEM: a per-point failure, not an exception.
  EXPECT_FALSE(t.ground_to_image(8.0, 45.0, 0.0, p, l));
  EXPECT_TRUE(std::isnan(p));
}

TEST(RfmTransformer, AffineCorrectionClosedForm) {
  GDALAllRegister();
  const RfmModel corrected = read_model(sample("ortho_affine.json"));
  ASSERT_TRUE(corrected.affine_correction.has_value());
  RfmModel plain = corrected;
  plain.affine_correction.reset();
  RfmTransformerOptions o;
  o.heights.constant = 480.0;
  const RfmTransformer t(corrected, o);
  const AffineCorrection& a = *corrected.affine_correction;
  for (double lon : {6.996, 7.0, 7.004})
    for (double lat : {44.998, 45.0, 45.002}) {
      double p = 0, l = 0;
      ASSERT_TRUE(t.ground_to_image(lon, lat, 0.0, p, l));
      const ImagePoint raw = ground_to_image(plain, {lon, lat, 480.0});
      // u1*r + v1*c + w1 = RFM row, u2*r + v2*c + w2 = RFM column (centre based).
      const double r = l - 0.5, c = p - 0.5;
      EXPECT_NEAR(a.row[0] * r + a.row[1] * c + a.row[2], raw.row - 0.5, 1e-9);
      EXPECT_NEAR(a.col[0] * r + a.col[1] * c + a.col[2], raw.col - 0.5, 1e-9);
      GroundPoint g;
      ASSERT_TRUE(t.image_to_ground(p, l, 0.0, g));
      EXPECT_NEAR(g.lon, lon, 1e-10);
      EXPECT_NEAR(g.lat, lat, 1e-10);
    }
  // The correction moves the image by pixels, so it is not a no-op.
  double p = 0, l = 0;
  ASSERT_TRUE(t.ground_to_image(7.0, 45.0, 0.0, p, l));
  const ImagePoint raw = ground_to_image(plain, {7.0, 45.0, 480.0});
  EXPECT_GT(std::hypot(p - raw.col, l - raw.row), 2.0);
}

TEST(RfmTransformer, SimilarDividesPixelCoordinates) {
  GDALAllRegister();
  const RfmTransformer t(read_model(sample("ortho_affine.json")), with_dem());
  const auto half = t.similar(2.0, 4.0);
  const auto quarter = half->similar(2.0, 1.0);
  double p = 0, l = 0, p2 = 0, l2 = 0, p4 = 0, l4 = 0;
  ASSERT_TRUE(t.ground_to_image(7.001, 44.999, 0.0, p, l));
  ASSERT_TRUE(half->ground_to_image(7.001, 44.999, 0.0, p2, l2));
  ASSERT_TRUE(quarter->ground_to_image(7.001, 44.999, 0.0, p4, l4));
  EXPECT_NEAR(p2, p / 2.0, 1e-12);
  EXPECT_NEAR(l2, l / 4.0, 1e-12);
  EXPECT_NEAR(p4, p / 4.0, 1e-12);
  EXPECT_NEAR(l4, l / 4.0, 1e-12);
  EXPECT_THROW(t.similar(0.0, 1.0), Error);
}

TEST(GdalRfmTransformer, XmlRoundTripGivesTheSameMapping) {
  GDALAllRegister();
  RfmTransformerOptions o = with_dem();
  o.heights.dem.interpolation = DemInterpolation::Cubic;
  o.heights.dem.fallback_height = 333.0;
  o.ratio_x = 2.0;
  const RfmTransformer t(read_model(sample("ortho_affine.json")), o);
  CPLXMLNode* xml = gdal::serialize(t);
  char* text = CPLSerializeXMLTree(xml);
  CPLDestroyXMLNode(xml);
  CPLXMLNode* parsed = CPLParseXMLString(text);
  CPLFree(text);
  const auto back = gdal::deserialize(parsed);
  CPLDestroyXMLNode(parsed);
  ASSERT_TRUE(back->model().affine_correction.has_value());
  EXPECT_EQ(back->options().heights.dem.interpolation, DemInterpolation::Cubic);
  EXPECT_EQ(*back->options().heights.dem.fallback_height, 333.0);
  for (double lon : {6.995, 7.0, 7.003, 7.5}) {  // 7.5: off the DEM, the fallback height
    double p = 0, l = 0, pb = 0, lb = 0;
    ASSERT_TRUE(t.ground_to_image(lon, 45.001, 0.0, p, l));
    ASSERT_TRUE(back->ground_to_image(lon, 45.001, 0.0, pb, lb));
    EXPECT_EQ(p, pb);
    EXPECT_EQ(l, lb);
  }
}

TEST(GdalRfmTransformer, BadXmlIsAnErrorNamingTheElement) {
  CPLXMLNode* node = CPLParseXMLString("<RFMTransformer><Height>abc</Height></RFMTransformer>");
  try {
    gdal::deserialize(node);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("element Model"), std::string::npos) << e.what();
  }
  CPLDestroyXMLNode(node);
}

TEST(GdalRfmTransformer, TransformerFuncReportsEveryPoint) {
  GDALAllRegister();
  void* arg = gdal::create_transformer(
      std::make_unique<RfmTransformer>(read_model(sample("ortho_image.RPB")), with_dem()));
  double x[3] = {7.0, 9.0, 7.002}, y[3] = {45.0, 45.0, 44.999}, z[3] = {0, 0, 0};
  int ok[3] = {-1, -1, -1};
  EXPECT_TRUE(gdal::transform(arg, TRUE, 3, x, y, z, ok));
  EXPECT_EQ(ok[0], 1);
  EXPECT_EQ(ok[1], 0);  // outside the DEM
  EXPECT_EQ(ok[2], 1);
  EXPECT_EQ(x[1], HUGE_VAL);
  // And back: image -> ground -> the same lon/lat.
  double bx[2] = {x[0], x[2]}, by[2] = {y[0], y[2]}, bz[2] = {0, 0};
  int bok[2] = {0, 0};
  EXPECT_TRUE(gdal::transform(arg, FALSE, 2, bx, by, bz, bok));
  EXPECT_EQ(bok[0], 1);
  EXPECT_NEAR(bx[0], 7.0, 1e-9);
  EXPECT_NEAR(by[1], 44.999, 1e-9);
  GDALDestroyTransformer(arg);
}

// The batch ground -> image of transform() (GDAL's dst -> src) against the
// single-point ground_to_image: the same success flags and the same pixels,
// whatever fails (non-finite input, outside the DEM) and whatever is set
// (DEM or constant height, z offsets, overview ratios, affine correction).
void expect_batch_is_per_point(const RfmTransformer& t, double lon0, double lat0, double span) {
  std::vector<double> x, y, z;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 41; ++i) {
      x.push_back(lon0 + span * (i - 20) / 20.0);
      y.push_back(lat0 + span * (j - 4) / 4.0);
      z.push_back((i % 3) * 7.5);
    }
  x[5] = std::nan(""), y[17] = HUGE_VAL, x[30] = -HUGE_VAL, z[40] = std::nan("");
  x[60] = lon0 + 2.0;  // far outside the DEM
  std::vector<double> bx = x, by = y;
  std::vector<int> ok(x.size(), -1);
  t.transform(true, x.size(), bx.data(), by.data(), z.data(), ok.data());
  int good = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double p = 0, l = 0;
    const bool want = t.ground_to_image(x[i], y[i], z[i], p, l);
    EXPECT_EQ(ok[i], want ? 1 : 0) << i;
    if (want) {
      ++good;
      EXPECT_NEAR(bx[i], p, 1e-9) << i;
      EXPECT_NEAR(by[i], l, 1e-9) << i;
    } else {
      EXPECT_EQ(bx[i], HUGE_VAL) << i;
      EXPECT_EQ(by[i], HUGE_VAL) << i;
    }
  }
  EXPECT_GT(good, static_cast<int>(x.size()) / 2);
  EXPECT_LT(good, static_cast<int>(x.size()));
  // At given heights (NaN and infinite ones fail).
  std::vector<double> h(x.size()), px(x.size()), py(x.size());
  for (std::size_t i = 0; i < h.size(); ++i) h[i] = 600.0 + 3.0 * static_cast<double>(i % 17);
  h[7] = std::nan(""), h[8] = HUGE_VAL;
  t.ground_to_image_at(x.size(), x.data(), y.data(), h.data(), px.data(), py.data(), ok.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    double p = 0, l = 0;
    const bool want = t.ground_to_image_at(x[i], y[i], h[i], p, l);
    EXPECT_EQ(ok[i], want ? 1 : 0) << i;
    if (want) {
      EXPECT_NEAR(px[i], p, 1e-9) << i;
      EXPECT_NEAR(py[i], l, 1e-9) << i;
    }
  }
  EXPECT_EQ(ok[7] + ok[8], 0);
}

TEST(RfmTransformer, BatchGroundToImageIsThePerPointMapping) {
  GDALAllRegister();
  const RfmModel model = read_model(sample("ortho_image.RPB"));
  GroundPoint c;
  {
    const RfmTransformer t(model, with_dem());
    ASSERT_TRUE(t.image_to_ground(300.0, 200.0, 0.0, c));
    expect_batch_is_per_point(t, c.lon, c.lat, 0.002);
    expect_batch_is_per_point(*t.similar(2.0, 3.0), c.lon, c.lat, 0.002);
  }
  RfmTransformerOptions o;
  o.heights.constant = 640.0;
  expect_batch_is_per_point(RfmTransformer(model, o), c.lon, c.lat, 0.002);
  RfmModel corrected = model;
  AffineCorrection a;
  a.row = {1.0, 0.001, 1.25};
  a.col = {-0.002, 1.001, -0.5};
  corrected.affine_correction = a;
  expect_batch_is_per_point(RfmTransformer(corrected, with_dem()), c.lon, c.lat, 0.002);
}

TEST(GdalRfmTransformer, ApproximationIsCheckedAndChunkingIndependent) {
  GDALAllRegister();
  // Ground -> image along "rows" of lon: x = column index of a 1e-5 deg grid.
  void* rfm = gdal::create_transformer(
      std::make_unique<RfmTransformer>(read_model(sample("ortho_affine.json")), with_dem()));
  // A base transformer: output-grid pixel (col + 0.5, row + 0.5) -> image.
  static void* s_rfm = nullptr;
  s_rfm = rfm;
  GDALTransformerFunc base = [](void*, int, int n, double* x, double* y, double* z,
                                int* ok) -> int {
    for (int i = 0; i < n; ++i) {
      x[i] = 6.9925 + x[i] * 2e-5;
      y[i] = 45.0035 - y[i] * 2e-5;
    }
    return gdal::transform(s_rfm, TRUE, n, x, y, z, ok);
  };
  gdal::ApproxOptions o;  // 0.01 px, knots every 16
  // Not owned: pass a dummy handle that approx never destroys (we free it).
  auto* a = static_cast<GDALTransformerInfo*>(gdal::create_approx_transformer(base, nullptr, o));
  double worst = 0;
  for (double row : {10.5, 120.5, 260.5}) {
    const int n = 700;
    std::vector<double> ex(n), ey(n), ez(n, 0.0), ax(n), ay(n), az(n, 0.0);
    std::vector<int> eok(n), aok(n);
    for (int i = 0; i < n; ++i) ex[i] = ax[i] = i + 0.5, ey[i] = ay[i] = row;
    base(nullptr, TRUE, n, ex.data(), ey.data(), ez.data(), eok.data());
    gdal::approx_transform(a, TRUE, n, ax.data(), ay.data(), az.data(), aok.data());
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(aok[i], eok[i]) << i;
      if (eok[i]) worst = std::max(worst, std::hypot(ax[i] - ex[i], ay[i] - ey[i]));
    }
    // The same columns asked for in pieces give bit-identical values.
    for (int start : {0, 7, 333, 650}) {
      const int m = std::min(37, n - start);
      std::vector<double> px(m), py(m, row), pz(m, 0.0);
      std::vector<int> pok(m);
      for (int i = 0; i < m; ++i) px[i] = start + i + 0.5;
      gdal::approx_transform(a, TRUE, m, px.data(), py.data(), pz.data(), pok.data());
      for (int i = 0; i < m; ++i) {
        EXPECT_EQ(px[i], ax[start + i]);
        EXPECT_EQ(py[i], ay[start + i]);
      }
    }
  }
  EXPECT_LE(worst, 0.01);
  EXPECT_GT(worst, 0.0);  // it did approximate
  GDALDestroyTransformer(a);
  GDALDestroyTransformer(rfm);
}

}  // namespace

namespace {

using namespace rfm;

// A model in UTM 32N (EPSG:32632), closed form: col = 299.5 + 300 (L + 0.15 H)
// + 0.5, row = 199.5 + 200 (-P + 0.05 H) + 0.5, L = (E - E0) / 600,
// P = (N - N0) / 400, H = (h - 500) / 500.
constexpr double kE0 = 342369.36, kN0 = 4984896.17;

std::string utm_model_json() {
  auto zeros = [](std::initializer_list<double> head) {
    std::string s = "[";
    int i = 0;
    for (double v : head) s += (i++ ? ", " : "") + std::to_string(v);
    for (; i < 20; ++i) s += ", 0";
    return s + "]";
  };
  return std::string(R"({"format": "rfm-model", "version": 1, "ground_crs": "EPSG:32632",
    "pixel_convention": "rpc00b-center",
    "normalization": {"line_off": 199.5, "samp_off": 299.5, "lat_off": 4984896.17,
      "lon_off": 342369.36, "height_off": 500, "line_scale": 200, "samp_scale": 300,
      "lat_scale": 400, "lon_scale": 600, "height_scale": 500},
    "line_num_coeff": )") +
         zeros({0, 0, -1, 0.05}) + R"(, "line_den_coeff": )" + zeros({1}) +
         R"(, "samp_num_coeff": )" + zeros({0, 1, 0, 0.15}) + R"(, "samp_den_coeff": )" +
         zeros({1}) + "}";
}

TEST(RfmTransformer, ModelInAProjectedGroundCrs) {
  GDALAllRegister();
  const RfmModel m = parse_json_model(utm_model_json(), "utm.json");
  ASSERT_EQ(m.ground_crs, "EPSG:32632");
  EXPECT_EQ(parse_json_model(format_json_model(m), "again").ground_crs, "EPSG:32632");
  RfmTransformerOptions o;
  o.heights.constant = 600.0;
  const RfmTransformer t(m, o);
  // Independent UTM coordinates through OGR.
  OGRSpatialReferenceH wgs = OSRNewSpatialReference(nullptr), utm = OSRNewSpatialReference(nullptr);
  OSRSetFromUserInput(wgs, "EPSG:4326");
  OSRSetFromUserInput(utm, "EPSG:32632");
  OSRSetAxisMappingStrategy(wgs, OAMS_TRADITIONAL_GIS_ORDER);
  OSRSetAxisMappingStrategy(utm, OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformationH ct = OCTNewCoordinateTransformation(wgs, utm);
  for (double lon : {6.997, 7.0, 7.004})
    for (double lat : {44.998, 45.0, 45.002}) {
      double e = lon, n = lat, h = 600.0;
      ASSERT_TRUE(OCTTransform(ct, 1, &e, &n, &h));
      const double H = (600.0 - 500.0) / 500.0;
      const double col = 299.5 + 300 * ((e - kE0) / 600 + 0.15 * H) + 0.5;
      const double row = 199.5 + 200 * (-(n - kN0) / 400 + 0.05 * H) + 0.5;
      double p = 0, l = 0;
      ASSERT_TRUE(t.ground_to_image(lon, lat, 0.0, p, l));
      EXPECT_NEAR(p, col, 1e-6);
      EXPECT_NEAR(l, row, 1e-6);
      GroundPoint g;
      ASSERT_TRUE(t.image_to_ground(p, l, 0.0, g));
      EXPECT_NEAR(g.lon, lon, 1e-10);
      EXPECT_NEAR(g.lat, lat, 1e-10);
    }
  OCTDestroyCoordinateTransformation(ct);
  OSRDestroySpatialReference(wgs);
  OSRDestroySpatialReference(utm);
  const GroundBox d = t.lonlat_domain();
  EXPECT_LT(d.min_lon, 6.993);
  EXPECT_GT(d.max_lon, 7.007);
  EXPECT_LT(d.min_lat, 44.997);
  EXPECT_GT(d.max_lat, 45.003);
  // The batch form (one PROJ call) maps as the single points.
  expect_batch_is_per_point(t, 7.0, 45.0, 0.003);
  // On the DEM: the line of sight meets the terrain (fixed-point iteration).
  const RfmTransformer td(m, with_dem());
  expect_batch_is_per_point(td, 7.0, 45.0, 0.003);
  GroundPoint g;
  ASSERT_TRUE(td.image_to_ground(250.0, 150.0, 0.0, g));
  EXPECT_NEAR(g.height, td.dem()->sample(g.lon, g.lat).height, 1e-5);
  double p = 0, l = 0;
  ASSERT_TRUE(td.ground_to_image(g.lon, g.lat, 0.0, p, l));
  EXPECT_NEAR(p, 250.0, 1e-5);
  EXPECT_NEAR(l, 150.0, 1e-5);
  // RPB cannot hold it.
  test::TempDir dir;
  try {
    write_model(m, dir.file("m.RPB"), false);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ground CRS"), std::string::npos) << e.what();
  }
  // Nor can GDAL's RPC: attach refuses.
  test::write_blank_geotiff(dir.file("img.tif"), 20, 10);
  try {
    attach_model(m, dir.file("img.tif"), AttachAs::Rpb, false);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ground CRS"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("img.RPB")));
  // A vertical CRS is not a ground CRS.
  std::string bad = utm_model_json();
  bad.replace(bad.find("EPSG:32632"), 10, "EPSG:5773");
  try {
    parse_json_model(bad, "bad.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json, key ground_crs"), std::string::npos)
        << e.what();
  }
}

}  // namespace

namespace {

using namespace rfm;

// The linear part of the sample model inverted: a fitted inverse RFM that is
// close but not exact (the model has quadratic terms and denominators).
InverseRfm linear_inverse(const RfmModel& m) {
  const double a0 = m.samp_num[0], a1 = m.samp_num[1], a2 = m.samp_num[2], a3 = m.samp_num[3];
  const double b0 = m.line_num[0], b1 = m.line_num[1], b2 = m.line_num[2], b3 = m.line_num[3];
  const double det = a1 * b2 - a2 * b1;
  // [L P] = A^-1 ([u v] - [a0 b0] - [a3 b3] h); terms 0: 1, 1: u, 2: v, 3: h.
  InverseRfm inv;
  inv.lon_num = {(-b2 * a0 + a2 * b0) / det, b2 / det, -a2 / det, (-b2 * a3 + a2 * b3) / det};
  inv.lat_num = {(b1 * a0 - a1 * b0) / det, -b1 / det, a1 / det, (b1 * a3 - a1 * b3) / det};
  inv.lon_den = {1.0};
  inv.lat_den = {1.0};
  return inv;
}

TEST(RfmTransformer, FittedInverseRfmIsTheNewtonStart) {
  GDALAllRegister();
  RfmModel plain = read_model(sample("ortho_image.RPB"));
  RfmModel with = plain;
  with.inverse = linear_inverse(plain);
  // JSON keeps it.
  const RfmModel back = parse_json_model(format_json_model(with), "inv.json");
  ASSERT_TRUE(back.inverse.has_value());
  EXPECT_EQ(back.inverse->lat_num, with.inverse->lat_num);
  RfmTransformerOptions o;
  o.heights.constant = 700.0;
  const RfmTransformer t0(plain, o), t1(back, o);
  // Far off (50 domain widths): the same solution, after more Newton steps,
  // which shows the start is used.
  RfmModel far = plain;
  far.inverse = linear_inverse(plain);
  far.inverse->lon_num[0] += 50.0;
  const RfmTransformer t2(far, o);
  int away_converged = 0;
  for (double line : {10.0, 200.0, 390.0})
    for (double pixel : {15.0, 300.0, 590.0}) {
      GroundPoint g0, g1;
      ASSERT_TRUE(t0.image_to_ground(pixel, line, 0.0, g0));
      ASSERT_TRUE(t1.image_to_ground(pixel, line, 0.0, g1));
      // The same exact solution from another start.
      EXPECT_NEAR(g1.lon, g0.lon, 1e-11);
      EXPECT_NEAR(g1.lat, g0.lat, 1e-11);
      const InverseResult near = t1.solve_inverse(pixel, line, 700.0);
      const InverseResult away = t2.solve_inverse(pixel, line, 700.0);
      ASSERT_TRUE(near.ok());
      if (away.ok()) {
        ++away_converged;
        EXPECT_NEAR(away.ground.lon, g0.lon, 1e-11);
        EXPECT_GT(away.iterations, near.iterations);
      }
    }
  EXPECT_GT(away_converged, 0);
  // A start within the domain but poor (shifted by half the domain) still
  // converges to the exact solution.
  RfmModel poor = plain;
  poor.inverse = linear_inverse(plain);
  poor.inverse->lat_num[0] += 0.5;
  const RfmTransformer t3(poor, o);
  GroundPoint g0, g3;
  ASSERT_TRUE(t0.image_to_ground(123.0, 321.0, 0.0, g0));
  ASSERT_TRUE(t3.image_to_ground(123.0, 321.0, 0.0, g3));
  EXPECT_NEAR(g3.lat, g0.lat, 1e-11);
  // Bad JSON names the key.
  std::string bad = format_json_model(with);
  const std::size_t at = bad.find("\"lon_num_coeff\": [");
  ASSERT_NE(at, std::string::npos);
  bad.insert(at + 18, "\"x\", ");
  try {
    parse_json_model(bad, "x.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.json, key inverse.lon_num_coeff"), std::string::npos)
        << e.what();
  }
}

}  // namespace
