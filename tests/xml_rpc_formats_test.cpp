// DIMAP and DigitalGlobe XML readers, GDAL datasets as sources and the
// read/write dispatcher: known values, GDAL's pixel shift, and bad inputs
// whose messages must name the file and the element.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "formats/dg_xml_rpc_format.hpp"
#include "formats/dimap_rpc_format.hpp"
#include "formats/gdal_rpc_source.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "rfm/util/number_text.hpp"
#include "support/error_message.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"
#include "support/text_edit.hpp"

namespace fs = std::filesystem;
using rfm::test::shared_data;
using rfm::test::TempDir;

namespace {

using rfm::test::replaced;

using rfm::test::message_of;

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const std::string kPle = "rpc/gdal_autotest/RPC_md_ple.XML";
const std::string kPneo = "rpc/gdal_autotest/RPC_md_pneo.XML";
const std::string kPhr = "rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML";

TEST(DimapRpc, KnownValuesAndValidityDomainsOfDimapV2) {
  const rfm::DimapRpc d = rfm::read_dimap_rpc_file(shared_data(kPle));
  EXPECT_EQ(d.flavour, rfm::DimapFlavour::DimapV2);
  EXPECT_EQ(d.profile, "PHR_SENSOR");
  EXPECT_EQ(d.offset_shift, 1.0);
  EXPECT_EQ(d.model.norm.line_off, 3065.5);  // 3066.5 in the file, 1-based
  EXPECT_EQ(d.model.norm.samp_off, 5187.0);  // 5188
  EXPECT_EQ(d.model.norm.lon_off, 144.955701364999);
  EXPECT_EQ(d.model.samp_num[1], 1.001026213740965);  // Inverse_Model, not Direct_Model
  ASSERT_TRUE(d.model.ground_validity.has_value());
  EXPECT_EQ(d.model.ground_validity->min_lon, 144.8381284886889);
  EXPECT_EQ(d.model.ground_validity->max_lat, -37.76134075817628);
  EXPECT_EQ(d.model.ground_validity->min_height, 0.0);
  EXPECT_EQ(d.model.ground_validity->max_height, 130.0);
  ASSERT_TRUE(d.model.image_validity.has_value());
  EXPECT_EQ(d.model.image_validity->min_col, 0.0);
  EXPECT_EQ(d.model.image_validity->max_col, 10375.0);
  EXPECT_EQ(d.model.image_validity->max_row, 6132.0);
  EXPECT_TRUE(d.direct_present);
  ASSERT_TRUE(d.direct.has_value());
  EXPECT_EQ(d.direct->lon_num[1], 0.9989747223589877);
}

TEST(DimapRpc, DimapV3ShiftFollowsGdalFirstCol) {
  const rfm::DimapRpc d = rfm::read_dimap_rpc_file(shared_data(kPneo));
  EXPECT_EQ(d.flavour, rfm::DimapFlavour::DimapV3);
  EXPECT_EQ(d.profile, "PNEO_SENSOR");
  EXPECT_EQ(d.offset_shift, 0.0);
  EXPECT_EQ(d.model.norm.line_off, 6084.0);
  ASSERT_TRUE(d.model.image_validity.has_value());
  EXPECT_EQ(d.model.image_validity->max_col, 11729.0);

  // GDAL 3.6.2 subtracts FIRST_COL from both offsets: a file with FIRST_COL 1
  // must give 6083 / 5863, in GDAL and here.
  const std::string text = replaced(rfm::read_text_file(shared_data(kPneo)),
                                    "<FIRST_COL>0</FIRST_COL>", "<FIRST_COL>1</FIRST_COL>");
  TempDir dir;
  write(dir.file("RPC_x.XML"), text);
  rfm::test::write_blank_geotiff(dir.file("IMG_x_R1C1.tif"), 16, 16);
  const rfm::KeyValues gdal = rfm::test::gdal_rpc_domain(dir.file("IMG_x_R1C1.tif"));
  const rfm::RfmModel ours = rfm::read_model(dir.file("RPC_x.XML"));
  EXPECT_EQ(ours.norm.line_off, 6083.0);
  EXPECT_EQ(ours.norm.samp_off, 5863.0);
  ASSERT_NE(rfm::find_key(gdal, "LINE_OFF"), nullptr);
  EXPECT_EQ(*rfm::parse_double(*rfm::find_key(gdal, "LINE_OFF")), ours.norm.line_off);
  EXPECT_EQ(*rfm::parse_double(*rfm::find_key(gdal, "SAMP_OFF")), ours.norm.samp_off);
}

TEST(DimapRpc, PhrDimapV1GlobalRfm) {
  const rfm::DimapRpc d = rfm::read_dimap_rpc_file(shared_data(kPhr));
  EXPECT_EQ(d.flavour, rfm::DimapFlavour::PhrDimapV1);
  EXPECT_EQ(d.profile, "PHR_SYSTEM_RECTIFIED_PRODUCT");
  EXPECT_EQ(d.model.norm.lon_scale, 0.1118051886786475);  // Lon.A
  EXPECT_EQ(d.model.norm.lon_off, 2.230206949755298);     // Lon.B
  EXPECT_EQ(d.model.samp_num[0], 0.00235024480185869);    // F_COL value 1
  EXPECT_EQ(d.model.samp_den[0], 1.0);                    // F_COL value 21
  ASSERT_TRUE(d.direct.has_value());
  EXPECT_EQ(d.direct->lon_num[0], -0.00234038083880009);
}

TEST(DimapRpcErrors, MessagesNameTheFileAndTheElement) {
  TempDir dir;
  const std::string ple = rfm::read_text_file(shared_data(kPle));
  const std::string f = dir.file("RPC_bad.XML");

  write(f, replaced(ple, "<LINE_OFF>3066.5</LINE_OFF>", ""));
  std::string msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("RPC_bad.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Global_RFM.RFM_Validity.LINE_OFF"), std::string::npos) << msg;

  write(f, replaced(ple, "<LINE_NUM_COEFF_3>-1.000897149470987</LINE_NUM_COEFF_3>",
                    "<LINE_NUM_COEFF_3>-1.0x</LINE_NUM_COEFF_3>"));
  msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("Inverse_Model.LINE_NUM_COEFF_3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'-1.0x'"), std::string::npos) << msg;

  write(f, replaced(ple, "<SAMP_SCALE>5187</SAMP_SCALE>", "<SAMP_SCALE>0</SAMP_SCALE>"));
  msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("SAMP_SCALE"), std::string::npos) << msg;

  write(f, ple.substr(0, ple.size() / 2));
  msg = message_of([&] { rfm::read_dimap_rpc(f); });
  EXPECT_NE(msg.find("RPC_bad.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not well-formed XML"), std::string::npos) << msg;

  // A DIM_*.XML has no RPC: say so.
  msg = message_of([&] { rfm::read_model(shared_data("rpc/gdal_autotest/DIM_md_ple.XML")); });
  EXPECT_NE(msg.find("DIM_md_ple.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Global_RFM"), std::string::npos) << msg;

  msg = message_of([&] { rfm::parse_dimap_rpc("<isd/>", "x.xml"); });
  EXPECT_NE(msg.find("<isd>"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Dimap_Document"), std::string::npos) << msg;
}

// GDAL ignores the direct model; a broken one must not make the RPC unreadable.
TEST(DimapRpcErrors, BrokenDirectModelIsReportedNotFatal) {
  const std::string ple = rfm::read_text_file(shared_data(kPle));
  const rfm::DimapRpc d =
      rfm::parse_dimap_rpc(replaced(ple, "<SAMP_NUM_COEFF_2>0.9989747223589877</SAMP_NUM_COEFF_2>",
                                    "<SAMP_NUM_COEFF_2>oops</SAMP_NUM_COEFF_2>"),
                           "RPC_direct.XML");
  EXPECT_TRUE(d.direct_present);
  EXPECT_FALSE(d.direct.has_value());
  EXPECT_NE(d.direct_problem.find("Direct_Model.SAMP_NUM_COEFF_2"), std::string::npos)
      << d.direct_problem;
  EXPECT_EQ(d.model.samp_num[1], 1.001026213740965);
}

TEST(DimapRpcErrors, PhrDimapV1CoefficientCount) {
  const std::string phr = rfm::read_text_file(shared_data(kPhr));
  const std::size_t b = phr.find("<F_ROW>");
  ASSERT_NE(b, std::string::npos);
  const std::size_t e = phr.find("</F_ROW>", b);
  const std::size_t last_space = phr.rfind(' ', e);
  const std::string cut = phr.substr(0, last_space) + phr.substr(e);  // 39 values
  const std::string msg = message_of([&] { rfm::parse_dimap_rpc(cut, "PHRDIMAP_cut.XML"); });
  EXPECT_NE(msg.find("PHRDIMAP_cut.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Inverse_Model.F_ROW"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 40 numbers"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found 39"), std::string::npos) << msg;
}

TEST(DgXmlRpc, KnownValuesAndErrors) {
  const rfm::RfmModel m = rfm::read_dg_xml_rpc(shared_data("rpc/gdal_autotest/md_dg_2.XML"));
  EXPECT_EQ(m.norm.line_off, 812.0);
  EXPECT_EQ(m.norm.samp_scale, 1152.0);
  EXPECT_EQ(m.err_bias, 1.49);
  EXPECT_EQ(m.err_rand, 0.58);
  EXPECT_EQ(m.line_num[0], -6.181087e-03);

  TempDir dir;
  const std::string text = rfm::read_text_file(shared_data("rpc/gdal_autotest/md_dg_2.XML"));
  const std::string f = dir.file("bad.XML");
  write(f, replaced(text, "<LINEOFFSET>812</LINEOFFSET>", ""));
  std::string msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("bad.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("RPB.IMAGE.LINEOFFSET"), std::string::npos) << msg;

  write(f, replaced(text, "<HEIGHTSCALE>501</HEIGHTSCALE>", "<HEIGHTSCALE>abc</HEIGHTSCALE>"));
  msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("HEIGHT_SCALE"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'abc'"), std::string::npos) << msg;

  write(f, "<?xml version=\"1.0\"?>\n<isd><IMD/></isd>\n");
  msg = message_of([&] { rfm::read_model(f); });
  EXPECT_NE(msg.find("bad.XML"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no RPB.IMAGE"), std::string::npos) << msg;
}

TEST(GdalRpcSource, ErrorsNameTheFile) {
  TempDir dir;
  rfm::test::write_blank_geotiff(dir.file("blank.tif"), 8, 8);
  std::string msg = message_of([&] { rfm::read_gdal_rpc_model(dir.file("blank.tif")); });
  EXPECT_NE(msg.find("blank.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("GTiff"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no RPC"), std::string::npos) << msg;
  EXPECT_TRUE(rfm::read_gdal_rpc_domain(dir.file("blank.tif")).empty());

  write(dir.file("junk.bin"), std::string("\x01\x02\x00\x03junk", 8));
  msg = message_of([&] { rfm::read_gdal_rpc_model(dir.file("junk.bin")); });
  EXPECT_NE(msg.find("junk.bin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("GDAL cannot open"), std::string::npos) << msg;
}

TEST(GdalRpcSource, PamFileWithoutRpcDomain) {
  TempDir dir;
  write(dir.file("scene.tif.aux.xml"),
        "<PAMDataset><Metadata><MDI key=\"A\">1</MDI></Metadata></PAMDataset>\n");
  const std::string msg = message_of([&] { rfm::read_model(dir.file("scene.tif.aux.xml")); });
  EXPECT_NE(msg.find("scene.tif.aux.xml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("domain=\"RPC\""), std::string::npos) << msg;
}

TEST(ModelIo, ContentDecidesBeforeTheName) {
  TempDir dir;
  // DIMAP content under a misleading name, RPB content named .json.
  fs::copy_file(shared_data(kPle), dir.file("looks_like.txt"));
  EXPECT_EQ(rfm::read_model(dir.file("looks_like.txt")).source_format, "DIMAP_V2");
  fs::copy_file(shared_data("rpc/gdal_autotest/md_dg.RPB"), dir.file("model.json"));
  EXPECT_EQ(rfm::read_model(dir.file("model.json")).source_format, "RPB");
  fs::copy_file(shared_data("rpc/gdal_autotest/RPC-md_alos.txt"), dir.file("alos.dat"));
  EXPECT_EQ(rfm::read_model(dir.file("alos.dat")).source_format, "ALOS_RPC");
  // The name decides when the content says nothing: an .RPB parser error.
  write(dir.file("empty.RPB"), "satId = \"X\";\n");
  const std::string msg = message_of([&] { rfm::read_model(dir.file("empty.RPB")); });
  EXPECT_NE(msg.find("empty.RPB"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("unknown format"), std::string::npos) << msg;
  // An explicit format is obeyed.
  EXPECT_EQ(rfm::read_model(dir.file("looks_like.txt"), rfm::ModelFormat::DimapXml).source_format,
            "DIMAP_V2");
}

TEST(ModelIo, UnknownAndMissingSources) {
  TempDir dir;
  write(dir.file("notes.txt"), "hello, this is not a model\n");
  std::string msg = message_of([&] { rfm::read_model(dir.file("notes.txt")); });
  EXPECT_NE(msg.find("notes.txt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown format"), std::string::npos) << msg;
  EXPECT_NE(msg.find(".RPB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("DIMAP"), std::string::npos) << msg;

  msg = message_of([&] { rfm::read_model(dir.file("absent.RPB")); });
  EXPECT_NE(msg.find("absent.RPB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;

  // GDAL opens it, but it carries no RPC.
  rfm::test::write_blank_geotiff(dir.file("blank.tif"), 8, 8);
  msg = message_of([&] { rfm::read_model(dir.file("blank.tif")); });
  EXPECT_NE(msg.find("blank.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no RPC"), std::string::npos) << msg;
}

TEST(ModelIo, WriteDispatchByNameRoundTrips) {
  const rfm::RfmModel m = rfm::read_model(shared_data(kPle));
  TempDir dir;
  for (const char* name : {"out.RPB", "out.rpb", "scene_RPC.TXT", "scene_rpc.txt", "m.json"}) {
    SCOPED_TRACE(name);
    rfm::write_model(m, dir.file(name), false);
    const rfm::RfmModel back = rfm::read_model(dir.file(name));
    const rfm::GroundBox b = m.ground_domain();
    for (int i = 0; i <= 4; ++i) {
      const rfm::GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * i / 4.0,
                               b.max_lat - (b.max_lat - b.min_lat) * i / 4.0,
                               b.min_height + (b.max_height - b.min_height) * i / 4.0};
      const rfm::ImagePoint p = rfm::ground_to_image(m, g), q = rfm::ground_to_image(back, g);
      EXPECT_EQ(p.col, q.col);
      EXPECT_EQ(p.row, q.row);
    }
  }
  EXPECT_EQ(rfm::format_for_destination("a/b.RPB"), rfm::ModelFormat::Rpb);
  EXPECT_EQ(rfm::format_for_destination("x_RPC.TXT"), rfm::ModelFormat::RpcTxt);
  EXPECT_EQ(rfm::format_for_destination("x.JSON"), rfm::ModelFormat::Json);

  std::string msg = message_of([&] { rfm::write_model(m, dir.file("out.xml"), false); });
  EXPECT_NE(msg.find("out.xml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NAME.RPB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NAME_RPC.TXT"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NAME.json"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.file("out.xml")));

  const std::string before = rfm::read_text_file(dir.file("out.RPB"));
  rfm::RfmModel other = m;
  other.norm.line_off += 1.0;
  msg = message_of([&] { rfm::write_model(other, dir.file("out.RPB"), false); });
  EXPECT_NE(msg.find("out.RPB"), std::string::npos) << msg;
  EXPECT_EQ(rfm::read_text_file(dir.file("out.RPB")), before);
  rfm::write_model(other, dir.file("out.RPB"), true);
  EXPECT_EQ(rfm::read_model(dir.file("out.RPB")).norm.line_off, other.norm.line_off);
}

}  // namespace
