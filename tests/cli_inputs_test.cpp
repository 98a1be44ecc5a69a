// Inputs through GDAL's virtual file system and standard input: a model
// inside a zip or a gzip stream reads as the file itself, '-' reads standard
// input, and messages name it "standard input".
#include <cpl_vsi.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rfm/formats/model_io.hpp"
#include "rfm/gcps/gcp_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "support/cli_runner.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using namespace test;

/// `zip`, holding `file` under the name `name` (Python's zipfile: the test
/// needs no zip tool).
void make_zip(const std::string& zip, const std::string& file, const std::string& name) {
  ASSERT_EQ(run_command("python3 -c 'import sys, zipfile; z = zipfile.ZipFile(sys.argv[1], \"w\", "
                        "zipfile.ZIP_DEFLATED); z.write(sys.argv[2], sys.argv[3]); z.close()' " +
                        zip + " " + file + " " + name),
            0);
}

void make_gzip(const std::string& gz, const std::string& file) {
  ASSERT_EQ(
      run_command("python3 -c 'import sys, gzip, shutil; shutil.copyfileobj(open(sys.argv[2], "
                  "\"rb\"), gzip.open(sys.argv[1], \"wb\"))' " +
                  gz + " " + file),
      0);
}

/// The text of `rfm info` without its first line (which names the source).
std::string without_source_line(const std::string& info) {
  return info.substr(info.find('\n') + 1);
}

TEST(CliInputs, InfoOfAModelInsideAZipIsInfoOfTheFile) {
  TempDir dir;
  const std::string rpb = dir.file("x.RPB");
  std::filesystem::copy_file(kDgRpb, rpb);
  make_zip(dir.file("x.zip"), rpb, "x.RPB");
  int rc = -1;
  const std::string plain = stdout_of(kCli + " info " + rpb, &rc);
  ASSERT_EQ(rc, 0) << plain;
  const std::string zipped = stdout_of(kCli + " info /vsizip/" + dir.file("x.zip") + "/x.RPB", &rc);
  ASSERT_EQ(rc, 0) << zipped;
  EXPECT_EQ(zipped.substr(0, zipped.find('\n')),
            "Source: /vsizip/" + dir.file("x.zip") + "/x.RPB (RPB)");
  EXPECT_EQ(without_source_line(zipped), without_source_line(plain));
  // The format is told by the name inside the zip, not by ".zip".
  const nlohmann::json j = nlohmann::json::parse(
      stdout_of(kCli + " info --json /vsizip/" + dir.file("x.zip") + "/x.RPB"));
  EXPECT_EQ(j["source"]["format"], "RPB");
}

TEST(CliInputs, InfoOfStandardInputIsInfoOfTheFile) {
  int rc = -1;
  const std::string plain = stdout_of(kCli + " info " + kDgRpb, &rc);
  ASSERT_EQ(rc, 0);
  const std::string piped = stdout_of("cat " + kDgRpb + " | " + kCli + " info -", &rc);
  ASSERT_EQ(rc, 0) << piped;
  EXPECT_EQ(piped.substr(0, piped.find('\n')), "Source: standard input (RPB)");
  EXPECT_EQ(without_source_line(piped), without_source_line(plain));
  // Sniffed from the content: a DIMAP XML and a JSON model on standard input.
  const std::string dimap = shared_data("rpc/rpcm/rpc_PLEIADES.xml");
  EXPECT_EQ(without_source_line(stdout_of(kCli + " info - < " + dimap)),
            without_source_line(stdout_of(kCli + " info " + dimap)));
  const std::string json = sample("ortho/ortho_affine.json");
  EXPECT_EQ(without_source_line(stdout_of(kCli + " info - < " + json)),
            without_source_line(stdout_of(kCli + " info " + json)));
}

TEST(CliInputs, ErrorsNameStandardInputNotItsTemporaryName) {
  std::string out;
  // Text in no model format is not a model: exit code 3 (README, Exit codes).
  EXPECT_EQ(run_command("printf 'hello\\n' | " + kCli + " info -", &out), 3);
  EXPECT_NE(out.find("standard input"), std::string::npos) << out;
  EXPECT_EQ(out.find("/vsimem/"), std::string::npos) << out;
  // An RPB without latScale: the key is named, the file as "standard input".
  std::string text = read_all(kDgRpb);
  const std::size_t at = text.find("\tlatScale");
  text.erase(at, text.find('\n', at) - at + 1);
  TempDir dir;
  std::ofstream(dir.file("cut.RPB"), std::ios::binary) << text;
  EXPECT_EQ(
      run_command(kCli + " convert - " + dir.file("o.RPB") + " < " + dir.file("cut.RPB"), &out), 1);
  EXPECT_NE(out.find("standard input"), std::string::npos) << out;
  EXPECT_NE(out.find("latScale"), std::string::npos) << out;
  EXPECT_EQ(out.find("/vsimem/"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.RPB")));
}

TEST(CliInputs, ConvertFromGzipIsBitIdentical) {
  TempDir dir;
  for (const std::string& name : {std::string("md_dg.RPB"), std::string("rpc_IKONOS.txt")}) {
    const std::string src =
        shared_data(name == "md_dg.RPB" ? "rpc/gdal_autotest/" + name : "rpc/rpcm/" + name);
    const std::string gz = dir.file(name + ".gz");
    make_gzip(gz, src);
    for (const std::string dest : {"a.RPB", "a_RPC.TXT", "a.json"}) {
      std::string out;
      ASSERT_EQ(run_command(kCli + " convert -q " + src + " " + dir.file("plain_" + dest), &out), 0)
          << out;
      ASSERT_EQ(
          run_command(kCli + " convert -q /vsigzip/" + gz + " " + dir.file("gz_" + dest), &out), 0)
          << out;
      const std::string a = read_all(dir.file("plain_" + dest));
      EXPECT_FALSE(a.empty());
      EXPECT_EQ(read_all(dir.file("gz_" + dest)), a) << name << " -> " << dest;
      std::filesystem::remove(dir.file("plain_" + dest));
      std::filesystem::remove(dir.file("gz_" + dest));
    }
  }
  // Reading left nothing beside the .gz (GDAL's .properties cache is off).
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().extension(), ".gz") << e.path();
}

/// A GCP CSV imaged by `truth` at a grid of ground points, those inside the
/// image; `count` is how many.
std::string gcp_csv(const RfmModel& truth, int& count) {
  const GroundBox b = truth.ground_domain();
  const ImageBox ib = truth.image_domain();
  std::ostringstream os;
  os.precision(17);
  os << "id,col,row,lon,lat,h\n";
  int n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 3; ++k) {
        const GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * (0.1 + 0.16 * i),
                            b.min_lat + (b.max_lat - b.min_lat) * (0.1 + 0.16 * j),
                            b.min_height + (b.max_height - b.min_height) * (0.1 + 0.4 * k)};
        const ImagePoint p = ground_to_image(truth, g);
        if (p.col < ib.min_col || p.col > ib.max_col || p.row < ib.min_row || p.row > ib.max_row)
          continue;
        os << "g" << n++ << "," << p.col << "," << p.row << "," << g.lon << "," << g.lat << ","
           << g.height << "\n";
      }
  count = n;
  return os.str();
}

TEST(CliInputs, FitAndRefineReadGcpsFromStandardInput) {
  TempDir dir;
  const std::string ikonos = shared_data("rpc/rpcm/rpc_IKONOS.txt");
  const RfmModel truth = read_model(ikonos);
  int count = 0;
  std::ofstream(dir.file("g.csv")) << gcp_csv(truth, count);
  ASSERT_GE(count, 60);
  std::string out;
  ASSERT_EQ(
      run_command(kCli + " fit --gcps " + dir.file("g.csv") + " -o " + dir.file("file.RPB"), &out),
      0)
      << out;
  ASSERT_EQ(run_command(kCli + " fit --gcps - -o " + dir.file("stdin.RPB") + " --report " +
                            dir.file("stdin.json") + " < " + dir.file("g.csv"),
                        &out),
            0)
      << out;
  EXPECT_NE(out.find(std::to_string(count) + " GCPs read from standard input"), std::string::npos)
      << out;
  // The report names standard input, not its temporary file.
  const nlohmann::json report = nlohmann::json::parse(read_all(dir.file("stdin.json")));
  EXPECT_EQ(report["fit"]["title"], "standard input");
  // The same GCPs give the same model, byte for byte.
  EXPECT_EQ(read_all(dir.file("stdin.RPB")), read_all(dir.file("file.RPB")));
  // The fitted model reproduces the IKONOS RPC at a GCP.
  const RfmModel fit = read_model(dir.file("stdin.RPB"));
  const GroundPoint g{truth.norm.lon_off, truth.norm.lat_off, truth.norm.height_off};
  EXPECT_NEAR(ground_to_image(fit, g).col, ground_to_image(truth, g).col, 1e-3);
  EXPECT_NEAR(ground_to_image(fit, g).row, ground_to_image(truth, g).row, 1e-3);

  // refine: GCPs on standard input, --gcps=- spelled with '='.
  ASSERT_EQ(run_command("cat " + dir.file("g.csv") + " | " + kCli + " refine " + ikonos +
                            " --gcps=- --correction shift -o " + dir.file("r.json") + " --json",
                        &out),
            0)
      << out;
  EXPECT_NE(out.find("\"shift\""), std::string::npos) << out;
  // A bad line is reported on standard input's line.
  ASSERT_EQ(run_command("printf 'id,col,row,lon,lat,h\\na,1,2,7,45,100\\nb,1,2,7,4x5,100\\n' | " +
                            kCli + " fit --gcps - -o " + dir.file("bad.RPB"),
                        &out),
            1);
  EXPECT_NE(out.find("standard input, line 3, column lat: expected a number, found '4x5'"),
            std::string::npos)
      << out;
}

TEST(CliInputs, FitReadsTheRigorousModelFromStandardInputAndFromAZip) {
  TempDir dir;
  const std::string frame = sample("aerial_frame.json");
  make_zip(dir.file("m.zip"), frame, "aerial_frame.json");
  std::string out;
  const std::string common = " --height-range 650 950 --grid 6x6 --layers 3 --order 1 -q -o ";
  ASSERT_EQ(run_command(kCli + " fit --model " + frame + common + dir.file("a.RPB"), &out), 0)
      << out;
  ASSERT_EQ(
      run_command(kCli + " fit --model - " + common + dir.file("b.RPB") + " < " + frame, &out), 0)
      << out;
  ASSERT_EQ(run_command(kCli + " fit --model /vsizip/" + dir.file("m.zip") + "/aerial_frame.json" +
                            common + dir.file("c.RPB"),
                        &out),
            0)
      << out;
  EXPECT_EQ(read_all(dir.file("b.RPB")), read_all(dir.file("a.RPB")));
  EXPECT_EQ(read_all(dir.file("c.RPB")), read_all(dir.file("a.RPB")));
  // The report of the model read from standard input names it so.
  ASSERT_EQ(run_command(kCli + " fit --model - " + common + dir.file("d.RPB") + " --report " +
                            dir.file("d.json") + " < " + frame,
                        &out),
            0)
      << out;
  EXPECT_EQ(nlohmann::json::parse(read_all(dir.file("d.json")))["title"], "standard input");
}

TEST(CliInputs, OrthoTakesItsModelFromStandardInput) {
  TempDir dir;
  const std::string image = sample("ortho/ortho_image.tif");
  const std::string model = sample("ortho/ortho_affine.json");
  std::string out;
  ASSERT_EQ(run_command(kCli + " ortho " + image + " " + dir.file("a.tif") + " --model " + model +
                            " --height 500 -q",
                        &out),
            0)
      << out;
  ASSERT_EQ(run_command(kCli + " ortho " + image + " " + dir.file("b.tif") +
                            " --model - --height 500 -q < " + model,
                        &out),
            0)
      << out;
  std::string a, b;
  ASSERT_EQ(run_command("gdalinfo -checksum " + dir.file("a.tif") + " | grep Checksum", &a), 0);
  ASSERT_EQ(run_command("gdalinfo -checksum " + dir.file("b.tif") + " | grep Checksum", &b), 0);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(a.empty());
}

// ---- the library: every reader goes through GDAL's virtual file system ----

TEST(VsiInputs, ReadersTakeZipGzipAndMemoryPaths) {
  TempDir dir;
  make_zip(dir.file("m.zip"), kDgRpb, "inner/md_dg.RPB");
  const RfmModel local = read_model(kDgRpb);
  const RfmModel zipped = read_model("/vsizip/" + dir.file("m.zip") + "/inner/md_dg.RPB");
  EXPECT_EQ(zipped.line_num, local.line_num);
  EXPECT_EQ(zipped.samp_den, local.samp_den);
  EXPECT_EQ(zipped.norm.lat_scale, local.norm.lat_scale);
  EXPECT_EQ(zipped.source_format, "RPB");
  EXPECT_EQ(read_text_file("/vsizip/" + dir.file("m.zip") + "/inner/md_dg.RPB"), read_all(kDgRpb));

  // A rigorous model through /vsigzip/, GCPs through /vsimem/.
  make_gzip(dir.file("frame.json.gz"), sample("aerial_frame.json"));
  const auto sensor = read_rigorous_model("/vsigzip/" + dir.file("frame.json.gz"));
  EXPECT_EQ(sensor->width(), read_rigorous_model(sample("aerial_frame.json"))->width());
  std::string csv = "id,col,row,lon,lat,h\na,10,20,7,45,100\nb,30,40,7.1,45.1,120\n";
  VSIFCloseL(VSIFileFromMemBuffer("/vsimem/vsi_inputs_test/g.csv",
                                  reinterpret_cast<GByte*>(csv.data()), csv.size(), FALSE));
  GcpReadOptions o;
  o.allow_outside = true;
  const Gcps g = read_gcps("/vsimem/vsi_inputs_test/g.csv", o);
  VSIUnlink("/vsimem/vsi_inputs_test/g.csv");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[1].point.id, "b");
  EXPECT_DOUBLE_EQ(g[1].point.height, 120.0);
  EXPECT_DOUBLE_EQ(g[1].point.lon, 7.1);

  // Missing files are named, with the virtual path as given.
  try {
    read_text_file("/vsizip/" + dir.file("m.zip") + "/absent.RPB");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.RPB"), std::string::npos) << e.what();
  }
}

TEST(VsiInputs, FormatByNameLooksAtTheLastPathComponent) {
  EXPECT_EQ(gcp_format_for("/vsizip/gcps.zip/inner/g.csv"), GcpFormat::Csv);
  EXPECT_EQ(gcp_format_for("/vsigzip/g.points.gz"), GcpFormat::QgisPoints);
  EXPECT_EQ(gcp_format_for("/vsizip/a.geojson.zip"), GcpFormat::GdalDataset);
  EXPECT_EQ(gcp_format_for("/vsicurl/https://example.com/g.geojson"), GcpFormat::GeoJson);
}

}  // namespace
}  // namespace rfm
