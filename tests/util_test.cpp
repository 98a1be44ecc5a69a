// The util layer's shared pieces where the copies they replace disagreed: the
// number reader (strtod-based copies took hexadecimal and followed the
// locale), the JSON string escaper (one copy escaped nothing, one dropped
// control characters), the text helpers, and the geodesy (ECEF conversions
// against PROJ, the longitude wrap).
#include <gtest/gtest.h>
#include <proj.h>

#include <clocale>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "rfm/fit/tikhonov_regularization.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/geodesy.hpp"
#include "rfm/util/json_text.hpp"
#include "rfm/util/metres_per_degree.hpp"
#include "rfm/util/number_text.hpp"
#include "rfm/util/text.hpp"
#include "rfm/util/vec3.hpp"
#include "util/proj_handles.hpp"

namespace rfm {
namespace {

// ---- numbers ---------------------------------------------------------------

TEST(NumberText, ParsesTheWholeTextAsOneFiniteNumber) {
  EXPECT_EQ(parse_double("1e3"), 1000.0);
  EXPECT_EQ(parse_double(" 5"), 5.0);
  EXPECT_EQ(parse_double("5 \t\r\n"), 5.0);
  EXPECT_EQ(parse_double("+003754.00"), 3754.0);
  EXPECT_EQ(parse_double("-.5E-2"), -0.005);
  EXPECT_EQ(parse_double("7."), 7.0);
  EXPECT_EQ(parse_double("0.1"), 0.1);
  EXPECT_EQ(parse_double("+003754.00 pixels", true), 3754.0);
  for (const char* bad : {"",      "  ",   "5x",       "5 x",  "x5",    "nan",   "NaN",     "-nan",
                          "inf",   "-inf", "infinity", "0x10", "0x1p3", "1e400", "-1e400",  "1,5",
                          "1.5.2", "1e",   "1e+",      ".",    "+",     "--1",   "5 pixels"})
    EXPECT_FALSE(parse_double(bad).has_value()) << "'" << bad << "'";
  // A unit is one word of letters after the number, nothing else.
  EXPECT_FALSE(parse_double("5 pixels 2", true).has_value());
  EXPECT_FALSE(parse_double("5 px2", true).has_value());
}

TEST(NumberText, ErrorNamesWhereAndWhat) {
  EXPECT_EQ(parse_finite_number(" -2.5 ", {"a.txt", 3, "HEIGHT_OFF"}), -2.5);
  try {
    parse_finite_number("5x", {"a.txt", 3, "HEIGHT_OFF"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidContent);
    EXPECT_EQ(e.location().key, "HEIGHT_OFF");
    EXPECT_STREQ(e.what(), "a.txt, line 3, key HEIGHT_OFF: expected a finite number, found '5x'");
  }
}

TEST(NumberText, ShortestRoundTripText) {
  for (double v : {0.1, 1.0 / 3.0, -1e-300, 123456789.123, 5e-324}) {
    const std::string text = format_double(v);
    EXPECT_EQ(parse_double(text), v) << text;
  }
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(1000.0), "1000");
}

// Sets LC_NUMERIC for the scope of a test and restores the previous one.
class NumericLocale {
 public:
  explicit NumericLocale(const char* name) {
    const char* old = std::setlocale(LC_NUMERIC, nullptr);
    previous_ = old ? old : "C";
    active_ = std::setlocale(LC_NUMERIC, name) != nullptr;
  }
  ~NumericLocale() { std::setlocale(LC_NUMERIC, previous_.c_str()); }
  bool active() const { return active_; }

 private:
  std::string previous_;
  bool active_ = false;
};

// What every reader of numbers must give whatever the locale: the checks run
// in a locale with a decimal comma when the machine has one.
void expect_locale_independent_numbers() {
  EXPECT_EQ(parse_double("1.5"), 1.5);
  EXPECT_FALSE(parse_double("1,5").has_value());
  EXPECT_EQ(parse_double("-2.25e-1"), -0.225);
  EXPECT_EQ(format_double(1.5), "1.5");
  // Formerly strtod-based: "0.25" read as 0 followed by junk under a comma
  // locale, and hexadecimal was accepted.
  const Regularization r = regularization_from_string("0.25");
  EXPECT_EQ(r.mode, Regularization::Mode::Fixed);
  EXPECT_EQ(r.lambda, 0.25);
  EXPECT_THROW(regularization_from_string("0x1p-2"), Error);
  EXPECT_THROW(regularization_from_string("0,25"), Error);
}

TEST(NumberText, IndependentOfADecimalCommaLocale) {
  // Installed, or else the copy the build compiled (tests/CMakeLists.txt).
  if (!NumericLocale("de_DE.UTF-8").active()) setenv("LOCPATH", RFM_TEST_LOCALE_DIR, 1);
  const NumericLocale german("de_DE.UTF-8");
  if (!german.active()) {
    const NumericLocale c_utf8("C.UTF-8");
    expect_locale_independent_numbers();
    GTEST_SKIP() << "the locale de_DE.UTF-8 is not installed: checked under "
                 << (c_utf8.active() ? "C.UTF-8" : "C") << " only, no decimal comma";
  }
  // The locale really has a decimal comma: strtod follows it.
  ASSERT_EQ(std::string(std::localeconv()->decimal_point), ",");
  EXPECT_EQ(std::strtod("1,5", nullptr), 1.5);
  expect_locale_independent_numbers();
}

// ---- JSON strings ----------------------------------------------------------

TEST(JsonText, EscapesWhatJsonRequires) {
  EXPECT_EQ(json_quoted("plain"), "\"plain\"");
  EXPECT_EQ(json_quoted("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_quoted("\n\t\r\b\f"), "\"\\n\\t\\r\\b\\f\"");
  EXPECT_EQ(json_quoted(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(json_quoted(std::string("a\0b", 3)), "\"a\\u0000b\"");
  EXPECT_EQ(json_quoted("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 as it is
}

TEST(JsonText, KeysAndPathsRoundTripThroughAJsonParser) {
  const std::string odd[] = {"out/\"quoted\".json",
                             "C:\\models\\scene.RPB",
                             "tab\there",
                             std::string("ctl\x01\x02\x1f end", 10),
                             "line\nbreak",
                             "d\xc3\xa9j\xc3\xa0 vu.tif",
                             ""};
  for (const std::string& s : odd) {
    const std::string doc = "{" + json_quoted(s) + ": " + json_quoted(s) + "}";
    const nlohmann::json j = nlohmann::json::parse(doc);  // throws if invalid
    ASSERT_EQ(j.size(), 1u) << doc;
    EXPECT_EQ(j.begin().key(), s) << doc;
    EXPECT_EQ(j.begin().value().get<std::string>(), s) << doc;
  }
}

// ---- text ------------------------------------------------------------------

TEST(Text, AsciiHelpers) {
  EXPECT_EQ(trim(" \t\r\n\v\fKEY: v \t\r"), "KEY: v");
  EXPECT_EQ(trim("   "), "");
  EXPECT_EQ(to_lower("Scene_RPC.TXT"), "scene_rpc.txt");
  EXPECT_EQ(to_upper("lineOffset"), "LINEOFFSET");
  // Bytes outside ASCII are left alone (no locale-dependent folding).
  EXPECT_EQ(to_lower("\xc3\x89T\xc3\x89"), "\xc3\x89t\xc3\x89");
  EXPECT_TRUE(iequals("LINE_NUM_COEFF", "line_num_coeff"));
  EXPECT_FALSE(iequals("LINE_OFF", "LINE_OFF_"));
  EXPECT_FALSE(iequals("a", "b"));
  EXPECT_TRUE(iends_with("scene.RPB", ".rpb"));
  EXPECT_TRUE(iends_with(".rpb", ".RPB"));
  EXPECT_FALSE(iends_with("rpb", ".rpb"));
  EXPECT_FALSE(iends_with("scene.rpb.txt", ".rpb"));
}

// ---- geodesy ---------------------------------------------------------------

TEST(Geodesy, Wgs84Constants) {
  const Ellipsoid wgs84;
  EXPECT_EQ(wgs84.semi_major, 6378137.0);
  EXPECT_NEAR(wgs84.semi_minor, 6356752.314245, 1e-6);
  const double f = 1.0 / wgs84::kInverseFlattening;
  EXPECT_NEAR(wgs84::kEccentricitySquared, f * (2.0 - f), 1e-14);
  EXPECT_NEAR(wgs84.eccentricity_squared(), wgs84::kEccentricitySquared, 1e-14);
  EXPECT_EQ(wgs84::kEarthRotationRate, 7.2921150e-5);
  // At the equator: M pi / 180 and a pi / 180, M = a (1 - e^2).
  EXPECT_NEAR(metres_per_degree(0.0).north, 110574.2758, 1e-3);
  EXPECT_NEAR(metres_per_degree(0.0).east, 111319.4908, 1e-3);
}

// Geodetic -> ECEF agrees with PROJ to the last bit; ECEF -> geodetic agrees
// with PROJ's inverse to 1e-6 m at terrestrial heights. Above them PROJ's
// closed-form inverse drifts (4 mm at 700 km) while the iterated one here
// gives the point back: there it is checked against the truth.
TEST(Geodesy, EcefConversionsAgreeWithProj) {
  detail::ProjContextPtr ctx(proj_context_create());
  detail::PjPtr raw(proj_create_crs_to_crs(ctx.get(), "EPSG:4979", "EPSG:4978", nullptr));
  ASSERT_TRUE(raw) << detail::proj_error(ctx.get());
  detail::PjPtr pj(proj_normalize_for_visualization(ctx.get(), raw.get()));  // lon, lat order
  ASSERT_TRUE(pj) << detail::proj_error(ctx.get());
  const Ellipsoid wgs84;
  // 1e-11 degree is about 1e-6 m on the ground.
  double worst_xyz = 0.0, worst_h = 0.0, worst_deg = 0.0, worst_truth_h = 0.0,
         worst_truth_deg = 0.0;
  for (double lat : {-89.999, -60.0, -33.3, -0.5, 0.0, 12.25, 45.0, 71.8, 89.9999})
    for (double lon : {-180.0, -120.5, -0.001, 0.0, 37.7, 144.9557, 179.999})
      for (double h : {-420.0, 0.0, 650.0, 8848.0, 700000.0}) {
        const PJ_COORD c = proj_trans(pj.get(), PJ_FWD, proj_coord(lon, lat, h, 0));
        const Vec3 p = geodetic_to_ecef(wgs84, {lon, lat, h});
        worst_xyz = std::max({worst_xyz, std::fabs(p.x - c.xyz.x), std::fabs(p.y - c.xyz.y),
                              std::fabs(p.z - c.xyz.z)});
        const Geodetic g = ecef_to_geodetic(wgs84, {c.xyz.x, c.xyz.y, c.xyz.z});
        // The longitude is undefined at the poles.
        const bool has_lon = std::fabs(lat) < 89.99;
        worst_truth_h = std::max(worst_truth_h, std::fabs(g.height - h));
        worst_truth_deg = std::max(worst_truth_deg, std::fabs(g.lat - lat));
        if (has_lon) worst_truth_deg = std::max(worst_truth_deg, std::fabs(wrap180(g.lon - lon)));
        if (h > 10000.0) continue;
        const PJ_COORD back = proj_trans(pj.get(), PJ_INV, c);
        worst_h = std::max(worst_h, std::fabs(g.height - back.lpz.z));
        worst_deg = std::max(worst_deg, std::fabs(g.lat - back.lpz.phi));
        if (has_lon) worst_deg = std::max(worst_deg, std::fabs(wrap180(g.lon - back.lpz.lam)));
      }
  EXPECT_LT(worst_xyz, 1e-6);
  EXPECT_LT(worst_h, 1e-6);
  EXPECT_LT(worst_deg, 1e-11);
  EXPECT_LT(worst_truth_h, 1e-6);
  EXPECT_LT(worst_truth_deg, 1e-11);
}

TEST(Geodesy, EllipsoidNormalIsTheHeightGradient) {
  const Ellipsoid wgs84;
  for (double lat : {-70.0, 0.0, 33.0, 89.0})
    for (double lon : {-150.0, 0.0, 100.0}) {
      const Vec3 n = ellipsoid_normal(lon, lat);
      EXPECT_NEAR(norm(n), 1.0, 1e-15);
      // One metre along the normal is one metre of height.
      const Vec3 p = geodetic_to_ecef(wgs84, {lon, lat, 100.0});
      const Geodetic up = ecef_to_geodetic(wgs84, along(p, n, 1.0));
      EXPECT_NEAR(up.height, 101.0, 1e-8);
      EXPECT_NEAR(up.lat, lat, 1e-12);
    }
}

TEST(Geodesy, Wrap180) {
  EXPECT_EQ(wrap180(180.0), 180.0);
  EXPECT_EQ(wrap180(-180.0), 180.0);
  EXPECT_EQ(wrap180(180.25), -179.75);
  EXPECT_EQ(wrap180(-180.25), 179.75);
  EXPECT_EQ(wrap180(540.0), 180.0);
  EXPECT_EQ(wrap180(-900.5), 179.5);
  EXPECT_EQ(wrap180(12.5), 12.5);
  const double big = wrap180(1e300);
  EXPECT_TRUE(big > -180.0 && big <= 180.0) << big;
  // Non-finite values pass through (they used to loop for ever at +-inf).
  EXPECT_TRUE(std::isnan(wrap180(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(wrap180(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
}

TEST(Vec3, Operations) {
  const Vec3 x{1, 0, 0}, y{0, 1, 0};
  const Vec3 z = cross(x, y);
  EXPECT_EQ(z.x, 0.0);
  EXPECT_EQ(z.y, 0.0);
  EXPECT_EQ(z.z, 1.0);
  EXPECT_EQ(dot(add(x, y), sub(x, y)), 0.0);
  EXPECT_EQ(norm(scale({3, 4, 0}, 2.0)), 10.0);
  const Vec3 u = unit({0, 3, 4});
  EXPECT_DOUBLE_EQ(u.y, 0.6);
  EXPECT_DOUBLE_EQ(u.z, 0.8);
  const Matrix3 r{{{0, -1, 0}, {1, 0, 0}, {0, 0, 1}}};  // 90 degrees about z
  const Vec3 ry = apply(r, x);
  EXPECT_EQ(ry.y, 1.0);
  const Vec3 back = apply_transposed(r, ry);
  EXPECT_EQ(back.x, 1.0);
  const Matrix3 id = multiply(r, transpose(r));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(id[i][j], i == j ? 1.0 : 0.0);
  EXPECT_FALSE(finite({0, std::nan(""), 0}));
}

}  // namespace
}  // namespace rfm
