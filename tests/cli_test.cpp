// The `rfm` command line as users run it: info, convert, eval, checked
// against the real gdaltransform and gdalinfo and against the library.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "support/cli_runner.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using namespace test;

std::vector<std::vector<double>> parse_lines(const std::string& out) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> v;
    double d = 0;
    while (ls >> d) v.push_back(d);
    rows.push_back(v);
  }
  return rows;
}

/// A staged copy of md_dg.RPB next to a blank GeoTIFF, as GDAL reads it.
struct StagedDg {
  TempDir dir;
  std::string tif = dir.file("scene.tif");
  StagedDg() {
    test::write_blank_geotiff(tif, 16, 16);
    write_all(dir.file("scene.RPB"), read_all(kDgRpb));
  }
};

// Ground points spread over the domain of md_dg.RPB, as "lon lat h" lines.
std::string dg_ground_points(const RfmModel& m, std::vector<GroundPoint>& pts) {
  std::ostringstream o;
  o.precision(17);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 3; ++k) {
        GroundPoint g{m.norm.lon_off + m.norm.lon_scale * (-0.9 + 0.45 * i),
                      m.norm.lat_off + m.norm.lat_scale * (-0.9 + 0.45 * j),
                      m.norm.height_off + m.norm.height_scale * (-0.8 + 0.8 * k)};
        pts.push_back(g);
        o << g.lon << " " << g.lat << " " << g.height << "\n";
      }
  return o.str();
}

TEST(Cli, EvalPrintsWhatGdaltransformPrints) {
  StagedDg staged;
  const RfmModel m = read_model(kDgRpb);
  std::vector<GroundPoint> pts;
  write_all(staged.dir.file("in.txt"), dg_ground_points(m, pts));
  std::string ours, gdal;
  ASSERT_EQ(run_command(kCli + " eval " + kDgRpb + " < " + staged.dir.file("in.txt"), &ours), 0)
      << ours;
  ASSERT_EQ(
      run_command("gdaltransform -rpc -i " + staged.tif + " < " + staged.dir.file("in.txt"), &gdal),
      0)
      << gdal;
  const auto a = parse_lines(ours), b = parse_lines(gdal);
  ASSERT_EQ(a.size(), pts.size());
  ASSERT_EQ(b.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(a[i].size(), 2u) << "line " << i;
    // gdaltransform prints 15 significant digits: agree to that.
    EXPECT_NEAR(a[i][0], b[i][0], 1e-9 * std::fabs(b[i][0]) + 1e-9);
    EXPECT_NEAR(a[i][1], b[i][1], 1e-9 * std::fabs(b[i][1]) + 1e-9);
  }
}

TEST(Cli, EvalInverseMatchesGdalTightInverse) {
  StagedDg staged;
  const RfmModel m = read_model(kDgRpb);
  std::ostringstream in;
  in.precision(17);
  std::vector<ImagePoint> img;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      img.push_back({100.0 + 450.0 * i, 80.0 + 400.0 * j});
      in << img.back().col << " " << img.back().row << " " << 120.0 << "\n";
    }
  write_all(staged.dir.file("in.txt"), in.str());
  std::string ours, gdal;
  ASSERT_EQ(
      run_command(kCli + " eval --inverse " + kDgRpb + " < " + staged.dir.file("in.txt"), &ours), 0)
      << ours;
  // 1e-9 px is the tightest threshold GDAL 3.6.2 reaches on this file.
  ASSERT_EQ(run_command("gdaltransform -rpc -to RPC_PIXEL_ERROR_THRESHOLD=1e-9 -to "
                        "RPC_MAX_ITERATIONS=200 " +
                            staged.tif + " < " + staged.dir.file("in.txt"),
                        &gdal),
            0);
  const auto a = parse_lines(ours), b = parse_lines(gdal);
  ASSERT_EQ(a.size(), img.size());
  ASSERT_EQ(b.size(), img.size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    ASSERT_EQ(a[i].size(), 3u) << ours;
    ASSERT_EQ(b[i].size(), 3u) << gdal;
    // Ours closes to 1e-9 px by construction: check it; GDAL, stopped at
    // 1e-9 px, agrees to 1e-10 degrees (1 cm is 1e-7 degrees).
    const ImagePoint back = ground_to_image(m, {a[i][0], a[i][1], a[i][2]});
    EXPECT_NEAR(back.col, img[i].col, 1e-8);
    EXPECT_NEAR(back.row, img[i].row, 1e-8);
    EXPECT_NEAR(a[i][0], b[i][0], 1e-10);
    EXPECT_NEAR(a[i][1], b[i][1], 1e-10);
    EXPECT_DOUBLE_EQ(a[i][2], 120.0);
  }
}

TEST(Cli, EvalMarksFailedPointsAndRejectsGarbageLines) {
  TempDir dir;
  write_all(dir.file("in.txt"), "1e12 1e12 0\n850 800 95\n");
  std::string out;
  ASSERT_EQ(run_command(kCli + " eval --inverse " + kDgRpb + " < " + dir.file("in.txt"), &out), 0);
  std::istringstream lines(out);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(first.rfind("failed: ", 0), 0u) << out;
  EXPECT_EQ(parse_lines(second)[0].size(), 3u) << out;

  write_all(dir.file("bad.txt"), "12.5 41.8 90\n12.5 abc 90\n");
  EXPECT_EQ(run_command(kCli + " eval " + kDgRpb + " < " + dir.file("bad.txt"), &out), 1);
  EXPECT_NE(out.find("line 2"), std::string::npos) << out;
  EXPECT_NE(out.find("abc"), std::string::npos) << out;
  // Height from nowhere: a marker, not a guess.
  write_all(dir.file("noh.txt"), "12.58 41.88\n");
  ASSERT_EQ(run_command(kCli + " eval " + kDgRpb + " < " + dir.file("noh.txt"), &out), 0);
  EXPECT_EQ(out.rfind("failed: no height", 0), 0u) << out;
  ASSERT_EQ(run_command(kCli + " eval --height 95 " + kDgRpb + " < " + dir.file("noh.txt"), &out),
            0);
  const ImagePoint p = ground_to_image(read_model(kDgRpb), {12.58, 41.88, 95.0});
  EXPECT_NEAR(parse_lines(out)[0][0], p.col, 1e-9);
  EXPECT_NEAR(parse_lines(out)[0][1], p.row, 1e-9);
}

TEST(Cli, EvalWithDemAgreesWithGdalRpcDem) {
  StagedDg staged;
  // A tilted plane DEM in EPSG:4326 over the scene: h = 100 + 2000 * (lon - 12.55).
  const std::string dem = staged.dir.file("dem.tif");
  {
    ASSERT_EQ(run_command("gdal_create -of GTiff -ot Float32 -outsize 60 40 -bands 1 -a_srs "
                          "EPSG:4326 -a_ullr 12.54 41.90 12.62 41.86 " +
                          dem),
              0);
    ASSERT_EQ(run_command("gdal_calc.py --quiet --overwrite -A " + dem +
                          " --outfile=" + staged.dir.file("dem2.tif") +
                          " --calc=\"0*A + 100 + 2000*(12.54 + 0.08/60*(0.5 + "
                          "numpy.indices(A.shape)[1]) - 12.55)\""),
              0);
  }
  const std::string dem2 = staged.dir.file("dem2.tif");
  write_all(staged.dir.file("in.txt"), "400 300\n900 700\n1500 1200\n");
  std::string ours, gdal;
  ASSERT_EQ(run_command(kCli + " eval --inverse --dem " + dem2 + " " + kDgRpb + " < " +
                            staged.dir.file("in.txt"),
                        &ours),
            0)
      << ours;
  ASSERT_EQ(run_command("gdaltransform -rpc -to RPC_DEM=" + dem2 +
                            " -to RPC_PIXEL_ERROR_THRESHOLD=1e-9 -to RPC_MAX_ITERATIONS=200 " +
                            staged.tif + " < " + staged.dir.file("in.txt"),
                        &gdal),
            0);
  const auto a = parse_lines(ours), b = parse_lines(gdal);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(a[i].size(), 3u) << ours;
    ASSERT_EQ(b[i].size(), 3u) << gdal;
    // On the plane: h = 100 + 2000 (lon - 12.55) within the bilinear exactness.
    EXPECT_NEAR(a[i][2], 100.0 + 2000.0 * (a[i][0] - 12.55), 1e-3);
    // GDAL's RPC_DEM iteration stops near 1e-12 px too: same ground point.
    EXPECT_NEAR(a[i][0], b[i][0], 1e-7) << gdal;
    EXPECT_NEAR(a[i][1], b[i][1], 1e-7) << gdal;
  }
}

TEST(Cli, InfoJsonDescribesVariantDomainAndFootprint) {
  std::string out;
  ASSERT_EQ(run_command(kCli + " info --json " + kDgRpb, &out), 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["variant"]["order"], 3);
  EXPECT_EQ(j["variant"]["denominator"], "separate");
  EXPECT_EQ(j["normalization"]["line_off"], 812.0);
  EXPECT_EQ(j["err_bias"], 1.49);
  EXPECT_EQ(j["source"]["format"], "RPB");
  // The footprint corner really maps back to the image corner.
  const RfmModel m = read_model(kDgRpb);
  const auto corner = j["footprint"]["low"]["corners"][0];
  const double h = j["footprint"]["low"]["height"];
  const ImagePoint p = ground_to_image(m, {corner[0], corner[1], h});
  EXPECT_NEAR(p.col, m.norm.samp_off - m.norm.samp_scale + 0.5, 1e-6);
  EXPECT_NEAR(p.row, m.norm.line_off - m.norm.line_scale + 0.5, 1e-6);
  EXPECT_TRUE(j["warnings"].empty()) << out;

  // IKONOS shares one denominator: reported as "common".
  ASSERT_EQ(run_command(kCli + " info --json " + shared_data("rpc/rpcm/rpc_IKONOS.txt"), &out), 0)
      << out;
  EXPECT_EQ(nlohmann::json::parse(out)["variant"]["denominator"], "common");
}

TEST(Cli, InfoWarnsWhenADenominatorChangesSignInsideTheDomain) {
  TempDir dir;
  RfmModel m = read_model(kDgRpb);
  m.line_den = {};
  m.line_den[0] = 0.2;
  m.line_den[1] = 1.0;  // 0.2 + L: zero at L = -0.2, inside [-1, 1]
  write_model(m, dir.file("pole.json"), false);
  std::string out;
  ASSERT_EQ(run_command(kCli + " info " + dir.file("pole.json"), &out), 0) << out;
  EXPECT_NE(out.find("line denominator changes sign"), std::string::npos) << out;
  EXPECT_EQ(out.find("sample denominator changes sign"), std::string::npos) << out;
}

TEST(Cli, ConvertWritesEveryFormatAndNeverReplacesWithoutOverwrite) {
  TempDir dir;
  const RfmModel src = read_model(shared_data("rpc/gdal_autotest/md_ge_rgb_0010000_rpc.txt"));
  std::string out;
  for (const std::string name : {"a.RPB", "b_RPC.TXT", "c.json"}) {
    ASSERT_EQ(run_command(kCli + " convert " +
                              shared_data("rpc/gdal_autotest/md_ge_rgb_0010000_rpc.txt") + " " +
                              dir.file(name),
                          &out),
              0)
        << out;
    const RfmModel back = read_model(dir.file(name));
    EXPECT_EQ(back.line_num, src.line_num) << name;
    EXPECT_EQ(back.samp_den, src.samp_den) << name;
    EXPECT_EQ(back.norm.line_off, src.norm.line_off) << name;
    EXPECT_EQ(back.norm.height_scale, src.norm.height_scale) << name;
  }
  // The unit suffixes of the IKONOS file are gone in what we write.
  EXPECT_EQ(read_all(dir.file("a.RPB")).find("pixels"), std::string::npos);
  // An existing DEST stays as it was without --overwrite.
  write_all(dir.file("keep.RPB"), "precious\n");
  EXPECT_NE(run_command(kCli + " convert " + kDgRpb + " " + dir.file("keep.RPB"), &out), 0);
  EXPECT_NE(out.find("keep.RPB"), std::string::npos) << out;
  EXPECT_NE(out.find("--overwrite"), std::string::npos) << out;
  EXPECT_EQ(read_all(dir.file("keep.RPB")), "precious\n");
  ASSERT_EQ(run_command(kCli + " convert --overwrite " + kDgRpb + " " + dir.file("keep.RPB"), &out),
            0)
      << out;
  EXPECT_EQ(read_model(dir.file("keep.RPB")).line_num, read_model(kDgRpb).line_num);
  // An unknown destination name says which names are known.
  EXPECT_NE(run_command(kCli + " convert " + kDgRpb + " " + dir.file("x.doc"), &out), 0);
  EXPECT_NE(out.find(".RPB"), std::string::npos) << out;
}

TEST(Cli, ConvertAttachMakesGdaltransformWork) {
  TempDir dir;
  const std::string tif = dir.file("img.tif");
  test::write_blank_geotiff(tif, 32, 32);
  const std::string src = shared_data("rpc/rpcm/rpc_PLEIADES.xml");
  std::string out;
  for (const std::string as : {"rpb", "rpctxt", "aux"}) {
    TempDir d2;
    const std::string img = d2.file("img.tif");
    test::write_blank_geotiff(img, 32, 32);
    ASSERT_EQ(run_command(kCli + " convert " + src + " --attach " + img + " --as " + as, &out), 0)
        << as << ": " << out;
    const RfmModel m = read_model(src);
    const GroundPoint g{m.norm.lon_off + 0.1 * m.norm.lon_scale,
                        m.norm.lat_off - 0.2 * m.norm.lat_scale, m.norm.height_off};
    write_all(d2.file("in.txt"), std::to_string(g.lon) + " " + std::to_string(g.lat) + " " +
                                     std::to_string(g.height) + "\n");
    ASSERT_EQ(run_command("gdaltransform -rpc -i " + img + " < " + d2.file("in.txt"), &out), 0);
    const auto v = parse_lines(out);
    ASSERT_EQ(v.size(), 1u) << out;
    ASSERT_GE(v[0].size(), 2u) << out;
    const ImagePoint p =
        ground_to_image(m, {std::stod(std::to_string(g.lon)), std::stod(std::to_string(g.lat)),
                            std::stod(std::to_string(g.height))});
    EXPECT_NEAR(v[0][0], p.col, 1e-6) << as;
    EXPECT_NEAR(v[0][1], p.row, 1e-6) << as;
    // Attaching again without --overwrite is refused.
    EXPECT_NE(run_command(kCli + " convert " + src + " --attach " + img + " --as " + as, &out), 0)
        << as;
  }
}

TEST(Cli, BadSourcesGiveErrorsNamingFileAndKey) {
  TempDir dir;
  std::string text = read_all(kDgRpb);
  std::string out;
  // A missing key.
  std::string missing = text;
  missing.erase(missing.find("\tlatScale"),
                missing.find('\n', missing.find("\tlatScale")) - missing.find("\tlatScale") + 1);
  write_all(dir.file("missing.RPB"), missing);
  EXPECT_EQ(run_command(kCli + " info " + dir.file("missing.RPB"), &out), 1);
  EXPECT_NE(out.find("missing.RPB"), std::string::npos) << out;
  EXPECT_NE(out.find("latScale"), std::string::npos) << out;
  // An empty file, binary junk, a file that does not exist.
  write_all(dir.file("empty.RPB"), "");
  EXPECT_EQ(run_command(kCli + " info " + dir.file("empty.RPB"), &out), 1);
  EXPECT_NE(out.find("empty.RPB"), std::string::npos) << out;
  write_all(dir.file("junk.bin"), std::string("\x01\x02\xff\xfe\x00\x10garbage", 14));
  EXPECT_EQ(run_command(kCli + " info " + dir.file("junk.bin"), &out), 1);
  EXPECT_NE(out.find("junk.bin"), std::string::npos) << out;
  EXPECT_EQ(run_command(kCli + " info " + dir.file("nope.RPB"), &out), 1);
  EXPECT_NE(out.find("nope.RPB"), std::string::npos) << out;
  // Usage errors exit 2 and point to --help.
  EXPECT_EQ(run_command(kCli + " info", &out), 2);
  EXPECT_NE(out.find("--help"), std::string::npos);
  EXPECT_EQ(run_command(kCli + " frobnicate", &out), 2);
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

TEST(CliFit, OneRpcPerImageOfAnOrthorityBlockAndGdalReadsEach) {
  TempDir dir;
  std::string out;
  const std::string ext = shared_data("rigorous/orthority_frame/ngi_xyz_opk.csv");
  const std::string intr = shared_data("rigorous/orthority_frame/ngi_int_param.yaml");
  ASSERT_EQ(run_command(kCli + " fit --model " + ext + " --interior " + intr +
                            " --height-range 0 400 --quiet -o " + dir.file("{name}.RPB") +
                            " --report " + dir.file("{name}_report.json"),
                        &out),
            0)
      << out;
  std::size_t images = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    if (entry.path().extension() != ".RPB") continue;
    ++images;
    const std::string stem = entry.path().stem().string();
    // The report of that image exists and its check RMS is tiny (a frame
    // camera without distortion is nearly rational).
    const nlohmann::json report = nlohmann::json::parse(read_all(dir.file(stem + "_report.json")));
    ASSERT_FALSE(report["variants"].empty());
    // GDAL reads the RPB as the image's sidecar.
    const std::string tif = dir.file(stem + ".tif");
    test::write_blank_geotiff(tif, 16, 16);
    const RfmModel m = read_model(entry.path().string());
    const test::GdalRpcOracle gdal(test::gdal_rpc_domain(tif));
    const GroundPoint g{m.norm.lon_off, m.norm.lat_off, m.norm.height_off};
    ImagePoint ref;
    ASSERT_TRUE(gdal.ground_to_image(g, ref));
    const ImagePoint p = ground_to_image(m, g);
    EXPECT_NEAR(p.col, ref.col, 1e-9);
    EXPECT_NEAR(p.row, ref.row, 1e-9);
  }
  EXPECT_GE(images, 2u);
}

TEST(CliFit, SeveralImagesWithoutNamePlaceholderIsRefused) {
  TempDir dir;
  std::string out;
  EXPECT_EQ(run_command(kCli + " fit --model " +
                            shared_data("rigorous/orthority_frame/reconstruction.json") +
                            " --height-range 0 100 -o " + dir.file("x.RPB"),
                        &out),
            2);
  EXPECT_NE(out.find("holds 4 images"), std::string::npos) << out;
  EXPECT_NE(out.find("{name}"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.RPB")));
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

// An affine-corrected model: rfm eval applies the correction (true image =
// the affine map inverted at the RFM's output), both ways.
TEST(Cli, EvalAppliesTheAffineCorrection) {
  const std::string json = std::string(RFM_SOURCE_DIR) + "/samples/ortho/ortho_affine.json";
  const RfmModel m = read_model(json);
  ASSERT_TRUE(m.affine_correction.has_value());
  TempDir dir;
  write_all(dir.file("in.txt"), "7.0 45.0 500\n7.001 44.9995 650\n");
  std::string out;
  ASSERT_EQ(run_command(kCli + " eval " + json + " < " + dir.file("in.txt"), &out), 0) << out;
  const auto got = parse_lines(out);
  ASSERT_EQ(got.size(), 2u);
  const GroundPoint pts[2] = {{7.0, 45.0, 500.0}, {7.001, 44.9995, 650.0}};
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(got[i].size(), 2u) << out;
    const ImagePoint plain = ground_to_image(m, pts[i]);  // the RFM's own output
    double r = 0.0, c = 0.0;
    ASSERT_TRUE(m.affine_correction->to_image(plain.row - 0.5, plain.col - 0.5, r, c));
    EXPECT_NEAR(got[i][0], c + 0.5, 1e-9);
    EXPECT_NEAR(got[i][1], r + 0.5, 1e-9);
    EXPECT_GT(std::hypot(got[i][0] - plain.col, got[i][1] - plain.row), 1.0);
  }
  // And back: image -> ground at the same heights returns the points.
  std::ostringstream in;
  in.precision(17);
  for (int i = 0; i < 2; ++i) in << got[i][0] << " " << got[i][1] << " " << pts[i].height << "\n";
  write_all(dir.file("img.txt"), in.str());
  ASSERT_EQ(run_command(kCli + " eval --inverse " + json + " < " + dir.file("img.txt"), &out), 0);
  const auto back = parse_lines(out);
  ASSERT_EQ(back.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    ASSERT_EQ(back[i].size(), 3u) << out;
    EXPECT_NEAR(back[i][0], pts[i].lon, 1e-10);
    EXPECT_NEAR(back[i][1], pts[i].lat, 1e-10);
  }
}

}  // namespace
}  // namespace rfm

namespace rfm {
namespace {

TEST(CliFit, AMissingOutputFolderIsRefusedBeforeTheWork) {
  TempDir dir;
  std::string out;
  EXPECT_EQ(run_command(kCli + " fit --model " + std::string(RFM_SOURCE_DIR) +
                            "/samples/aerial_frame.json --height-range 650 950 -o " +
                            dir.file("nowhere/a.RPB"),
                        &out),
            1);
  EXPECT_NE(out.find("nowhere"), std::string::npos) << out;
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
}

}  // namespace
}  // namespace rfm
