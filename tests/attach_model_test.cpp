// attach_model: after attaching, GDAL 3.6.2 itself (the gdaltransform tool
// and the RPC transformer on the reopened dataset) must use our model, and
// attach_model must refuse to write files GDAL would ignore.
#include "rfm/formats/attach_model.hpp"

#include <cpl_string.h>
#include <gdal.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "formats/gdal_rpc_source.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/formats/rpc_metadata.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/error.hpp"
#include "support/cli_runner.hpp"
#include "support/error_message.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using rfm::AttachAs;
using rfm::test::TempDir;

namespace {

using rfm::test::message_of;

rfm::RfmModel model_a() {
  return rfm::read_model(rfm::test::shared_data("rpc/gdal_autotest/test_rpc.txt"));
}

// Same image geometry shifted by 100 lines: tells which model GDAL uses.
rfm::RfmModel model_b() {
  rfm::RfmModel m = model_a();
  m.norm.line_off += 100.0;
  return m;
}

std::vector<rfm::GroundPoint> probe_points(const rfm::RfmModel& m) {
  const rfm::GroundBox b = m.ground_domain();
  std::vector<rfm::GroundPoint> pts;
  for (int i = 0; i <= 2; ++i)
    for (int k = 0; k <= 1; ++k)
      pts.push_back({b.min_lon + (b.max_lon - b.min_lon) * (0.1 + 0.4 * i),
                     b.min_lat + (b.max_lat - b.min_lat) * (0.8 - 0.3 * i),
                     b.min_height + (b.max_height - b.min_height) * k});
  return pts;
}

// The real tool: `gdaltransform -rpc -i -output_xy IMAGE`, ground in, pixel out.
std::vector<rfm::ImagePoint> gdaltransform_rpc(const std::string& image,
                                               const std::vector<rfm::GroundPoint>& pts) {
  std::ostringstream in;
  in.precision(17);
  for (const auto& g : pts) in << g.lon << ' ' << g.lat << ' ' << g.height << "\\n";
  std::string out;
  const int rc = rfm::test::run_command(
      "printf '" + in.str() + "' | gdaltransform -rpc -i -output_xy '" + image + "'", &out);
  EXPECT_EQ(rc, 0) << out;
  std::istringstream lines(out);
  std::vector<rfm::ImagePoint> res;
  rfm::ImagePoint p;
  while (lines >> p.col >> p.row) res.push_back(p);
  EXPECT_EQ(res.size(), pts.size()) << out;
  return res;
}

double max_tool_difference(const std::string& image, const rfm::RfmModel& m) {
  const auto pts = probe_points(m);
  const auto got = gdaltransform_rpc(image, pts);
  double worst = got.size() == pts.size() ? 0.0 : 1e300;
  for (std::size_t i = 0; i < got.size() && i < pts.size(); ++i) {
    const rfm::ImagePoint ours = rfm::ground_to_image(m, pts[i]);
    worst = std::max({worst, std::fabs(ours.col - got[i].col), std::fabs(ours.row - got[i].row)});
  }
  return worst;
}

// GDAL's transformer built from the RPC domain GDAL reads for IMAGE, on an
// 11x11x5 grid.
double max_api_difference(const std::string& image, const rfm::RfmModel& m) {
  const rfm::test::GdalRpcOracle oracle(rfm::test::gdal_rpc_domain(image));
  const rfm::GroundBox b = m.ground_domain();
  double worst = 0.0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j)
      for (int k = 0; k <= 4; ++k) {
        const rfm::GroundPoint g{b.min_lon + (b.max_lon - b.min_lon) * i / 10.0,
                                 b.min_lat + (b.max_lat - b.min_lat) * j / 10.0,
                                 b.min_height + (b.max_height - b.min_height) * k / 4.0};
        rfm::ImagePoint e;
        if (!oracle.ground_to_image(g, e)) return 1e300;
        const rfm::ImagePoint o = rfm::ground_to_image(m, g);
        worst = std::max({worst, std::fabs(o.col - e.col), std::fabs(o.row - e.row)});
      }
  return worst;
}

// A GeoTIFF with the model in its RPC tag (GDAL writes the tag itself).
void write_geotiff_with_rpc_tag(const std::string& path, const rfm::RfmModel& m) {
  rfm::ensure_gdal_registered();
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), 16, 16, 1, GDT_Byte, nullptr);
  ASSERT_NE(ds, nullptr);
  char** md = nullptr;
  for (const auto& [k, v] : rfm::rpc_metadata_from_model(m))
    md = CSLSetNameValue(md, k.c_str(), v.c_str());
  GDALSetMetadata(ds, md, "RPC");
  CSLDestroy(md);
  GDALClose(ds);
  fs::remove(path + ".aux.xml");
}

TEST(AttachModel, SidecarNamesAreTheOnesGdalProbes) {
  EXPECT_EQ(rfm::attached_model_path("/d/scene.tif", AttachAs::Rpb), "/d/scene.RPB");
  EXPECT_EQ(rfm::attached_model_path("/d/scene.tif", AttachAs::RpcTxt), "/d/scene_RPC.TXT");
  EXPECT_EQ(rfm::attached_model_path("/d/scene.tif", AttachAs::Aux), "/d/scene.tif.aux.xml");
  EXPECT_EQ(rfm::attached_model_path("/d/a.b.TIF", AttachAs::Rpb), "/d/a.b.RPB");
  EXPECT_EQ(rfm::attach_as_from_string("RPC-TXT"), AttachAs::RpcTxt);
  EXPECT_NE(message_of([] { rfm::attach_as_from_string("tiff"); }).find("'tiff'"),
            std::string::npos);
}

TEST(AttachModel, GdaltransformUsesTheAttachedModelForEveryKind) {
  const rfm::RfmModel m = model_a();
  for (AttachAs as : {AttachAs::Rpb, AttachAs::RpcTxt, AttachAs::Aux}) {
    SCOPED_TRACE(rfm::to_string(as));
    TempDir dir;
    const std::string image = dir.file("scene.tif");
    rfm::test::write_blank_geotiff(image, 32, 32);
    const rfm::AttachResult r = rfm::attach_model(m, image, as, false);
    EXPECT_EQ(r.written_path, rfm::attached_model_path(image, as));
    EXPECT_TRUE(fs::exists(r.written_path));
    EXPECT_EQ(r.driver, "GTiff");
    EXPECT_TRUE(r.warnings.empty());
    const double tool = max_tool_difference(image, m), api = max_api_difference(image, m);
    EXPECT_LE(tool, 1e-6);
    EXPECT_LE(api, 1e-9);
    // What was written reads back as the same model, straight from the file.
    const rfm::RfmModel back = rfm::read_model(r.written_path);
    for (const auto& g : probe_points(m)) {
      EXPECT_EQ(rfm::ground_to_image(back, g).col, rfm::ground_to_image(m, g).col);
      EXPECT_EQ(rfm::ground_to_image(back, g).row, rfm::ground_to_image(m, g).row);
    }
    std::cout << "[ info ] attach " << rfm::to_string(as) << ": gdaltransform " << tool
              << " px, GDAL API " << api << " px\n";
  }
}

TEST(AttachModel, AuxIsMergedIntoAnExistingPamFile) {
  TempDir dir;
  const std::string image = dir.file("scene.tif");
  rfm::test::write_blank_geotiff(image, 16, 16);
  {
    std::ofstream aux(image + ".aux.xml");
    aux << "<PAMDataset>\n  <Metadata>\n    <MDI key=\"KEEP_ME\">yes</MDI>\n  </Metadata>\n"
           "  <PAMRasterBand band=\"1\">\n    <Description>band kept</Description>\n"
           "  </PAMRasterBand>\n</PAMDataset>\n";
  }
  rfm::attach_model(model_a(), image, AttachAs::Aux, false);
  EXPECT_LE(max_api_difference(image, model_a()), 1e-9);
  GDALDatasetH ds = GDALOpen(image.c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  const char* keep = GDALGetMetadataItem(ds, "KEEP_ME", nullptr);
  EXPECT_STREQ(keep ? keep : "", "yes");
  EXPECT_STREQ(GDALGetDescription(GDALGetRasterBand(ds, 1)), "band kept");
  GDALClose(ds);

  // A second attach needs overwrite; with it, the new model replaces the old.
  const std::string msg =
      message_of([&] { rfm::attach_model(model_b(), image, AttachAs::Aux, false); });
  EXPECT_NE(msg.find("scene.tif.aux.xml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("already holds an RPC"), std::string::npos) << msg;
  EXPECT_LE(max_api_difference(image, model_a()), 1e-9);
  rfm::attach_model(model_b(), image, AttachAs::Aux, true);
  EXPECT_LE(max_tool_difference(image, model_b()), 1e-6);
  EXPECT_LE(max_api_difference(image, model_b()), 1e-9);
}

TEST(AttachModel, RefusesAuxWhenTheGeotiffTagWouldShadowIt) {
  TempDir dir;
  const std::string image = dir.file("tagged.tif");
  write_geotiff_with_rpc_tag(image, model_a());
  const std::string msg =
      message_of([&] { rfm::attach_model(model_b(), image, AttachAs::Aux, true); });
  EXPECT_NE(msg.find("tagged.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("takes precedence"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(image + ".aux.xml"));
  // GDAL still uses the tag.
  EXPECT_LE(max_api_difference(image, model_a()), 1e-9);

  // An .RPB wins over the tag: allowed, with a warning about the tag.
  const rfm::AttachResult r = rfm::attach_model(model_b(), image, AttachAs::Rpb, false);
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_LE(max_tool_difference(image, model_b()), 1e-6);
}

TEST(AttachModel, RefusesRpcTxtWhenAnRpbWouldShadowIt) {
  TempDir dir;
  const std::string image = dir.file("scene.tif");
  rfm::test::write_blank_geotiff(image, 16, 16);
  rfm::attach_model(model_a(), image, AttachAs::Rpb, false);
  const std::string msg =
      message_of([&] { rfm::attach_model(model_b(), image, AttachAs::RpcTxt, true); });
  EXPECT_NE(msg.find("scene.RPB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("takes precedence"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.file("scene_RPC.TXT")));

  // The RPB itself is replaced only with overwrite.
  const std::string exists =
      message_of([&] { rfm::attach_model(model_b(), image, AttachAs::Rpb, false); });
  EXPECT_NE(exists.find("scene.RPB"), std::string::npos) << exists;
  EXPECT_NE(exists.find("already exists"), std::string::npos) << exists;
  EXPECT_LE(max_api_difference(image, model_a()), 1e-9);
  rfm::attach_model(model_b(), image, AttachAs::Rpb, true);
  EXPECT_LE(max_api_difference(image, model_b()), 1e-9);
}

// GDAL's PNG driver reads no .RPB: the write is undone and the error says so;
// .aux.xml works for it.
TEST(AttachModel, UndoesASidecarTheDriverIgnores) {
  TempDir dir;
  const std::string image = dir.file("plain.png");
  {
    rfm::ensure_gdal_registered();
    GDALDatasetH mem = GDALCreate(GDALGetDriverByName("MEM"), "", 8, 8, 1, GDT_Byte, nullptr);
    GDALDatasetH png = GDALCreateCopy(GDALGetDriverByName("PNG"), image.c_str(), mem, FALSE,
                                      nullptr, nullptr, nullptr);
    ASSERT_NE(png, nullptr);
    GDALClose(png);
    GDALClose(mem);
    fs::remove(image + ".aux.xml");
  }
  const std::string msg =
      message_of([&] { rfm::attach_model(model_a(), image, AttachAs::Rpb, false); });
  EXPECT_NE(msg.find("plain.RPB"), std::string::npos) << msg;
  EXPECT_NE(msg.find("PNG"), std::string::npos) << msg;
  EXPECT_NE(msg.find("removed"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.file("plain.RPB")));

  const rfm::AttachResult r = rfm::attach_model(model_a(), image, AttachAs::Aux, false);
  EXPECT_EQ(r.driver, "PNG");
  EXPECT_LE(max_tool_difference(image, model_a()), 1e-6);
  EXPECT_LE(max_api_difference(image, model_a()), 1e-9);
}

TEST(AttachModel, RefusesAnImageGdalCannotOpen) {
  TempDir dir;
  const std::string image = dir.file("not_an_image.tif");
  std::ofstream(image) << "hello";
  const std::string msg =
      message_of([&] { rfm::attach_model(model_a(), image, AttachAs::Rpb, false); });
  EXPECT_NE(msg.find("not_an_image.tif"), std::string::npos) << msg;
  EXPECT_NE(msg.find("GDAL cannot open"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(dir.file("not_an_image.RPB")));
}

}  // namespace
