// Image footprints: the corners of the image (its size from the dataset) on
// the ground at the ends of the height range, `rfm info --geojson` on the
// WorldView-3 and QuickBird crops against GDAL's own RPC transformer applied
// to the image corners, the antimeridian cut, images without a size, the
// validity box that encloses no area.
#include <gdal.h>
#include <gtest/gtest.h>
#include <ogr_api.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "formats/json_model_format.hpp"
#include "rfm/formats/model_image.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/footprint.hpp"
#include "rfm/model/footprint_geojson.hpp"
#include "rfm/model/model_description.hpp"
#include "rfm/util/error.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using nlohmann::json;

// Metres between two lon/lat points a few hundred metres apart (local
// ellipsoidal radii of WGS 84; far below 1 mm of error at this range).
double metres(double lon1, double lat1, double lon2, double lat2) {
  constexpr double a = 6378137.0, e2 = 6.69437999014e-3, kDeg = M_PI / 180.0;
  const double lat = 0.5 * (lat1 + lat2) * kDeg, s = std::sin(lat);
  const double w = std::sqrt(1.0 - e2 * s * s);
  const double n = a / w, m = a * (1.0 - e2) / (w * w * w);
  const double dlon = std::remainder(lon2 - lon1, 360.0);
  return std::hypot(dlon * kDeg * n * std::cos(lat), (lat2 - lat1) * kDeg * m);
}

// Twice the signed area of a closed ring, positive counter-clockwise.
double signed_area2(const json& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i)
    a += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
         ring[i + 1][0].get<double>() * ring[i][1].get<double>();
  return a;
}

// `rfm info --geojson IMAGE`: one Polygon per height, closed, counter-
// clockwise, whose vertices are GDAL's RPC transformer applied to the image
// corners (0,0), (w,0), (w,h), (0,h) at that height, within 1 m (in fact far
// closer: both iterate to convergence; GDAL 3.6's iteration does not always
// reach 1e-9 px, 1e-6 px it does). Returns the largest difference.
double check_image_geojson(const std::string& image, int width, int height) {
  int rc = -1;
  const std::string out = test::stdout_of(test::kCli + " info --geojson '" + image + "'", &rc);
  EXPECT_EQ(rc, 0) << out;
  const json fc = json::parse(out);
  EXPECT_EQ(fc["type"], "FeatureCollection");
  const json& features = fc["features"];
  EXPECT_EQ(features.size(), 2u);
  const KeyValues kv = test::gdal_rpc_domain(image);
  const test::GdalRpcOracle gdal(kv, {"RPC_PIXEL_ERROR_THRESHOLD=1e-6", "RPC_MAX_ITERATIONS=100"});
  const RfmModel m = model_from_rpc_metadata(kv, image);
  const GroundBox domain = m.ground_domain();
  const double corners[4][2] = {
      {0.0, 0.0}, {1.0 * width, 0.0}, {1.0 * width, 1.0 * height}, {0.0, 1.0 * height}};
  double worst = 0.0;
  for (std::size_t f = 0; f < features.size(); ++f) {
    const json& feature = features[f];
    const double h = feature["properties"]["height"].get<double>();
    EXPECT_DOUBLE_EQ(h, f == 0 ? domain.min_height : domain.max_height);
    EXPECT_EQ(feature["geometry"]["type"], "Polygon");
    const json& ring = feature["geometry"]["coordinates"][0];
    EXPECT_EQ(ring.size(), 5u);
    EXPECT_EQ(ring.front(), ring.back()) << "a closed ring";
    EXPECT_GT(signed_area2(ring), 0.0) << "the exterior ring runs counter-clockwise";
    // Each GDAL corner is one vertex of the ring, in lon, lat order.
    for (const auto& c : corners) {
      GroundPoint g;
      EXPECT_TRUE(gdal.image_to_ground({c[0], c[1]}, h, g));
      double nearest = 1e30;
      for (std::size_t v = 0; v + 1 < ring.size(); ++v)
        nearest = std::min(
            nearest, metres(ring[v][0].get<double>(), ring[v][1].get<double>(), g.lon, g.lat));
      EXPECT_LT(nearest, 1.0) << image << " corner " << c[0] << " " << c[1] << " at " << h;
      worst = std::max(worst, nearest);
    }
  }
  return worst;
}

TEST(ImageFootprint, WorldView3CropMatchesGdal) {
  const std::string image = test::shared_data("rpc/shareloc/wv3_20.NTF");
  const double worst = check_image_geojson(image, 500, 500);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  ::testing::Test::RecordProperty("max_difference_m", buf);
  // GDAL reads it: two features with valid polygons (GEOS) of about
  // 150-200 m a side.
  test::TempDir dir;
  const std::string path = dir.file("footprint.geojson");
  ASSERT_EQ(test::run_command(test::kCli + " info --geojson '" + image + "' > '" + path + "'"), 0);
  GDALDatasetH ds = GDALOpenEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRLayerH layer = GDALDatasetGetLayer(ds, 0);
  EXPECT_EQ(OGR_L_GetFeatureCount(layer, TRUE), 2);
  OGR_L_ResetReading(layer);
  while (OGRFeatureH feature = OGR_L_GetNextFeature(layer)) {
    OGRGeometryH g = OGR_F_GetGeometryRef(feature);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(wkbFlatten(OGR_G_GetGeometryType(g)), wkbPolygon);
    EXPECT_TRUE(OGR_G_IsValid(g));
    OGR_F_Destroy(feature);
  }
  GDALClose(ds);
  // The 500 x 500 crop at 0.3 m: about 150-200 m a side, not the 14 km of
  // the normalization box.
  int rc = -1;
  const json j = json::parse(test::stdout_of(test::kCli + " info --json '" + image + "'", &rc));
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(j["footprint"]["from"], "image");
  EXPECT_EQ(j["footprint"]["image_box"]["max_col"], 500.0);
  const json& c = j["footprint"]["low"]["corners"];
  const double side = metres(c[0][0], c[0][1], c[1][0], c[1][1]);
  EXPECT_GT(side, 100.0);
  EXPECT_LT(side, 300.0);
}

TEST(ImageFootprint, QuickBirdCropMatchesGdal) {
  const double worst =
      check_image_geojson(test::shared_data("rpc/orthority/qb2_basic1b.tif"), 850, 1450);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", worst);
  ::testing::Test::RecordProperty("max_difference_m", buf);
}

TEST(ImageFootprint, ModelWithoutImageUsesItsNormalizationBox) {
  // An .RPB alone has no image: the footprint is that of the normalization
  // box, and says so.
  int rc = -1;
  const json j =
      json::parse(test::stdout_of(test::kCli + " info --json '" + test::kDgRpb + "'", &rc));
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(j["footprint"]["from"], "normalization box");
  const RfmModel m = read_model(test::kDgRpb);
  EXPECT_DOUBLE_EQ(j["footprint"]["image_box"]["min_col"].get<double>(),
                   m.norm.samp_off - m.norm.samp_scale + 0.5);
  const std::string text = test::stdout_of(test::kCli + " info '" + test::kDgRpb + "'", &rc);
  EXPECT_NE(text.find("Footprint of the normalization box"), std::string::npos) << text;
}

TEST(ImageFootprint, ImageValidityBoxWhenTheModelHasOne) {
  RfmModel m = read_model(test::kDgRpb);
  m.image_validity = ImageBox{10.0, 110.0, 20.0, 220.0};
  const ModelDescription d = describe_model(m);
  EXPECT_EQ(d.footprint_from, ModelDescription::FootprintImage::Validity);
  EXPECT_DOUBLE_EQ(d.footprints[0].image[2].col, 110.0);
  EXPECT_DOUBLE_EQ(d.footprints[0].image[2].row, 220.0);
  // The image itself, when known, wins.
  const ModelDescription di = describe_model(m, ImageBox{0.0, 50.0, 0.0, 60.0});
  EXPECT_EQ(di.footprint_from, ModelDescription::FootprintImage::Image);
  EXPECT_DOUBLE_EQ(di.footprint_high[2].lon, di.footprints[1].ground[2].lon);
  EXPECT_DOUBLE_EQ(di.footprints[1].image[2].row, 60.0);
}

TEST(ImageFootprint, CornersAreTheInverseAtEachHeight) {
  // Independent check: the forward model maps each ground corner back onto
  // its image corner, at the footprint's height.
  const RfmModel m = read_model(test::kDgRpb);
  const std::vector<Footprint> f =
      image_footprint(m, ImageBox{0.0, 300.0, 0.0, 200.0}, {-50.0, 400.0});
  ASSERT_EQ(f.size(), 2u);
  for (const Footprint& fp : f) {
    ASSERT_TRUE(fp.complete());
    for (int c = 0; c < 4; ++c) {
      const GroundPoint g{fp.ground[c].lon, fp.ground[c].lat, fp.height};
      const ImagePoint back = ground_to_image(m, g);
      EXPECT_NEAR(back.col, fp.image[c].col, 1e-6);
      EXPECT_NEAR(back.row, fp.image[c].row, 1e-6);
    }
  }
}

TEST(ImageFootprint, AffineCorrectionMovesTheCorners) {
  // A correction of +7 columns: the true image corner (c, r) is the RFM's
  // (c + 7, r).
  RfmModel m = read_model(test::kDgRpb);
  const std::vector<Footprint> plain = image_footprint(m, ImageBox{0.0, 300.0, 0.0, 200.0}, {0.0});
  AffineCorrection a;
  a.col[2] = 7.0;
  m.affine_correction = a;
  const std::vector<Footprint> corrected =
      image_footprint(m, ImageBox{-7.0, 293.0, 0.0, 200.0}, {0.0});
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(corrected[0].ground[c].lon, plain[0].ground[c].lon, 1e-12);
    EXPECT_NEAR(corrected[0].ground[c].lat, plain[0].ground[c].lat, 1e-12);
  }
}

// The RPC of GDAL autotest test_transformer_15 (a 6600 x 4400 image around
// lon 179.9): its footprint crosses the antimeridian.
KeyValues antimeridian_rpc() {
  return {
      {"HEIGHT_OFF", "50"},
      {"HEIGHT_SCALE", "10"},
      {"LAT_OFF", "0"},
      {"LAT_SCALE", "-0.105215174097221"},
      {"LINE_DEN_COEFF",
       "1 0.000113241782375585 -7.43522609681362e-05 3.71535308900828e-08 0.000338102551252493 "
       "4.57912749279076e-07 -7.00823537484445e-08 9.01275640119332e-05 -0.000209723741981335 "
       "4.74972505083506e-09 7.2855438070338e-10 -3.16688523275456e-05 -4.49211037453489e-05 "
       "8.29706981496464e-12 7.58128162744879e-06 6.82536481272507e-07 2.58661007069147e-11 "
       "-3.9697791887986e-08 -5.06502821928986e-08 4.66978771069271e-11"},
      {"LINE_NUM_COEFF",
       "0.00673418095252569 -1.38985626744028 -0.645141238074041 1.4661564574111e-05 "
       "0.00022202101663831 -4.32910472926433e-06 -1.90048143949724e-06 -0.00374486341484218 "
       "-0.00041396053769863 1.14148334846788e-09 -1.20458144309064e-07 -0.00618122456017927 "
       "-0.00783023711720404 1.32704635552568e-09 -0.0032532225011433 -0.00355239507036451 "
       "6.20315160857432e-10 -4.75170167074672e-07 1.37652348819162e-07 9.53393990126859e-12"},
      {"LINE_OFF", "2191.17012189569"},
      {"LINE_SCALE", "2197.23749680132"},
      {"LONG_OFF", "179.9"},
      {"LONG_SCALE", "0.124705315627701"},
      {"SAMP_DEN_COEFF",
       "1 2.1759243891474e-05 -5.96367842636917e-06 6.03714873685079e-09 -0.000109764869260479 "
       "4.67786228725161e-07 -4.22013004308237e-07 0.000110379633112327 -0.00011679427405351 "
       "9.30515192365439e-09 1.09243100743555e-09 -3.29956656106618e-05 -4.1918167733603e-05 "
       "2.78076356769406e-11 -4.57011012884097e-06 -1.01453844685279e-05 2.60244039950836e-11 "
       "-3.52960090220746e-08 -4.49975439524006e-08 1.80641651820794e-11"},
      {"SAMP_NUM_COEFF",
       "-0.000776008179693209 -0.380692820465227 1.0647540743599 1.72660888229082e-06 "
       "0.0028311896140173 -1.0466632896253e-06 3.17728359468736e-06 -0.000150466834838251 "
       "0.000566231304705376 -7.34786296240808e-11 5.90340934437437e-07 -0.00169917056998316 "
       "-0.00231193494979752 -2.71280972480264e-09 0.00482224415396017 0.00596164573794891 "
       "7.58464598771136e-09 -1.46075167736497e-07 -4.64652272450397e-07 -5.59268858101854e-13"},
      {"SAMP_OFF", "3300.0420831968"},
      {"SAMP_SCALE", "3295.90302088781"},
  };
}

TEST(ImageFootprint, AntimeridianFootprintIsCutInTwo) {
  const KeyValues kv = antimeridian_rpc();
  const RfmModel m = model_from_rpc_metadata(kv, "transformer_15");
  const std::vector<Footprint> f = image_footprint(m, ImageBox{0.0, 6600.0, 0.0, 4400.0}, {50.0});
  ASSERT_TRUE(f[0].complete());
  const json fc = json::parse(footprints_to_geojson(f, "transformer_15", ""));
  const json& geometry = fc["features"][0]["geometry"];
  ASSERT_EQ(geometry["type"], "MultiPolygon") << geometry.dump();
  ASSERT_EQ(geometry["coordinates"].size(), 2u);
  double area = 0.0;
  int on_cut = 0;
  for (const json& polygon : geometry["coordinates"]) {
    const json& ring = polygon[0];
    EXPECT_EQ(ring.front(), ring.back());
    EXPECT_GT(signed_area2(ring), 0.0);
    for (const json& p : ring) {
      EXPECT_GE(p[0].get<double>(), -180.0);
      EXPECT_LE(p[0].get<double>(), 180.0);
      if (std::fabs(std::fabs(p[0].get<double>()) - 180.0) < 1e-12) ++on_cut;
    }
    area += std::fabs(signed_area2(ring));
  }
  EXPECT_GE(on_cut, 4) << "both parts end on the antimeridian";
  // The two parts together cover the uncut quadrilateral (shoelace with
  // continuous longitudes).
  double whole = 0.0;
  std::array<double, 4> lon{};
  for (int c = 0; c < 4; ++c)
    lon[c] = c == 0 ? f[0].ground[0].lon
                    : lon[c - 1] + std::remainder(f[0].ground[c].lon - lon[c - 1], 360.0);
  for (int c = 0; c < 4; ++c)
    whole += lon[c] * f[0].ground[(c + 1) % 4].lat - lon[(c + 1) % 4] * f[0].ground[c].lat;
  EXPECT_NEAR(area, std::fabs(whole), 1e-9 * std::fabs(whole));
  // Each corner agrees with GDAL's RPC transformer (longitudes modulo 360).
  const test::GdalRpcOracle gdal(kv, {"RPC_PIXEL_ERROR_THRESHOLD=1e-6", "RPC_MAX_ITERATIONS=100"});
  for (int c = 0; c < 4; ++c) {
    GroundPoint g;
    ASSERT_TRUE(gdal.image_to_ground(f[0].image[c], 50.0, g));
    EXPECT_LT(metres(g.lon, g.lat, f[0].ground[c].lon, f[0].ground[c].lat), 1.0) << c;
  }
}

TEST(ImageFootprint, FailedCornerGivesNullGeometry) {
  Footprint f;
  f.height = 10.0;
  // Top-left (1, 2), top-right (2, 2), bottom-right (2, 1), bottom-left (1, 1):
  // clockwise, as the corners of a north-up image are.
  for (int c = 0; c < 4; ++c) f.ground[c] = {1.0 + (c == 1 || c == 2), 2.0 - (c >= 2), 10.0};
  f.status[3] = InverseStatus::Diverged;
  const json fc = json::parse(footprints_to_geojson({f}, "x", ""));
  EXPECT_TRUE(fc["features"][0]["geometry"].is_null());
  EXPECT_EQ(fc["features"][0]["properties"]["failed_corners"][0]["corner"], "bottom-left");
  // With the corner back: the unit square, made counter-clockwise.
  f.status[3] = InverseStatus::Converged;
  const json ok = json::parse(footprints_to_geojson({f}, "x", ""));
  EXPECT_EQ(ok["features"][0]["geometry"]["coordinates"][0],
            json::parse("[[1.0,1.0],[2.0,1.0],[2.0,2.0],[1.0,2.0],[1.0,1.0]]"));
}

TEST(ImageFootprint, GeoJsonRefusesAProjectedGround) {
  Footprint f;
  try {
    footprints_to_geojson({f}, "utm.json", "EPSG:32631");
    FAIL() << "expected rfm::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Unsupported);
    EXPECT_NE(std::string(e.what()).find("EPSG:32631"), std::string::npos) << e.what();
  }
}

TEST(ImageFootprint, DegenerateValidityBoxIsIgnoredWithAWarning) {
  // All-zero MIN/MAX LAT/LONG, as in GDAL autotest test_transformer_14.
  KeyValues kv = test::gdal_rpc_domain(test::shared_data("rpc/gdal_autotest/byte_rpc.tif"));
  const RfmModel plain = model_from_rpc_metadata(kv, "byte_rpc.tif");
  for (const char* k : {"MIN_LAT", "MAX_LAT", "MIN_LONG", "MAX_LONG"}) kv.emplace_back(k, "0");
  const RfmModel zero = model_from_rpc_metadata(kv, "byte_rpc.tif");
  const ModelDescription d = describe_model(zero);
  EXPECT_TRUE(d.degenerate_validity_box);
  EXPECT_DOUBLE_EQ(d.ground_domain.min_lon, plain.ground_domain().min_lon);
  EXPECT_DOUBLE_EQ(d.ground_domain.max_lat, plain.ground_domain().max_lat);
  bool warned = false;
  for (const std::string& w : d.warnings)
    warned = warned || w.find("encloses no area") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_FALSE(describe_model(plain).degenerate_validity_box);
  // Through the command line: a VRT image whose RPC domain has the zero box.
  test::TempDir dir;
  std::string vrt =
      "<VRTDataset rasterXSize=\"20\" rasterYSize=\"20\">\n<Metadata domain=\"RPC\">\n";
  for (const auto& [k, v] : kv) vrt += "<MDI key=\"" + k + "\">" + v + "</MDI>\n";
  vrt += "</Metadata>\n<VRTRasterBand dataType=\"Byte\" band=\"1\"/>\n</VRTDataset>\n";
  const std::string path = dir.file("zero_box.vrt");
  test::write_all(path, vrt);
  std::string out;
  ASSERT_EQ(test::run_command(test::kCli + " info '" + path + "'", &out), 0) << out;
  EXPECT_NE(out.find("Warning: the validity box (MIN_LONG 0, MAX_LONG 0, MIN_LAT 0, MAX_LAT 0)"),
            std::string::npos)
      << out;
}

TEST(ImageFootprint, ImageBeyondTheNormalizationBoxIsTold) {
  // md_dg.RPB's normalization box spans columns -301.5 .. 2002.5: an image of
  // 5000 x 1700 px reaches far beyond it, one of 1700 x 1700 does not.
  const RfmModel m = read_model(test::kDgRpb);
  auto told = [](const ModelDescription& d) {
    for (const std::string& w : d.warnings)
      if (w.find("beyond the model's normalization box") != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(told(describe_model(m, ImageBox{0.0, 5000.0, 0.0, 1700.0})));
  EXPECT_FALSE(told(describe_model(m, ImageBox{0.0, 1700.0, 0.0, 1700.0})));
  // The real crops lie inside theirs.
  for (const char* image : {"rpc/shareloc/wv3_20.NTF", "rpc/orthority/qb2_basic1b.tif"}) {
    std::string out;
    ASSERT_EQ(test::run_command(test::kCli + " info '" + test::shared_data(image) + "'", &out), 0);
    EXPECT_EQ(out.find("Warning"), std::string::npos) << out;
  }
}

TEST(ImageFootprint, ImageBoxOfTheModelsSource) {
  // A model read from an image knows the image's size; one read from a
  // sidecar or a model file does not.
  const std::optional<ImageBox> qb =
      image_box_of_model_source(read_model(test::shared_data("rpc/orthority/qb2_basic1b.tif")));
  ASSERT_TRUE(qb.has_value());
  EXPECT_EQ(qb->max_col, 850.0);
  EXPECT_EQ(qb->max_row, 1450.0);
  EXPECT_EQ(qb->min_col, 0.0);
  EXPECT_FALSE(image_box_of_model_source(read_model(test::kDgRpb)).has_value());
  EXPECT_FALSE(image_box_of_model_source(read_model(test::shared_data("rpc/rpcm/rpc_PLEIADES.xml")))
                   .has_value());
}

TEST(ImageFootprint, AntimeridianThroughTheCommandLine) {
  // The transformer_15 image as a VRT: `rfm info --geojson` cuts both
  // footprints, and GDAL reads them back as valid MultiPolygons.
  test::TempDir dir;
  std::string vrt =
      "<VRTDataset rasterXSize=\"6600\" rasterYSize=\"4400\">\n<Metadata domain=\"RPC\">\n";
  for (const auto& [k, v] : antimeridian_rpc()) vrt += "<MDI key=\"" + k + "\">" + v + "</MDI>\n";
  vrt += "</Metadata>\n<VRTRasterBand dataType=\"Byte\" band=\"1\"/>\n</VRTDataset>\n";
  const std::string image = dir.file("antimeridian.vrt"), path = dir.file("fp.geojson");
  test::write_all(image, vrt);
  ASSERT_EQ(test::run_command(test::kCli + " info --geojson '" + image + "' > '" + path + "'"), 0);
  GDALDatasetH ds = GDALOpenEx(path.c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr);
  ASSERT_NE(ds, nullptr);
  OGRLayerH layer = GDALDatasetGetLayer(ds, 0);
  EXPECT_EQ(OGR_L_GetFeatureCount(layer, TRUE), 2);
  OGR_L_ResetReading(layer);
  while (OGRFeatureH feature = OGR_L_GetNextFeature(layer)) {
    OGRGeometryH g = OGR_F_GetGeometryRef(feature);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(wkbFlatten(OGR_G_GetGeometryType(g)), wkbMultiPolygon);
    EXPECT_EQ(OGR_G_GetGeometryCount(g), 2);
    EXPECT_TRUE(OGR_G_IsValid(g));
    OGREnvelope e;
    OGR_G_GetEnvelope(g, &e);
    EXPECT_DOUBLE_EQ(e.MinX, -180.0);
    EXPECT_DOUBLE_EQ(e.MaxX, 180.0);
    OGR_F_Destroy(feature);
  }
  GDALClose(ds);
}

TEST(ImageFootprint, ProjectedGroundCrsInItsOwnCoordinates) {
  // A closed-form model in UTM 32N: col = 300 + 300 (L + 0.15 H),
  // row = 200 + 200 (-P + 0.05 H) (GDAL convention), L = (E - E0) / 600,
  // P = (N - N0) / 400, H = (h - 500) / 500.
  auto coefficients = [](std::initializer_list<double> head) {
    std::string s = "[";
    int i = 0;
    for (double v : head) s += (i++ ? ", " : "") + std::to_string(v);
    for (; i < 20; ++i) s += ", 0";
    return s + "]";
  };
  const std::string text =
      std::string(R"({"format": "rfm-model", "version": 1, "ground_crs": "EPSG:32632",
    "pixel_convention": "rpc00b-center",
    "normalization": {"line_off": 199.5, "samp_off": 299.5, "lat_off": 4984896.17,
      "lon_off": 342369.36, "height_off": 500, "line_scale": 200, "samp_scale": 300,
      "lat_scale": 400, "lon_scale": 600, "height_scale": 500},
    "line_num_coeff": )") +
      coefficients({0, 0, -1, 0.05}) + R"(, "line_den_coeff": )" + coefficients({1}) +
      R"(, "samp_num_coeff": )" + coefficients({0, 1, 0, 0.15}) + R"(, "samp_den_coeff": )" +
      coefficients({1}) + "}";
  const RfmModel m = parse_json_model(text, "utm.json");
  const ModelDescription d = describe_model(m, ImageBox{100.0, 500.0, 100.0, 300.0});
  // Bottom-left (100, 300) at h = 0 (H = -1): L = -2/3 + 0.15, P = -0.5 - 0.05.
  EXPECT_NEAR(d.footprints[0].ground[3].lon, 342369.36 + 600.0 * (-2.0 / 3.0 + 0.15), 1e-6);
  EXPECT_NEAR(d.footprints[0].ground[3].lat, 4984896.17 + 400.0 * (-0.5 - 0.05), 1e-6);
  // Eastings are not wrapped as longitudes: inside its box, nothing told.
  for (const std::string& w : d.warnings)
    EXPECT_EQ(w.find("beyond the model's normalization box"), std::string::npos) << w;
  const ModelDescription wide = describe_model(m, ImageBox{0.0, 1200.0, 0.0, 400.0});
  bool told = false;
  for (const std::string& w : wide.warnings)
    told = told || w.find("beyond the model's normalization box") != std::string::npos;
  EXPECT_TRUE(told);
}

}  // namespace
}  // namespace rfm
