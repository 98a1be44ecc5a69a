// --attach on an image that also has GCPs: QGIS georeferences it by the
// GCPs, so rfm warns, and --drop-gcps writes the GCP-free version (a VRT of
// the pixels when the GCPs are in the file, the .aux.xml without them when
// they are there), never touching the image's pixels.
#include <gdal.h>
#include <gdal_alg.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_runner.hpp"
#include "support/test_data.hpp"

namespace {

using rfm::test::kCli;
using rfm::test::run_command;
namespace fs = std::filesystem;

std::string sample(const std::string& name) {
  return std::string(RFM_SOURCE_DIR) + "/samples/ortho/" + name;
}

const char* kGcps =
    " -gcp 0 0 6.99 45.002 -gcp 600 0 7.006 45.002 -gcp 0 400 6.99 44.998 -gcp 600 400 7.006 "
    "44.998";

struct Opened {
  int gcps = -1;
  bool rpc = false;
  int checksum = -1;
};

Opened open_image(const std::string& path) {
  GDALAllRegister();
  Opened o;
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return o;
  o.gcps = GDALGetGCPCount(ds);
  o.rpc = GDALGetMetadata(ds, "RPC") != nullptr;
  o.checksum = GDALChecksumImage(GDALGetRasterBand(ds, 1), 0, 0, GDALGetRasterXSize(ds),
                                 GDALGetRasterYSize(ds));
  GDALClose(ds);
  return o;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(AttachGcps, GcpsInTheFileWarnAndDropGcpsWritesAGcpFreeVrt) {
  rfm::test::TempDir dir;
  const std::string img = dir.file("scene.tif");
  std::string out;
  ASSERT_EQ(run_command("gdal_translate -q" + std::string(kGcps) + " " + sample("ortho_image.tif") +
                            " " + img,
                        &out),
            0)
      << out;
  fs::remove(dir.file("scene.RPB"));  // gdal_translate copies no sidecar; be sure
  const std::string pixels = file_bytes(img);
  ASSERT_EQ(open_image(img).gcps, 4);
  ASSERT_EQ(run_command(kCli + " convert " + sample("ortho_image.RPB") + " --attach " + img, &out),
            0)
      << out;
  EXPECT_NE(out.find("has 4 GCPs: QGIS georeferences an image by its GCPs"), std::string::npos)
      << out;
  EXPECT_NE(out.find("--drop-gcps"), std::string::npos) << out;
  EXPECT_NE(out.find("scene.nogcps.vrt"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir.file("scene.nogcps.vrt")));
  ASSERT_EQ(run_command(kCli + " convert " + sample("ortho_image.RPB") + " --attach " + img +
                            " --drop-gcps --overwrite",
                        &out),
            0)
      << out;
  EXPECT_EQ(out.find("GCPs: QGIS"), std::string::npos) << out;
  EXPECT_NE(out.find("Wrote the GCP-free version"), std::string::npos) << out;
  const Opened vrt = open_image(dir.file("scene.nogcps.vrt"));
  const Opened tif = open_image(img);
  EXPECT_EQ(vrt.gcps, 0);
  EXPECT_TRUE(vrt.rpc);
  EXPECT_EQ(vrt.checksum, tif.checksum);
  EXPECT_EQ(tif.gcps, 4);  // the image itself keeps them
  EXPECT_EQ(file_bytes(img), pixels);
  // gdalwarp -rpc on the VRT: the attached RPC, as on the image.
  ASSERT_EQ(run_command("gdalwarp -q -rpc -to RPC_HEIGHT=650 -te 6.9925 44.9965 7.0075 45.0035 "
                        "-tr 0.0001 0.0001 " +
                            dir.file("scene.nogcps.vrt") + " " + dir.file("a.tif") +
                            " && gdalwarp -q -rpc -to RPC_HEIGHT=650 -te 6.9925 44.9965 7.0075 "
                            "45.0035 -tr 0.0001 0.0001 " +
                            img + " " + dir.file("b.tif"),
                        &out),
            0)
      << out;
  EXPECT_EQ(open_image(dir.file("a.tif")).checksum, open_image(dir.file("b.tif")).checksum);
}

TEST(AttachGcps, GcpsInTheAuxXmlAreRemovedFromIt) {
  rfm::test::TempDir dir;
  const std::string img = dir.file("scene.png");
  std::string out;
  // PNG holds no GCPs: GDAL puts them into scene.png.aux.xml.
  ASSERT_EQ(run_command("gdal_translate -q -of PNG" + std::string(kGcps) + " " +
                            sample("ortho_image.tif") + " " + img,
                        &out),
            0)
      << out;
  ASSERT_TRUE(fs::exists(img + ".aux.xml"));
  const std::string pixels = file_bytes(img);
  ASSERT_EQ(run_command(kCli + " convert " + sample("ortho_image.RPB") + " --attach " + img +
                            " --as aux --overwrite --drop-gcps",
                        &out),
            0)
      << out;
  const Opened o = open_image(img);
  EXPECT_EQ(o.gcps, 0);
  EXPECT_TRUE(o.rpc);
  EXPECT_EQ(file_bytes(img), pixels);
  EXPECT_FALSE(fs::exists(dir.file("scene.nogcps.vrt")));
  EXPECT_EQ(file_bytes(img + ".aux.xml").find("GCPList"), std::string::npos);
}

// rfm refine --attach: the same warning, and --drop-gcps.
TEST(AttachGcps, RefineAttachWarnsAndDrops) {
  rfm::test::TempDir dir;
  const std::string img = dir.file("scene.tif");
  std::string out;
  ASSERT_EQ(run_command("gdal_translate -q" + std::string(kGcps) + " " + sample("ortho_image.tif") +
                            " " + img,
                        &out),
            0)
      << out;
  // GCPs where the sample's RPC puts these points, shifted by 1.5 columns.
  std::ofstream(dir.file("gcps.csv"))
      << "col,row,lon,lat,h\n315.59,202.40,7.0,45.0,650\n109.99,261.18,6.995,44.999,600\n"
         "479.98,145.00,7.004,45.001,700\n373.87,308.44,7.002,44.998,500\n"
         "202.76,92.91,6.997,45.002,640\n";
  const std::string refine = kCli + " refine " + sample("ortho_image.RPB") + " --gcps " +
                             dir.file("gcps.csv") + " --correction shift --attach " + img;
  ASSERT_EQ(run_command(refine, &out), 0) << out;
  EXPECT_NE(out.find("has 4 GCPs: QGIS georeferences an image by its GCPs"), std::string::npos)
      << out;
  EXPECT_NE(out.find("--drop-gcps"), std::string::npos) << out;
  ASSERT_EQ(run_command(refine + " --drop-gcps --overwrite", &out), 0) << out;
  EXPECT_NE(out.find("wrote the GCP-free version"), std::string::npos) << out;
  const Opened vrt = open_image(dir.file("scene.nogcps.vrt"));
  EXPECT_EQ(vrt.gcps, 0);
  EXPECT_TRUE(vrt.rpc);
  EXPECT_EQ(vrt.checksum, open_image(img).checksum);
}

TEST(AttachGcps, DropGcpsNeedsAttach) {
  std::string out;
  EXPECT_EQ(
      run_command(kCli + " convert " + sample("ortho_image.RPB") + " x.json --drop-gcps", &out), 2)
      << out;
  EXPECT_NE(out.find("--drop-gcps goes with --attach"), std::string::npos) << out;
}

}  // namespace
