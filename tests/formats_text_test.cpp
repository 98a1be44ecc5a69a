// The text RPC formats against real files and GDAL 3.6.2 itself: every real
// file parses and evaluates like GDAL's transformer built from the RPC domain
// GDAL reads when the file is staged as a sidecar; what we write is read back
// by GDAL bit-identically; JSON round-trips bit-exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "formats/alos_rpc_format.hpp"
#include "formats/json_model_format.hpp"
#include "formats/rpb_format.hpp"
#include "formats/rpc_txt_format.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

namespace fs = std::filesystem;

enum class Reader { Rpb, Txt, Alos };

/// A real file and how GDAL 3.6.2 must see it (../shared/data/README.md,
/// "GDAL 3.6.2 checks"): the blank image's name and each sidecar's name.
struct RealFile {
  const char* label;
  const char* path;  // relative to the shared data folder
  Reader reader;
  const char* image;                                          // blank GeoTIFF name
  std::vector<std::pair<std::string, std::string>> sidecars;  // shared file -> staged name
};

const std::vector<RealFile>& real_files() {
  static const std::vector<RealFile> files = {
      {"DigitalGlobe md_dg.RPB",
       "rpc/gdal_autotest/md_dg.RPB",
       Reader::Rpb,
       "X.tif",
       {{"rpc/gdal_autotest/md_dg.RPB", "X.RPB"}}},
      {"GeoEye md_ge_rgb_0010000_rpc.txt",
       "rpc/gdal_autotest/md_ge_rgb_0010000_rpc.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/gdal_autotest/md_ge_rgb_0010000_rpc.txt", "X_rpc.txt"}}},
      {"OrbView md_ov_rpc.txt",
       "rpc/gdal_autotest/md_ov_rpc.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/gdal_autotest/md_ov_rpc.txt", "X_rpc.txt"}}},
      {"IKONOS test_rpc.txt",
       "rpc/gdal_autotest/test_rpc.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/gdal_autotest/test_rpc.txt", "X_rpc.txt"}}},
      {"IKONOS rpcm rpc_IKONOS.txt",
       "rpc/rpcm/rpc_IKONOS.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/rpcm/rpc_IKONOS.txt", "X_rpc.txt"}}},
      {"Planet L1A",
       "rpc/rpcm/rpc_PLANET_L1A.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/rpcm/rpc_PLANET_L1A.txt", "X_RPC.TXT"}}},
      {"Planet L1B",
       "rpc/rpcm/rpc_PLANET_L1B.txt",
       Reader::Txt,
       "X.tif",
       {{"rpc/rpcm/rpc_PLANET_L1B.txt", "X_RPC.TXT"}}},
      {"SkySat",
       "rpc/rpcm/20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT",
       Reader::Txt,
       "X.tif",
       {{"rpc/rpcm/20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT", "X_RPC.TXT"}}},
      {"KOMPSAT md_kompsat.rpc",
       "rpc/gdal_autotest/md_kompsat.rpc",
       Reader::Txt,
       "X.tif",
       {{"rpc/gdal_autotest/md_kompsat.rpc", "X.rpc"},
        {"rpc/gdal_autotest/md_kompsat.txt", "X.txt"}}},
      {"EROS md_eros.rpc",
       "rpc/gdal_autotest/md_eros.rpc",
       Reader::Txt,
       "X.tif",
       {{"rpc/gdal_autotest/md_eros.rpc", "X.rpc"}, {"rpc/gdal_autotest/md_eros.pass", "X.pass"}}},
      {"ALOS RPC-md_alos.txt",
       "rpc/gdal_autotest/RPC-md_alos.txt",
       Reader::Alos,
       "IMG-x.tif",
       {{"rpc/gdal_autotest/RPC-md_alos.txt", "RPC-x.txt"},
        {"rpc/gdal_autotest/summary.txt", "summary.txt"}}},
  };
  return files;
}

RfmModel read_with(Reader r, const std::string& path) {
  switch (r) {
    case Reader::Rpb:
      return read_rpb(path);
    case Reader::Txt:
      return read_rpc_txt(path);
    case Reader::Alos:
      return read_alos_rpc(path);
  }
  throw Error(ErrorKind::Usage, {}, "test: unknown reader");
}

/// The RPC domain GDAL reads from `sidecars` staged next to a blank GeoTIFF.
KeyValues gdal_domain_of_staged(const test::TempDir& dir, const std::string& image,
                                const std::vector<std::pair<std::string, std::string>>& sidecars) {
  for (const auto& [from, to] : sidecars)
    fs::copy_file(from, dir.file(to), fs::copy_options::overwrite_existing);
  test::write_blank_geotiff(dir.file(image), 16, 16);
  return test::gdal_rpc_domain(dir.file(image));
}

/// Largest |ours - GDAL| (pixels) on an 11 x 11 x 5 grid over offset +- scale.
double max_difference_to_gdal(const RfmModel& model, const KeyValues& gdal_domain) {
  const test::GdalRpcOracle gdal(gdal_domain);
  const Normalization& n = model.norm;
  double worst = 0.0;
  int compared = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 4; ++k) {
        const GroundPoint g{n.lon_off + std::fabs(n.lon_scale) * (-1.0 + 0.2 * i),
                            n.lat_off + std::fabs(n.lat_scale) * (-1.0 + 0.2 * j),
                            n.height_off + std::fabs(n.height_scale) * (-1.0 + 0.5 * k)};
        ImagePoint ref;
        EXPECT_TRUE(gdal.ground_to_image(g, ref)) << g.lon << " " << g.lat << " " << g.height;
        const ImagePoint ours = ground_to_image(model, g);
        if (!std::isfinite(ref.col) || !std::isfinite(ours.col)) {
          ADD_FAILURE() << "non-finite result at " << g.lon << " " << g.lat << " " << g.height;
          continue;
        }
        worst = std::max({worst, std::fabs(ours.col - ref.col), std::fabs(ours.row - ref.row)});
        ++compared;
      }
  EXPECT_EQ(compared, 605);
  return worst;
}

/// Offsets, scales and coefficients compared with == (bit-identical up to
/// the sign of zero).
void expect_same_numbers(const RfmModel& a, const RfmModel& b, const std::string& label) {
  SCOPED_TRACE(label);
  EXPECT_EQ(a.norm.line_off, b.norm.line_off);
  EXPECT_EQ(a.norm.samp_off, b.norm.samp_off);
  EXPECT_EQ(a.norm.lat_off, b.norm.lat_off);
  EXPECT_EQ(a.norm.lon_off, b.norm.lon_off);
  EXPECT_EQ(a.norm.height_off, b.norm.height_off);
  EXPECT_EQ(a.norm.line_scale, b.norm.line_scale);
  EXPECT_EQ(a.norm.samp_scale, b.norm.samp_scale);
  EXPECT_EQ(a.norm.lat_scale, b.norm.lat_scale);
  EXPECT_EQ(a.norm.lon_scale, b.norm.lon_scale);
  EXPECT_EQ(a.norm.height_scale, b.norm.height_scale);
  for (int i = 0; i < kTermCount; ++i) {
    EXPECT_EQ(a.line_num[i], b.line_num[i]) << "LINE_NUM_COEFF_" << i + 1;
    EXPECT_EQ(a.line_den[i], b.line_den[i]) << "LINE_DEN_COEFF_" << i + 1;
    EXPECT_EQ(a.samp_num[i], b.samp_num[i]) << "SAMP_NUM_COEFF_" << i + 1;
    EXPECT_EQ(a.samp_den[i], b.samp_den[i]) << "SAMP_DEN_COEFF_" << i + 1;
  }
}

std::size_t longest_line(const std::string& text) {
  std::size_t longest = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) longest = std::max(longest, line.size());
  return longest;
}

std::string slurp(const std::string& path) {
  return read_text_file(path);
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

// ---------------------------------------------------------------------------
// Real files: our reader agrees with GDAL's reader and transformer.

TEST(FormatsText, RealFilesAgreeWithGdal) {
  for (const RealFile& f : real_files()) {
    SCOPED_TRACE(f.label);
    const RfmModel ours = read_with(f.reader, test::shared_data(f.path));
    EXPECT_EQ(ours.source_path, test::shared_data(f.path));
    const test::TempDir dir;
    std::vector<std::pair<std::string, std::string>> sidecars;
    for (const auto& [from, to] : f.sidecars) sidecars.emplace_back(test::shared_data(from), to);
    const KeyValues domain = gdal_domain_of_staged(dir, f.image, sidecars);
    ASSERT_FALSE(domain.empty()) << "GDAL found no RPC domain";
    // The same numbers GDAL reads (GDAL keeps the text; CPLAtof-like parsing
    // of it through our RPC-domain mapping must give the same doubles).
    expect_same_numbers(ours, model_from_rpc_metadata(domain, "GDAL domain"), f.label);
    EXPECT_LE(max_difference_to_gdal(ours, domain), 1e-9);
  }
}

TEST(FormatsText, KnownValuesOfRealFiles) {
  // Spot values typed from the files, so a reader that shifts fields fails.
  const RfmModel dg = read_rpb(test::shared_data("rpc/gdal_autotest/md_dg.RPB"));
  EXPECT_EQ(dg.norm.line_off, 812.0);
  EXPECT_EQ(dg.norm.lat_scale, 0.0150);
  EXPECT_EQ(dg.err_bias, 1.49);
  EXPECT_EQ(dg.err_rand, 0.58);
  EXPECT_EQ(dg.line_num[0], -6.181087E-03);
  EXPECT_EQ(dg.samp_den[9], -2.387648E-07);
  EXPECT_EQ(dg.line_num[19], -9.876127E-08);
  EXPECT_EQ(dg.source_format, "RPB");

  const RfmModel ge =
      read_rpc_txt(test::shared_data("rpc/gdal_autotest/md_ge_rgb_0010000_rpc.txt"));
  EXPECT_EQ(ge.norm.line_off, 3754.0);
  EXPECT_EQ(ge.norm.height_off, 86.0);
  EXPECT_EQ(ge.line_num[2], -1.009752051699543E+00);
  EXPECT_EQ(ge.denominator(), Denominator::Common);

  const RfmModel ikonos = read_rpc_txt(test::shared_data("rpc/rpcm/rpc_IKONOS.txt"));
  EXPECT_EQ(ikonos.err_bias, 3.31);
  EXPECT_EQ(ikonos.err_rand, 0.5);

  const RfmModel kompsat = read_rpc_txt(test::shared_data("rpc/gdal_autotest/md_kompsat.rpc"));
  EXPECT_EQ(kompsat.norm.samp_off, 1874.88);
  EXPECT_EQ(kompsat.line_num[2], -1.173219179951515e+000);

  const RfmModel planet = read_rpc_txt(test::shared_data("rpc/rpcm/rpc_PLANET_L1A.txt"));
  EXPECT_EQ(planet.norm.line_off, 540.400296515938);
  EXPECT_EQ(planet.norm.lat_scale, -0.0234);  // negative in the file, kept

  const RfmModel alos = read_alos_rpc(test::shared_data("rpc/gdal_autotest/RPC-md_alos.txt"));
  EXPECT_EQ(alos.norm.line_off, 4000.0);
  EXPECT_EQ(alos.norm.samp_off, 3639.0);
  EXPECT_EQ(alos.norm.lon_off, 32.0758);
  EXPECT_EQ(alos.norm.height_scale, 3158.0);
  EXPECT_EQ(alos.line_num[0], -3.910052E-4);
  EXPECT_EQ(alos.line_den[0], 1.0);
  EXPECT_EQ(alos.samp_den[19], 0.0);
  EXPECT_EQ(alos.samp_num[19], -8.016227E-9);
  EXPECT_EQ(alos.err_bias, -1.0);  // ALOS files carry no error estimates
  EXPECT_EQ(alos.source_format, "ALOS_RPC");
}

TEST(FormatsText, ReadersAcceptWhatGdalAccepts) {
  // CR LF line ends, C and # comments, <unit> words and any letter case in
  // an RPB (CPLKeywordParser accepts all of them).
  const std::string rpb_path = test::shared_data("rpc/gdal_autotest/md_dg.RPB");
  const RfmModel rpb = read_rpb(rpb_path);
  std::string variant;
  for (char c : slurp(rpb_path)) variant += c == '\n' ? std::string("\r\n") : std::string(1, c);
  variant = "/* a comment\r\n over two lines */\r\n# and another\r\n" + variant;
  variant = replace_once(variant, "lineOffset = 812;", "LINEOFFSET = 812 <pixels>;");
  variant = replace_once(variant, "BEGIN_GROUP = IMAGE", "begin_group = IMAGE");
  variant = replace_once(variant, "-6.181087E-03,\r\n", "-6.181087E-03 /* c */ ,\r\n");
  expect_same_numbers(rpb, parse_rpb(variant, "variant.RPB"), "RPB variant");

  // '=' as the separator, lower-case keys and CR CR LF line ends in a
  // `KEY: value` file (GDAL's CSLFetchNameValue accepts them).
  const std::string txt_path = test::shared_data("rpc/gdal_autotest/test_rpc.txt");
  const RfmModel txt = read_rpc_txt(txt_path);
  std::string t;
  for (char c : slurp(txt_path)) t += c == '\n' ? std::string("\r\r\n") : std::string(1, c);
  t = replace_once(t, "LINE_OFF: ", "line_off=");
  t = replace_once(t, "SAMP_NUM_COEFF_7: ", "Samp_Num_Coeff_7 =\t");
  expect_same_numbers(txt, parse_rpc_txt(t, "variant_RPC.TXT"), "RPC text variant");
}

TEST(FormatsText, DigitalGlobeXmlRpbBlockMatchesRpbFile) {
  // md_dg_2.XML holds the same RPC as md_dg.RPB; GDAL must read equal numbers.
  const RfmModel rpb = read_rpb(test::shared_data("rpc/gdal_autotest/md_dg.RPB"));
  const test::TempDir dir;
  const KeyValues domain = gdal_domain_of_staged(
      dir, "X.tif", {{test::shared_data("rpc/gdal_autotest/md_dg_2.XML"), "X.XML"}});
  ASSERT_FALSE(domain.empty());
  EXPECT_LE(max_difference_to_gdal(rpb, domain), 1e-9);
}

// ---------------------------------------------------------------------------
// Round trips through our writers and GDAL's readers.

RfmModel synthetic_model(std::uint32_t seed) {
  // Coefficients with full 17-digit mantissas over many decades, so shortest
  // round-trip printing is exercised rather than short literals.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-12, 0);
  RfmModel m;
  m.norm = {5000.123456789012,
            6000.987654321098,
            45.12345678901234,
            7.987654321098765,
            512.3456789,
            5000.5,
            6000.25,
            0.0512345678901234,
            0.0723456789012345,
            623.25};
  for (Coefficients* c : {&m.line_num, &m.line_den, &m.samp_num, &m.samp_den})
    for (int i = 0; i < kTermCount; ++i) (*c)[i] = u(rng) * std::pow(10.0, e(rng));
  m.line_num[2] = -1.0 + u(rng) * 1e-3;
  m.samp_num[1] = 1.0 + u(rng) * 1e-3;
  m.line_den[0] = 1.0;
  m.samp_den[0] = 1.0 + u(rng) * 1e-9;
  m.err_bias = 2.25;
  m.err_rand = 0.125;
  return m;
}

std::vector<std::pair<std::string, RfmModel>> round_trip_models() {
  std::vector<std::pair<std::string, RfmModel>> models;
  for (const RealFile& f : real_files())
    models.emplace_back(f.label, read_with(f.reader, test::shared_data(f.path)));
  for (std::uint32_t seed = 1; seed <= 3; ++seed)
    models.emplace_back("synthetic " + std::to_string(seed), synthetic_model(seed));
  return models;
}

TEST(FormatsText, RpbRoundTripThroughGdalIsBitIdentical) {
  for (const auto& [label, original] : round_trip_models()) {
    SCOPED_TRACE(label);
    const std::string text = format_rpb(original);
    EXPECT_LE(longest_line(text), 100u);
    EXPECT_EQ(text.find("pixels"), std::string::npos);
    const test::TempDir dir;
    write_file_atomically(dir.file("Y.RPB"), text, false);
    test::write_blank_geotiff(dir.file("Y.tif"), 16, 16);
    const KeyValues domain = test::gdal_rpc_domain(dir.file("Y.tif"));
    ASSERT_FALSE(domain.empty()) << "GDAL did not read the RPB we wrote:\n" << text;
    const RfmModel back = model_from_rpc_metadata(domain, "GDAL domain");
    expect_same_numbers(original, back, label);
    EXPECT_EQ(back.err_bias, original.err_bias);
    EXPECT_EQ(back.err_rand, original.err_rand);
    EXPECT_LE(max_difference_to_gdal(original, domain), 1e-9);
    // And our own reader reads it back identically too.
    expect_same_numbers(original, read_rpb(dir.file("Y.RPB")), label + " (our reader)");
  }
}

TEST(FormatsText, RpcTxtRoundTripThroughGdalIsBitIdentical) {
  for (const auto& [label, original] : round_trip_models()) {
    SCOPED_TRACE(label);
    const std::string text = format_rpc_txt(original);
    EXPECT_LE(longest_line(text), 100u);
    EXPECT_EQ(text.find("pixels"), std::string::npos);
    const test::TempDir dir;
    write_file_atomically(dir.file("Y_RPC.TXT"), text, false);
    test::write_blank_geotiff(dir.file("Y.tif"), 16, 16);
    const KeyValues domain = test::gdal_rpc_domain(dir.file("Y.tif"));
    ASSERT_FALSE(domain.empty()) << "GDAL did not read the _RPC.TXT we wrote:\n" << text;
    const RfmModel back = model_from_rpc_metadata(domain, "GDAL domain");
    expect_same_numbers(original, back, label);
    EXPECT_EQ(back.err_bias, original.err_bias);
    EXPECT_LE(max_difference_to_gdal(original, domain), 1e-9);
    expect_same_numbers(original, read_rpc_txt(dir.file("Y_RPC.TXT")), label + " (our reader)");
  }
}

TEST(FormatsText, JsonRoundTripIsBitExact) {
  for (auto [label, original] : round_trip_models()) {
    SCOPED_TRACE(label);
    original.ground_validity = original.ground_domain();
    original.image_validity = ImageBox{0.5, 16000.5, 0.0, 9000.0};
    const test::TempDir dir;
    write_file_atomically(dir.file("m.json"), format_json_model(original), false);
    const RfmModel back = read_json_model(dir.file("m.json"));
    expect_same_numbers(original, back, label);
    EXPECT_EQ(back.err_bias, original.err_bias);
    EXPECT_EQ(back.err_rand, original.err_rand);
    ASSERT_TRUE(back.ground_validity.has_value());
    EXPECT_EQ(back.ground_validity->min_lon, original.ground_validity->min_lon);
    EXPECT_EQ(back.ground_validity->max_height, original.ground_validity->max_height);
    ASSERT_TRUE(back.image_validity.has_value());
    EXPECT_EQ(back.image_validity->min_col, 0.5);
    EXPECT_EQ(back.image_validity->max_col, 16000.5);
    EXPECT_EQ(back.image_validity->min_row, 0.0);
    EXPECT_EQ(back.image_validity->max_row, 9000.0);
    EXPECT_EQ(back.source_format, "JSON");
    EXPECT_EQ(back.source_path, dir.file("m.json"));
    // The JSON model evaluates like GDAL on the original's RPC domain.
    EXPECT_LE(max_difference_to_gdal(back, rpc_metadata_from_model(original)), 1e-9);
  }
}

TEST(FormatsText, JsonRoundTripsExtremeDoubles) {
  RfmModel m = synthetic_model(7);
  const double values[] = {
      5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1,     1.0 / 3.0,
      -0.0,   123456789012345678.0,    9007199254740993.0,     4.35e-17};
  for (int i = 0; i < 9; ++i) m.line_num[10 + i] = values[i];
  const RfmModel back = parse_json_model(format_json_model(m), "extreme.json");
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(back.line_num[10 + i], values[i]) << i;
    EXPECT_EQ(std::signbit(back.line_num[10 + i]), std::signbit(values[i])) << i;
  }
}

TEST(FormatsText, JsonDocumentStatesConventions) {
  const RfmModel m = read_rpb(test::shared_data("rpc/gdal_autotest/md_dg.RPB"));
  const std::string text = format_json_model(m);
  EXPECT_NE(text.find("\"format\": \"rfm-model\""), std::string::npos);
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
  EXPECT_NE(text.find("\"ground_crs\": \"EPSG:4979\""), std::string::npos);
  EXPECT_NE(text.find("\"pixel_convention\": \"rpc00b-center\""), std::string::npos);
  EXPECT_NE(text.find("\"denominator\": \"separate\""), std::string::npos);
  EXPECT_NE(text.find("\"order\": 3"), std::string::npos);
}

std::string minimal_json(const std::string& extra = "") {
  // An affine model written by hand, as a user would.
  return R"({
  "format": "rfm-model", "version": 1, "pixel_convention": "rpc00b-center",
  "normalization": {"line_off": 100, "samp_off": 200, "lat_off": 45, "lon_off": 7,
                    "height_off": 0, "line_scale": 100, "samp_scale": 200,
                    "lat_scale": 0.1, "lon_scale": 0.1, "height_scale": 500},
  "line_num_coeff": [0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
  "line_den_coeff": [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
  "samp_num_coeff": [0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
  "samp_den_coeff": [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0])" +
         extra + "\n}\n";
}

TEST(FormatsText, JsonHandWrittenModelAndReservedKeys) {
  const RfmModel m =
      parse_json_model(minimal_json(R"(, "ground_crs": "EPSG:4979", "comment": "hand written",
         "variant": {"order": 1, "denominator": "none"},
         "affine_correction": {"row": [1, 0, 0], "col": [0, 1, 0]}, "inverse": {}, "fit_report": {"rms": 0.1})"),
                       "hand.json");
  // Closed form: col = 200 + 200 * L + 0.5, row = 100 - 100 * P + 0.5.
  const ImagePoint p = ground_to_image(m, {7.05, 44.95, 0.0});
  EXPECT_NEAR(p.col, 200.0 + 200.0 * 0.5 + 0.5, 1e-9);
  EXPECT_NEAR(p.row, 100.0 + 100.0 * 0.5 + 0.5, 1e-9);
  EXPECT_EQ(m.err_bias, -1.0);
  EXPECT_FALSE(m.ground_validity.has_value());
}

// ---------------------------------------------------------------------------
// Bad inputs: the message names the file and the key and says what was
// expected.

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("NOT rfm::Error: ") + e.what();
  }
  return "no error";
}

void expect_error(const std::function<void()>& f, std::vector<std::string> needles) {
  const std::string message = error_of(f);
  for (const std::string& n : needles)
    EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' not in: " << message;
}

const std::string kJunk(
    "\x7f"
    "ELF\x02\x01\x01\x00\x00\x00\x00\x00\x00\x00\x00\x00\x03\x00>",
    20);

TEST(FormatsTextErrors, Rpb) {
  const std::string good = slurp(test::shared_data("rpc/gdal_autotest/md_dg.RPB"));
  const std::string f = "bad.RPB";
  auto parse = [&](const std::string& text) { return [=] { parse_rpb(text, f); }; };
  expect_error(parse(replace_once(good, "\tlineScale = 938;\n", "")),
               {f, "missing key lineScale", "a number is required"});
  // 19 and 21 coefficients.
  expect_error(parse(replace_once(good, "\t\t\t+3.510113E-02,\n", "")),
               {f, "line 17, key lineNumCoef", "expected 20 coefficients, found 19"});
  expect_error(parse(replace_once(good, "\t\t\t+3.510113E-02,\n", "\t\t\t+3.510113E-02,\n1,\n")),
               {f, "key lineNumCoef", "expected 20 coefficients, found 21"});
  expect_error(parse(replace_once(good, "lineOffset = 812;", "lineOffset = abc;")),
               {f, "line 7, key lineOffset", "expected a finite number", "'abc'"});
  expect_error(parse(replace_once(good, "latScale =    0.0150;", "latScale = NaN;")),
               {f, "key latScale", "expected a finite number", "'NaN'"});
  expect_error(parse(replace_once(good, "longScale =    0.0225;", "longScale = inf;")),
               {f, "key longScale", "expected a finite number", "'inf'"});
  expect_error(parse(replace_once(good, "longScale =    0.0225;", "longScale = 1e999;")),
               {f, "key longScale", "expected a finite number"});
  expect_error(parse(replace_once(good, "+1.012973E+00", "NaN")),
               {f, "key sampNumCoef", "coefficient 2 is not a finite number", "'NaN'"});
  expect_error(parse(replace_once(good, "sampScale = 1152;", "sampScale = 0;")),
               {f, "line 13, key sampScale", "scale must not be zero"});
  expect_error(parse(good.substr(0, good.size() / 2)),
               {f, "key lineDenCoef", "not closed", "expected ')'", "truncated"});
  expect_error(parse(good.substr(0, good.size() - 5)), {f, "truncated", "END;"});
  expect_error(parse(""), {f, "empty", "expected an RPB file"});
  expect_error(parse(" \n\t\r\n"), {f, "empty"});
  expect_error(parse(kJunk), {f, "binary data", "expected an RPB file"});
  expect_error(parse(minimal_json()), {f, "line 1", "expected '='", "expected an RPB file"});
  expect_error(parse(replace_once(good, "lineNumCoef = (", "lineNumCoef = 5; junk = (")),
               {f, "key lineNumCoef", "expected a list of 20 numbers"});
  expect_error([] { read_rpb("/nonexistent/dir/x.RPB"); }, {"/nonexistent/dir/x.RPB", "cannot"});
}

TEST(FormatsTextErrors, RpcTxt) {
  const std::string good = slurp(test::shared_data("rpc/gdal_autotest/test_rpc.txt"));
  const std::string f = "bad_RPC.TXT";
  auto parse = [&](const std::string& text) { return [=] { parse_rpc_txt(text, f); }; };
  const std::string line_scale = good.substr(good.find("LINE_SCALE:"));
  const std::string line_scale_line = line_scale.substr(0, line_scale.find('\n') + 1);
  expect_error(parse(replace_once(good, line_scale_line, "")),
               {f, "missing key LINE_SCALE", "a number is required"});
  const std::size_t c20 = good.find("LINE_NUM_COEFF_20:");
  const std::string c20_line = good.substr(c20, good.find('\n', c20) + 1 - c20);
  expect_error(parse(replace_once(good, c20_line, "")),
               {f, "missing key LINE_NUM_COEFF_20", "LINE_NUM_COEFF_1 ... LINE_NUM_COEFF_20"});
  expect_error(parse(good + "LINE_NUM_COEFF_21: 1.0\n"),
               {f, "line 93, key LINE_NUM_COEFF_21", "exactly 20 terms"});
  expect_error(parse(replace_once(good, "LINE_OFF: +015834.00 pixels", "LINE_OFF: twelve")),
               {f, "line 1, key LINE_OFF", "expected a finite number", "'twelve'"});
  expect_error(parse(replace_once(good, "LAT_SCALE: +00.07150000 degrees", "LAT_SCALE: nan")),
               {f, "key LAT_SCALE", "expected a finite number", "'nan'"});
  expect_error(parse(replace_once(good, "LAT_SCALE: +00.07150000 degrees", "LAT_SCALE: -Inf")),
               {f, "key LAT_SCALE", "expected a finite number", "'-Inf'"});
  const std::size_t c5 = good.find("SAMP_DEN_COEFF_5: ") + 18;
  std::string bad_coeff = good;
  bad_coeff.replace(c5, good.find('\n', c5) - c5, "1.0 2.0");
  expect_error(parse(bad_coeff),
               {f, "key SAMP_DEN_COEFF_5", "expected a finite number", "'1.0 2.0'"});
  expect_error(parse(replace_once(good, "SAMP_SCALE: +013464.00 pixels", "SAMP_SCALE: 0 pixels")),
               {f, "line 7, key SAMP_SCALE", "scale must not be zero"});
  expect_error(parse(good.substr(0, good.size() / 2)), {f, "missing key", "must all be present"});
  expect_error(parse(""), {f, "empty", "expected an RPC text file"});
  expect_error(parse(kJunk), {f, "binary data", "expected an RPC text file"});
  expect_error(parse(slurp(test::shared_data("rpc/gdal_autotest/md_dg.RPB"))),
               {f, "line 18", "expected 'KEY: value'", "expected an RPC text file"});
  expect_error(parse(good + "LINE_OFF: 1\n"), {f, "line 93, key LINE_OFF", "twice"});
}

TEST(FormatsTextErrors, Alos) {
  const std::string good = slurp(test::shared_data("rpc/gdal_autotest/RPC-md_alos.txt"));
  ASSERT_EQ(good.size(), 1026u);
  const std::string f = "RPC-bad.txt";
  auto parse = [&](const std::string& text) { return [=] { parse_alos_rpc(text, f); }; };
  expect_error(parse(good.substr(0, good.size() - 12)),
               {f, "expected 1026 characters", "found 1014", "truncated"});
  expect_error(parse(good + "+1.000000E+0"), {f, "expected 1026 characters", "found 1038"});
  std::string s = good;
  s.replace(66, 12, "abcdefghijkl");
  expect_error(parse(s), {f, "columns 67-78, field LINE_NUM_COEFF_1", "expected a finite number"});
  s = good;
  s.replace(66, 12, "+NaN        ");
  expect_error(parse(s), {f, "field LINE_NUM_COEFF_1", "expected a finite number"});
  s = good;
  s.replace(66, 12, "-inf        ");
  expect_error(parse(s), {f, "field LINE_NUM_COEFF_1", "expected a finite number"});
  s = good;
  s.replace(0, 6, "0x4000");
  expect_error(parse(s), {f, "columns 1-6, field LINE_OFF", "expected a finite number"});
  s = good;
  s.replace(39, 5, "00000");
  expect_error(parse(s), {f, "columns 40-44, field SAMP_SCALE", "scale must not be zero"});
  expect_error(parse(""), {f, "empty", "expected an ALOS RPC file"});
  expect_error(parse(kJunk), {f, "binary data"});
  expect_error(parse(slurp(test::shared_data("rpc/gdal_autotest/test_rpc.txt"))),
               {f, "line 1", "expected 1026 characters"});
  // Trailing white space and further lines are ignored, as GDAL does.
  EXPECT_EQ(parse_alos_rpc(good + "  \r\nsecond line\n", f).norm.line_off, 4000.0);
}

TEST(FormatsTextErrors, Json) {
  const std::string good = minimal_json();
  const std::string f = "bad.json";
  auto parse = [&](const std::string& text) { return [=] { parse_json_model(text, f); }; };
  EXPECT_NO_THROW(parse_json_model(good, f));
  expect_error(parse(replace_once(good, "\"line_scale\": 100,", "")),
               {f, "missing key normalization.line_scale", "a number is required"});
  const std::string c20 = "0, 0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]";
  expect_error(
      parse(replace_once(good, c20, "0, -1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]")),
      {f, "key line_num_coeff", "expected 20 coefficients", "found 19"});
  expect_error(parse(replace_once(good, c20, "0, " + c20)),
               {f, "key line_num_coeff", "expected 20 coefficients", "found 21"});
  expect_error(parse(replace_once(
                   good, c20, "0, 0, \"-1\", 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]")),
               {f, "key line_num_coeff[2]", "expected a finite number", "string"});
  expect_error(parse(replace_once(good, "\"lat_scale\": 0.1", "\"lat_scale\": NaN")),
               {f, "key lat_scale", "not valid JSON"});
  expect_error(parse(replace_once(good, "\"lat_scale\": 0.1", "\"lat_scale\": 1e999")),
               {f, "key lat_scale", "not valid JSON", "1e999"});
  expect_error(parse(replace_once(good, "\"lat_scale\": 0.1", "\"lat_scale\": Infinity")),
               {f, "key lat_scale", "not valid JSON"});
  expect_error(parse(replace_once(good, "\"samp_scale\": 200", "\"samp_scale\": 0")),
               {f, "key normalization.samp_scale", "scale must not be zero"});
  expect_error(parse(good.substr(0, good.size() / 2)), {f, "not valid JSON", "line 6"});
  expect_error(parse(good.substr(0, good.size() - 3)), {f, "not valid JSON", "unexpected end"});
  expect_error(parse(""), {f, "empty", "expected an rfm-model JSON document"});
  expect_error(parse(kJunk), {f, "binary data"});
  expect_error(parse(slurp(test::shared_data("rpc/gdal_autotest/md_dg.RPB"))),
               {f, "not valid JSON"});
  expect_error(parse(slurp(test::shared_data("rpc/rpcm/JAX_068_001_RGB.json"))),
               {f, "unknown key", "expected one of"});
  expect_error(parse(replace_once(good, "\"line_off\"", "\"line_of\"")),
               {f, "key normalization.line_of", "unknown key"});
  expect_error(parse(good.substr(0, good.rfind('}')) + ", \"err_biass\": 1}"),
               {f, "key err_biass", "unknown key"});
  expect_error(parse(replace_once(good, "\"rfm-model\"", "\"rpc\"")),
               {f, "key format", "expected \"rfm-model\""});
  expect_error(parse(replace_once(good, "\"version\": 1", "\"version\": 2")),
               {f, "key version", "version 1 only"});
  expect_error(
      parse(replace_once(good, "\"rpc00b-center\"", "\"gdal-corner\"")),
      {f, "key pixel_convention", "expected \"rpc00b-center\"", "centre of the first pixel"});
  expect_error(parse(replace_once(good, ", \"pixel_convention\": \"rpc00b-center\"", "")),
               {f, "missing key pixel_convention"});
  expect_error(parse(minimal_json(R"(, "ground_crs": "EPSG:5773")")),
               {f, "key ground_crs", "EPSG:4979"});
  expect_error(parse(minimal_json(R"(, "variant": {"order": 3, "denominator": "none"})")),
               {f, "key variant.order", "order 1"});
  expect_error(parse(minimal_json(R"(, "variant": {"order": 1, "denominator": "separate"})")),
               {f, "key variant.denominator", "\"none\""});
  expect_error(parse("[1, 2]"), {f, "expected a JSON object"});
}

// ---------------------------------------------------------------------------
// Atomic writes.

std::vector<std::string> folder_entries(const std::string& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, RefusesExistingTargetUnlessOverwrite) {
  const test::TempDir dir;
  const std::string target = dir.file("model.RPB");
  write_file_atomically(target, "first\n", false);
  EXPECT_EQ(read_text_file(target), "first\n");

  expect_error([&] { write_file_atomically(target, "second\n", false); },
               {target, "already exists"});
  // The library names the option that would replace it; the CLI prints its
  // flag, --overwrite (cli_exit_codes_test.cpp).
  try {
    write_file_atomically(target, "second\n", false);
    ADD_FAILURE() << "replaced without overwrite";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(e.location().file, target);
    EXPECT_TRUE(e.location().names_remedy());
    EXPECT_EQ(e.location().key, "overwrite");
  }
  EXPECT_EQ(read_text_file(target), "first\n");
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"model.RPB"});

  write_file_atomically(target, "third\n", true);
  EXPECT_EQ(read_text_file(target), "third\n");
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"model.RPB"});
}

TEST(AtomicFile, FailuresNameThePathAndLeaveNothingBehind) {
  const test::TempDir dir;
  const std::string missing_folder = dir.file("no/such/folder/out.json");
  expect_error([&] { write_file_atomically(missing_folder, "x", true); },
               {missing_folder, "temporary file"});
  fs::create_directory(dir.file("sub"));
  expect_error([&] { write_file_atomically(dir.file("sub"), "x", true); },
               {dir.file("sub"), "is a directory"});
  EXPECT_EQ(folder_entries(dir.path()), std::vector<std::string>{"sub"});
  EXPECT_TRUE(folder_entries(dir.file("sub")).empty());

  expect_error([&] { read_text_file(dir.file("absent.txt")); }, {dir.file("absent.txt")});
  expect_error([&] { read_text_file(dir.file("sub")); }, {dir.file("sub"), "directory"});
}

TEST(AtomicFile, WritesEmptyAndLargeContent) {
  const test::TempDir dir;
  write_file_atomically(dir.file("empty"), "", false);
  EXPECT_EQ(read_text_file(dir.file("empty")), "");
  std::string big(3 * 1024 * 1024 + 7, 'a');
  big[12345] = '\0';
  write_file_atomically(dir.file("big"), big, false);
  EXPECT_EQ(read_text_file(dir.file("big")), big);
}

}  // namespace
}  // namespace rfm
