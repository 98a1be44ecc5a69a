// Exit codes by kind of error, as scripts see them: 2 usage, 3 a file that
// is not a model rfm reads, 1 everything else; with --json the error is also
// one JSON object on one line of standard error. The library names option
// fields; the command line prints the flag that sets each of them.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rfm/util/atomic_file.hpp"
#include "support/cli_runner.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using namespace test;

struct Outcome {
  int exit_code = -1;
  std::string output;    ///< standard output and error
  nlohmann::json error;  ///< the "error" object of the JSON line; null when none
};

// Runs `rfm ARGS` and finds the one JSON error line among its output.
Outcome run(const std::string& args) {
  Outcome o;
  o.exit_code = run_command(kCli + " " + args, &o.output);
  std::istringstream lines(o.output);
  std::string line;
  int found = 0;
  while (std::getline(lines, line))
    if (line.rfind("{\"error\":", 0) == 0) {
      o.error = nlohmann::json::parse(line).at("error");
      ++found;
    }
  EXPECT_LE(found, 1) << "more than one JSON error line: " << o.output;
  return o;
}

// The fields every JSON error has, in the documented order.
void expect_json_shape(const nlohmann::json& error) {
  ASSERT_TRUE(error.is_object()) << error;
  std::vector<std::string> keys;
  for (auto it = error.begin(); it != error.end(); ++it) keys.push_back(it.key());
  std::sort(keys.begin(), keys.end());
  EXPECT_EQ(keys, (std::vector<std::string>{"file", "key", "kind", "line", "message"})) << error;
  EXPECT_TRUE(error["message"].is_string()) << error;
}

// ---- 2: usage ------------------------------------------------------------

TEST(CliExitCodes, UnknownOptionIsUsageTwo) {
  const Outcome o = run("info " + kDgRpb + " --frobnicate --json");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("rfm info: unknown option '--frobnicate'"), std::string::npos)
      << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "usage");
  EXPECT_TRUE(o.error["file"].is_null()) << o.error;
  EXPECT_TRUE(o.error["line"].is_null()) << o.error;
  EXPECT_EQ(o.error["message"], "unknown option '--frobnicate'");
}

TEST(CliExitCodes, ContradictoryFitOptionsAreUsageTwo) {
  TempDir dir;
  const Outcome o =
      run("fit --model " + sample("aerial_frame.json") + " --height-range 650 950 --dem " +
          sample("aerial_dem.tif") + " -o " + dir.file("x.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "usage");
  EXPECT_EQ(o.error["message"], "give either --height-range or --dem for the layers, not both");
}

// A library usage error (a missing option field) is exit code 2 as well,
// and the CLI names the flag of the field.
TEST(CliExitCodes, MissingGcpCrsIsUsageTwoNamingTheFlag) {
  TempDir dir;
  write_all(dir.file("utm.csv"), "id,col,row,x,y,z\na,5,6,500000,5000000,1500\n");
  const Outcome o =
      run("fit --gcps " + dir.file("utm.csv") + " -o " + dir.file("x.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("utm.csv, line 1: the ground columns are x,y"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("--gcp-srs"), std::string::npos) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "usage");
  EXPECT_EQ(o.error["file"], dir.file("utm.csv"));
  EXPECT_EQ(o.error["line"], 1);
  EXPECT_EQ(o.error["key"], "GcpReadOptions.srs");
}

// ---- 3: not a model rfm reads --------------------------------------------

TEST(CliExitCodes, DigitalGlobeImdIsNotAModelThree) {
  const std::string imd = shared_data("rpc/gdal_autotest/md_dg.IMD");
  const Outcome o = run("info " + imd + " --json");
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("rfm info: error: " + imd + ": unknown format"), std::string::npos)
      << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "not-a-model");
  EXPECT_EQ(o.error["file"], imd);
  EXPECT_TRUE(o.error["line"].is_null()) << o.error;
  EXPECT_TRUE(o.error["key"].is_null()) << o.error;
  // The message is without the location.
  EXPECT_EQ(o.error["message"].get<std::string>().rfind("unknown format", 0), 0u) << o.error;
}

TEST(CliExitCodes, RandomTextIsNotAModelThree) {
  TempDir dir;
  write_all(dir.file("notes.txt"), "shopping list\n- bread\n- milk\n");
  const Outcome o = run("info " + dir.file("notes.txt") + " --json");
  EXPECT_EQ(o.exit_code, 3) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "not-a-model");
  EXPECT_EQ(o.error["file"], dir.file("notes.txt"));
}

// ---- 1: everything else --------------------------------------------------

TEST(CliExitCodes, NonNumericLineOffsetIsInvalidContentOne) {
  TempDir dir;
  std::string text = read_text_file(kDgRpb);
  const std::size_t at = text.find("lineOffset = 812;");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "lineOffset = abc;");
  write_all(dir.file("bad.RPB"), text);
  const Outcome o = run("info " + dir.file("bad.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("bad.RPB, line 7, key lineOffset: expected a finite number, found 'abc'"),
            std::string::npos)
      << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "invalid-content");
  EXPECT_EQ(o.error["file"], dir.file("bad.RPB"));
  EXPECT_EQ(o.error["line"], 7);
  EXPECT_EQ(o.error["key"], "lineOffset");
  EXPECT_EQ(o.error["message"], "expected a finite number, found 'abc'");
}

TEST(CliExitCodes, MissingFileIsIoOne) {
  TempDir dir;
  const Outcome o = run("info " + dir.file("nope.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "io");
  EXPECT_EQ(o.error["file"], dir.file("nope.RPB"));
  EXPECT_EQ(o.error["message"], "no such file");
}

TEST(CliExitCodes, WriteIntoMissingFolderIsIoOne) {
  TempDir dir;
  const std::string out = dir.file("no/such/folder/x.RPB");
  const Outcome o = run("fit --model " + sample("aerial_frame.json") +
                        " --height-range 650 950 --quiet -o " + out + " --json");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "io");
  EXPECT_EQ(o.error["file"], out);
  EXPECT_NE(o.error["message"].get<std::string>().find("does not exist"), std::string::npos)
      << o.error;
}

// A variant the points cannot support keeps the kind of the fit's error
// through the fit report.
TEST(CliExitCodes, TooFewPointsIsInvalidContentOne) {
  TempDir dir;
  const Outcome o = run("fit --model " + sample("aerial_frame.json") +
                        " --height-range 650 950 --grid 2x2 --layers 6 --quiet -o " +
                        dir.file("x.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 1) << o.output;
  expect_json_shape(o.error);
  EXPECT_EQ(o.error["kind"], "invalid-content");
  EXPECT_EQ(o.error["file"], sample("aerial_frame.json"));
  EXPECT_NE(o.error["message"].get<std::string>().find("needs >= 39 control points"),
            std::string::npos)
      << o.error;
}

// Without --json nothing but the human line is printed.
TEST(CliExitCodes, NoJsonLineWithoutTheOption) {
  const Outcome o = run("info " + shared_data("rpc/gdal_autotest/md_dg.IMD"));
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_TRUE(o.error.is_null()) << o.output;
  EXPECT_EQ(o.output.rfind("rfm info: error: ", 0), 0u) << o.output;
}

// ---- the flags of the library's option fields ------------------------------

// write_file_atomically names the option "overwrite"; the CLI its flag.
TEST(CliExitCodes, ExistingOutputNamesOverwriteFlag) {
  TempDir dir;
  write_all(dir.file("keep.RPB"), "precious\n");
  std::string out;
  EXPECT_EQ(run_command(kCli + " convert " + kDgRpb + " " + dir.file("keep.RPB"), &out), 1);
  EXPECT_NE(out.find(dir.file("keep.RPB") + ": already exists; refusing to replace it"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--overwrite"), std::string::npos) << out;
  EXPECT_EQ(read_text_file(dir.file("keep.RPB")), "precious\n");
}

// GCPs without heights name GcpReadOptions.dem_path; the CLI says --dem.
TEST(CliExitCodes, GcpsWithoutHeightsNameDemFlag) {
  TempDir dir;
  write_all(dir.file("g.points"),
            "#CRS: EPSG:4326\nmapX,mapY,sourceX,sourceY,enable\n7.25,45.5,120.5,-340.25,1\n");
  const Outcome o =
      run("fit --gcps " + dir.file("g.points") + " -o " + dir.file("x.RPB") + " --json");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("no heights"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("(option --dem)"), std::string::npos) << o.output;
  EXPECT_EQ(o.error["key"], "GcpReadOptions.dem_path");
}

}  // namespace
}  // namespace rfm
