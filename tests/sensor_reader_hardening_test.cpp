// The rigorous sensor-metadata readers (DigitalGlobe XML, DIMAP v2, PHR
// DIMAP v1, SPOT DIMAP v1) refuse an element they read that appears twice,
// naming both lines, as the RPC readers refuse a key given twice; the items
// of a list may repeat. Each case runs `rfm fit` on a crafted copy of a real
// file and checks the exit status, the message (file, line, element) and
// that the folder is left as it was.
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

// Writes `content` as `name` in a fresh folder and runs `rfm fit` on it;
// expects exit status 1, no change in the folder, and returns what it
// printed; `path` receives the file's path.
std::string refused_fit(const std::string& name, const std::string& content, std::string* path) {
  static int n = 0;
  static test::TempDir dir;
  const std::string folder = dir.file("case" + std::to_string(++n));
  test::run_command("mkdir -p " + folder);
  *path = folder + "/" + name;
  test::write_all(*path, content);
  test::write_all(folder + "/out.json", "kept\n");
  const test::FolderSnapshot before(folder);
  std::string out;
  EXPECT_EQ(test::run_command(
                kCli + " fit --model " + *path + " --height-range 0 500 -o " + folder + "/new.json",
                &out),
            1)
      << name << "\n"
      << out;
  EXPECT_EQ(before.differences(), "") << name;
  return out;
}

// The message for ELEMENT (the dotted path) whose tag <NAME> is on lines
// FIRST and SECOND of FILE.
std::string twice(const std::string& file, long second, const std::string& element,
                  const std::string& name, long first) {
  return file + ", line " + std::to_string(second) + ", element " + element + ": <" + name +
         "> appears twice (first on line " + std::to_string(first) + "); expected it once";
}

TEST(SensorReaderHardening, DigitalGlobeElementGivenTwiceIsRefusedNamingBothLines) {
  const std::string xml = test::read_all(test::shared_data("rigorous/rpcm_worldview/rpc_WV1.xml"));
  std::string file;
  // A value: the second NUMROWS is on the next line.
  std::string crafted =
      replaced(xml, "<NUMROWS>26828</NUMROWS>", "<NUMROWS>26828</NUMROWS>\n<NUMROWS>2</NUMROWS>");
  std::string out = refused_fit("a.xml", crafted, &file);
  EXPECT_NE(out.find(twice(file, line_of(crafted, "<NUMROWS>2<"), "IMD.NUMROWS", "NUMROWS",
                           line_of(crafted, "<NUMROWS>"))),
            std::string::npos)
      << out;
  // A block on the path to a value: a second PRINCIPAL_DISTANCE.
  crafted = replaced(xml, "</PRINCIPAL_DISTANCE>",
                     "</PRINCIPAL_DISTANCE>\n<PRINCIPAL_DISTANCE><PD>1</PD></PRINCIPAL_DISTANCE>");
  out = refused_fit("b.xml", crafted, &file);
  EXPECT_NE(out.find(twice(file, line_of(crafted, "<PRINCIPAL_DISTANCE><PD>1"),
                           "GEO.PRINCIPAL_DISTANCE.PD", "PRINCIPAL_DISTANCE",
                           line_of(crafted, "<PRINCIPAL_DISTANCE>"))),
            std::string::npos)
      << out;
  // An optional element (TLCTIME): the same rule.
  crafted = replaced(xml, "<TLCTIME>", "<TLCTIME>2017-05-25T10:50:00.000000Z</TLCTIME>\n<TLCTIME>");
  out = refused_fit("c.xml", crafted, &file);
  EXPECT_NE(out.find(twice(file, line_of(crafted, "<TLCTIME>") + 1, "IMD.IMAGE.TLCTIME", "TLCTIME",
                           line_of(crafted, "<TLCTIME>"))),
            std::string::npos)
      << out;
  // A tag inside a comment is not an element: the lines still match.
  crafted = replaced(xml, "<NUMROWS>26828</NUMROWS>",
                     "<!-- <NUMROWS>1</NUMROWS>\n -->\n<NUMROWS>26828</NUMROWS>\n"
                     "<NUMROWS>2</NUMROWS>");
  out = refused_fit("d.xml", crafted, &file);
  EXPECT_NE(out.find(twice(file, line_of(crafted, "<NUMROWS>2<"), "IMD.NUMROWS", "NUMROWS",
                           line_of(crafted, "<NUMROWS>26828"))),
            std::string::npos)
      << out;
}

TEST(SensorReaderHardening, DimapV2ElementGivenTwiceIsRefusedNamingBothLines) {
  const std::string xml =
      test::read_all(test::shared_data("rigorous/cosicorr_noncommercial/SPOT6.XML"));
  std::string file;
  const std::string crafted =
      replaced(xml, "<NCOLS>25669</NCOLS>", "<NCOLS>25669</NCOLS>\n      <NCOLS>100</NCOLS>");
  const std::string out = refused_fit("DIM_SPOT6.XML", crafted, &file);
  EXPECT_NE(
      out.find(twice(file, line_of(crafted, "<NCOLS>100"), "Raster_Data.Raster_Dimensions.NCOLS",
                     "NCOLS", line_of(crafted, "<NCOLS>"))),
      std::string::npos)
      << out;
}

TEST(SensorReaderHardening, PhrDimapElementGivenTwiceIsRefusedNamingBothLines) {
  const std::string xml = test::read_all(
      test::shared_data("rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML"));
  std::string file;
  const std::string crafted =
      replaced(xml, "<NCOLS>40000</NCOLS>", "<NCOLS>40000</NCOLS>\n    <NCOLS>100</NCOLS>");
  const std::string out = refused_fit("PHRDIMAP.XML", crafted, &file);
  EXPECT_NE(out.find(twice(file, line_of(crafted, "<NCOLS>100"), "Raster_Dimensions.NCOLS", "NCOLS",
                           line_of(crafted, "<NCOLS>"))),
            std::string::npos)
      << out;
}

}  // namespace
