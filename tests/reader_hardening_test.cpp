// Garbage is refused and good input accepted, by every reader the same way:
// impossible offsets and scales, a validity box the wrong way round, a file
// cut inside its last number, a UTF-8 byte order mark, a key given twice,
// numbers out of the double range. Each case runs the CLI on a crafted copy
// of a real file and checks the exit status, the message (file, line, key)
// and that the folder is left as it was.
#include <gtest/gtest.h>

#include <string>

#include "support/cli_runner.hpp"
#include "support/file_snapshot.hpp"
#include "support/test_data.hpp"
#include "support/text_edit.hpp"

namespace {

using rfm::test::line_of;
using rfm::test::replaced;

using namespace rfm;
using test::kCli;

// Writes `content` as `name` in a fresh folder and runs `rfm convert` on it
// (to JSON); returns what it printed. The exit status must be `expected_rc`
// and the folder must hold nothing new when it fails.
std::string convert(const std::string& name, const std::string& content, int expected_rc,
                    std::string* path = nullptr) {
  static int n = 0;
  static test::TempDir dir;
  const std::string folder = dir.file("case" + std::to_string(++n));
  test::run_command("mkdir -p " + folder);
  const std::string file = folder + "/" + name;
  test::write_all(file, content);
  if (path) *path = file;
  const test::FolderSnapshot before(folder);
  std::string out;
  EXPECT_EQ(test::run_command(kCli + " convert " + file + " " + folder + "/out.json", &out),
            expected_rc)
      << name << "\n"
      << out;
  if (expected_rc != 0) {
    EXPECT_EQ(before.differences(), "") << name;
  }
  return out;
}

const std::string kIkonos = test::shared_data("rpc/rpcm/rpc_IKONOS.txt");

TEST(ReaderHardening, ImpossibleOffsetsAndScalesAreRefusedWithTheRange) {
  const std::string rpb = test::read_all(test::kDgRpb);
  std::string file;
  std::string out =
      convert("a.RPB", replaced(rpb, "latOffset =   41.8791", "latOffset = 200"), 1, &file);
  EXPECT_NE(out.find(file + ", line 9, key latOffset"), std::string::npos) << out;
  EXPECT_NE(out.find("expected a latitude offset (degrees) in [-90, 90], found 200"),
            std::string::npos)
      << out;
  out = convert("b.RPB", replaced(rpb, "latOffset =   41.8791", "latOffset = 1e300"), 1);
  EXPECT_NE(out.find("in [-90, 90], found 1e+300"), std::string::npos) << out;
  out = convert("c.RPB", replaced(rpb, "longOffset =   12.5798", "longOffset = 1000"), 1);
  EXPECT_NE(out.find("key longOffset"), std::string::npos) << out;
  EXPECT_NE(out.find("longitude offset (degrees) in [-180, 360], found 1000"), std::string::npos)
      << out;
  out = convert("d_RPC.TXT",
                replaced(test::read_all(kIkonos), "LONG_OFF: -056.17220000", "LONG_OFF: 1e308"), 1);
  EXPECT_NE(out.find("line 4, key LONG_OFF"), std::string::npos) << out;
  // The rfm-model JSON: a ground validity box the wrong way round.
  test::TempDir dir;
  std::string log;
  ASSERT_EQ(test::run_command(
                kCli + " convert -q " +
                    test::shared_data(
                        "rpc/shareloc/RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML") +
                    " " + dir.file("m.json"),
                &log),
            0)
      << log;
  const std::string json = test::read_all(dir.file("m.json"));
  const std::size_t at = json.find("\"min_lat\"");
  ASSERT_NE(at, std::string::npos) << json;
  const std::size_t colon = json.find(':', at), end = json.find_first_of(",\n}", colon);
  out = convert("e.json", json.substr(0, colon + 1) + " 89.5" + json.substr(end), 1);
  EXPECT_NE(out.find("key ground_validity.lat: the minimum (89.5) is larger than the maximum"),
            std::string::npos)
      << out;
}

TEST(ReaderHardening, AFileCutInsideItsLastNumberIsRefused) {
  // IKONOS's layout without the optional ERR_ lines: the last line is the
  // 80th coefficient, every coefficient written as +1.929684859424581E-09.
  std::string text = test::read_all(kIkonos);
  text = text.substr(0, text.find("ERR_BIAS"));
  const std::string last = "SAMP_DEN_COEFF_20: +1.929684859424581E-09";
  ASSERT_NE(text.find(last), std::string::npos);
  const std::string cut = text.substr(0, text.find(last) + last.size() - 8);  // "+1.92968485942"
  std::string file;
  std::string out = convert("cut_RPC.TXT", cut, 1, &file);
  EXPECT_NE(out.find(file + ", line 90, key SAMP_DEN_COEFF_20: the file ends inside this value "
                            "('+1.92968485942'"),
            std::string::npos)
      << out;
  // Cut inside the exponent too.
  out = convert("cut2_RPC.TXT", text.substr(0, text.find(last) + last.size() - 1), 1);
  EXPECT_NE(out.find("the file ends inside this value"), std::string::npos) << out;
  // The whole last number without a final newline is a complete file.
  convert("whole_RPC.TXT", text.substr(0, text.find(last) + last.size()), 0);
}

// Writers of variable width (Python's repr in Planet's and SkySat's
// _RPC.TXT: "6.569141681446624e-08", "-0.00567730287981499") give the
// coefficients no common shape, but every exponent two digits and every
// non-zero coefficient about 15 significant digits: a cut shows there.
TEST(ReaderHardening, AVariableWidthFileCutInsideItsLastNumberIsRefused) {
  for (const std::string name :
       {"rpc/rpcm/rpc_PLANET_L1A.txt",
        "rpc/rpcm/20191015_073816_ssc1d3_0011_basic_l1a_panchromatic_dn_RPC.TXT"}) {
    std::string text = test::read_all(test::shared_data(name));
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const std::size_t last_line = text.rfind('\n') + 1;
    ASSERT_EQ(text.compare(last_line, 18, "SAMP_DEN_COEFF_20:"), 0) << name;
    const long line = line_of(text, "SAMP_DEN_COEFF_20:");
    const std::string value = text.substr(text.find(' ', last_line) + 1);  // -5.0...e-0N
    ASSERT_EQ(value.substr(value.size() - 4, 2), "e-") << name;
    std::string file;
    // Inside the exponent: one digit where the others have two.
    std::string out = convert("a_RPC.TXT", text.substr(0, text.size() - 1), 1, &file);
    EXPECT_NE(out.find(file + ", line " + std::to_string(line) +
                       ", key SAMP_DEN_COEFF_20: the file ends inside this value ('" +
                       value.substr(0, value.size() - 1) +
                       "', no final newline, 1 exponent digit where every other coefficient "
                       "has 2)"),
              std::string::npos)
        << name << "\n"
        << out;
    // Inside the mantissa: 8 significant digits.
    const std::size_t point = value.find('.');
    const std::string short_value = value.substr(0, point + 8);
    out = convert("b_RPC.TXT", text.substr(0, last_line) + "SAMP_DEN_COEFF_20: " + short_value, 1,
                  &file);
    EXPECT_NE(out.find(file + ", line " + std::to_string(line) +
                       ", key SAMP_DEN_COEFF_20: the file ends inside this value ('" + short_value +
                       "', no final newline, 8 significant digits where nine in "
                       "ten coefficients have "),
              std::string::npos)
        << name << "\n"
        << out;
    EXPECT_NE(out.find("if the value is complete, end the file with a newline"), std::string::npos)
        << out;
    // Complete without the final newline, and a short value with one: read.
    convert("c_RPC.TXT", text, 0);
    const std::string exponent = value.substr(value.find('e'));
    convert("d_RPC.TXT",
            text.substr(0, last_line) + "SAMP_DEN_COEFF_20: " + short_value + exponent + "\n", 0);
  }
}

TEST(ReaderHardening, AByteOrderMarkIsAcceptedByEveryReader) {
  const std::string bom = "\xEF\xBB\xBF";
  convert("a_RPC.TXT", bom + test::read_all(kIkonos), 0);
  convert("b.RPB", bom + test::read_all(test::kDgRpb), 0);
  convert("c.XML",
          bom + test::read_all(test::shared_data(
                    "rpc/shareloc/RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML")),
          0);
  convert("d.xml", bom + test::read_all(test::shared_data("rpc/rpcm/rpc_WV2.xml")), 0);
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(
      test::run_command(kCli + " convert -q " + test::kDgRpb + " " + dir.file("m.json"), &out), 0)
      << out;
  convert("e.json", bom + test::read_all(dir.file("m.json")), 0);
}

TEST(ReaderHardening, AKeyGivenTwiceIsRefusedNamingBothLines) {
  std::string file;
  // RPB.
  const std::string rpb = test::read_all(test::kDgRpb);
  std::string out = convert(
      "a.RPB", replaced(rpb, "\tsampOffset = 850;", "\tsampOffset = 850;\n\tlineOffset = 900;"), 1,
      &file);
  EXPECT_NE(out.find(file + ", line 9, key lineOffset: the key appears twice (first on line 7)"),
            std::string::npos)
      << out;
  // _RPC.TXT (refused before).
  out = convert("b_RPC.TXT",
                replaced(test::read_all(kIkonos), "SAMP_OFF:", "LINE_OFF: 5000\nSAMP_OFF:"), 1,
                &file);
  EXPECT_NE(out.find(file + ", line 2, key LINE_OFF: the key appears twice (first on line 1)"),
            std::string::npos)
      << out;
  // The rfm-model JSON.
  test::TempDir dir;
  ASSERT_EQ(
      test::run_command(kCli + " convert -q " + test::kDgRpb + " " + dir.file("m.json"), &out), 0)
      << out;
  const std::string json = test::read_all(dir.file("m.json"));
  const std::string twice = replaced(json, "\"line_off\"", "\"line_scale\": 5,\n    \"line_off\"");
  out = convert("c.json", twice, 1, &file);
  EXPECT_NE(out.find(file + ", line " + std::to_string(line_of(twice, "\"line_scale\": 9")) +
                     ", key line_scale: the key appears twice in one object (first on line " +
                     std::to_string(line_of(twice, "\"line_scale\": 5")) + ")"),
            std::string::npos)
      << out;
  // DIMAP.
  const std::string dimap = test::read_all(
      test::shared_data("rpc/shareloc/RPC_PHR1B_P_201709281038045_SEN_PRG_FC_178608-001.XML"));
  const std::string dimap_twice =
      replaced(dimap, "<LINE_OFF>11470.5</LINE_OFF>",
               "<LINE_OFF>11470.5</LINE_OFF>\n<LINE_OFF>11000</LINE_OFF>");
  out = convert("d.XML", dimap_twice, 1, &file);
  EXPECT_NE(out.find(file + ", line " + std::to_string(line_of(dimap_twice, "<LINE_OFF>11000")) +
                     ", element "),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("LINE_OFF: the element appears twice (first on line " +
                     std::to_string(line_of(dimap_twice, "<LINE_OFF>")) + ")"),
            std::string::npos)
      << out;
  // DigitalGlobe XML.
  const std::string dg = test::read_all(test::shared_data("rpc/rpcm/rpc_WV2.xml"));
  const std::string dg_twice = replaced(dg, "<LINEOFFSET>10108</LINEOFFSET>",
                                        "<LINEOFFSET>10108</LINEOFFSET><LINEOFFSET>1</LINEOFFSET>");
  out = convert("e.xml", dg_twice, 1, &file);
  EXPECT_NE(out.find("RPB.IMAGE.LINEOFFSET: the element appears twice (first on line " +
                     std::to_string(line_of(dg_twice, "<LINEOFFSET>")) + ")"),
            std::string::npos)
      << out;
}

TEST(ReaderHardening, NumbersOutOfRangeNameTheFileLineAndKey) {
  // A rigorous-model JSON: 1e400 named nothing before.
  const std::string frame = test::read_all(test::sample("aerial_frame.json"));
  test::TempDir dir;
  const std::size_t at = frame.find("\"width\"");
  ASSERT_NE(at, std::string::npos);
  const std::size_t colon = frame.find(':', at), end = frame.find_first_of(",}\n", colon);
  const std::string bad = frame.substr(0, colon + 1) + " 1e400" + frame.substr(end);
  test::write_all(dir.file("f.json"), bad);
  const test::FolderSnapshot before(dir.path());
  std::string out;
  EXPECT_EQ(test::run_command(kCli + " fit --model " + dir.file("f.json") +
                                  " --height-range 650 950 -o " + dir.file("o.RPB"),
                              &out),
            1)
      << out;
  EXPECT_NE(out.find(dir.file("f.json") + ", line " + std::to_string(line_of(bad, "1e400")) +
                     ", key width: not valid JSON"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("the number 1e400 is out of the range of a double"), std::string::npos) << out;
  EXPECT_EQ(before.differences(), "");
}

}  // namespace
