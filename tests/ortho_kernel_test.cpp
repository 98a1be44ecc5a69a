// rfm ortho's own nearest-neighbour warp kernel against GDAL's warper: the
// same transformer through both (-wo RFM_WARP_KERNEL=GDAL forces GDAL's),
// every output byte equal, on the QuickBird-2 sample with a DEM and at a
// constant height, approximated and exact, with several bands, UInt16 and
// Float32, source and output nodata, -multi, odd sizes, small warp memory
// (many chunks, tight source windows) and extents reaching past the image;
// and every case the kernel does not do goes to GDAL's warper.
#include <cpl_conv.h>
#include <gdal.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "rfm/gdal/ortho_report.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/gdal/wgs84_wkt.hpp"
#include "rfm/util/error.hpp"
#include "support/test_data.hpp"

namespace {

using namespace rfm;

const std::string kQb = test::shared_data("rpc/orthority/qb2_basic1b.tif");
// The scene: the image's footprint at about 703 m.
constexpr double kLon0 = 24.3597, kLat0 = -33.7346, kLon1 = 24.4202, kLat1 = -33.6484;

// Hills on 1" posts over the scene and a margin, Float32 GeoTIFF.
void write_dem(const std::string& path) {
  const double d = 1.0 / 3600.0, m = 0.02;
  const int nx = static_cast<int>((kLon1 - kLon0 + 2 * m) / d) + 1,
            ny = static_cast<int>((kLat1 - kLat0 + 2 * m) / d) + 1;
  std::vector<float> h(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      h[static_cast<std::size_t>(j) * nx + i] =
          static_cast<float>(703 + 120 * std::sin(i * 0.21) * std::cos(j * 0.17));
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), nx, ny, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {kLon0 - m, d, 0, kLat1 + m, 0, -d};
  GDALSetGeoTransform(ds, gt);
  GDALSetProjection(ds, gdal::wgs84_wkt().c_str());
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, nx, ny, h.data(), nx, ny,
                         GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
}

// The QuickBird image as BANDS bands of `type` (band b: value * scale + b,
// a different image per band), with its RPC; with `nodata`, source pixels
// below hole + 10 b become nodata (1000, one value for all bands as GeoTIFF
// stores it; the holes differ from band to band).
void write_image(const std::string& path, int bands, GDALDataType type, double scale,
                 bool nodata = false, double hole = 40) {
  GDALDatasetH src = GDALOpen(kQb.c_str(), GA_ReadOnly);
  ASSERT_NE(src, nullptr);
  const int w = GDALGetRasterXSize(src), h = GDALGetRasterYSize(src);
  std::vector<double> v(static_cast<std::size_t>(w) * h);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(src, 1), GF_Read, 0, 0, w, h, v.data(), w, h,
                         GDT_Float64, 0, 0),
            CE_None);
  GDALDatasetH ds =
      GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, bands, type, nullptr);
  ASSERT_NE(ds, nullptr);
  GDALSetMetadata(ds, GDALGetMetadata(src, "RPC"), "RPC");
  for (int b = 1; b <= bands; ++b) {
    const double nd = 1000.0;
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
      out[i] = (nodata && v[i] < hole + 10 * b) ? nd : v[i] * scale + b;
    GDALRasterBandH band = GDALGetRasterBand(ds, b);
    if (nodata) GDALSetRasterNoDataValue(band, nd);
    ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, w, h, out.data(), w, h, GDT_Float64, 0, 0),
              CE_None);
  }
  GDALClose(ds);
  GDALClose(src);
}

// Every band's bytes, the band count and type.
struct Pixels {
  int width = 0, height = 0, bands = 0;
  GDALDataType type = GDT_Unknown;
  std::vector<GByte> bytes;
};

Pixels read_pixels(const std::string& path) {
  Pixels p;
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  if (!ds) return p;
  p.width = GDALGetRasterXSize(ds);
  p.height = GDALGetRasterYSize(ds);
  p.bands = GDALGetRasterCount(ds);
  p.type = GDALGetRasterDataType(GDALGetRasterBand(ds, 1));
  const int word = GDALGetDataTypeSizeBytes(p.type);
  p.bytes.resize(static_cast<std::size_t>(p.width) * p.height * p.bands * word);
  if (GDALDatasetRasterIO(ds, GF_Read, 0, 0, p.width, p.height, p.bytes.data(), p.width, p.height,
                          p.type, p.bands, nullptr, 0, 0, 0) != CE_None)
    p.bytes.clear();
  GDALClose(ds);
  return p;
}

// Values that are not the first band's initial value (work actually done).
std::size_t count_written(const Pixels& p, double init) {
  std::vector<double> v(static_cast<std::size_t>(p.width) * p.height);
  GDALCopyWords64(p.bytes.data(), p.type, GDALGetDataTypeSizeBytes(p.type), v.data(), GDT_Float64,
                  8, static_cast<GPtrDiff_t>(v.size()));
  std::size_t n = 0;
  for (double x : v) n += x != init && !std::isnan(x);
  return n;
}

class OrthoKernel : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    GDALAllRegister();
    dir_ = new test::TempDir;
    write_dem(dir_->file("dem.tif"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }

  OrthoOptions base(const std::string& image, const std::string& out) const {
    OrthoOptions o;
    o.image_path = image;
    o.output_path = file(out);
    o.heights.dem_path = file("dem.tif");
    o.size = std::array<int, 2>{601, 487};
    o.extent = std::array<double, 4>{kLon0, kLat0, kLon1, kLat1};
    o.overwrite = true;
    return o;
  }

  // rfm's kernel and GDAL's warper on `o`: the same bytes; returns rfm's.
  Pixels expect_same_as_gdal(OrthoOptions o, const std::string& expected_kernel = "rfm-nearest") {
    const std::string out = o.output_path;
    const OrthoResult ours = orthorectify(o);
    EXPECT_EQ(ours.warp_kernel, expected_kernel) << ours.warp_kernel_reason;
    o.output_path = out + ".gdal.tif";
    if (o.format != "GTiff") o.output_path = out + ".gdal";
    o.warp_options.push_back("RFM_WARP_KERNEL=GDAL");
    const OrthoResult theirs = orthorectify(o);
    EXPECT_EQ(theirs.warp_kernel, "gdal");
    EXPECT_NE(theirs.warp_kernel_reason.find("asked for"), std::string::npos);
    const Pixels a = read_pixels(out), b = read_pixels(o.output_path);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(a.bands, b.bands);
    EXPECT_EQ(a.type, b.type);
    EXPECT_FALSE(a.bytes.empty());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < std::min(a.bytes.size(), b.bytes.size()); ++i)
      differ += a.bytes[i] != b.bytes[i];
    EXPECT_EQ(a.bytes.size(), b.bytes.size());
    EXPECT_EQ(differ, 0u) << "bytes differing between rfm's kernel and GDAL's warper";
    return a;
  }

  static test::TempDir* dir_;
};

test::TempDir* OrthoKernel::dir_ = nullptr;

TEST_F(OrthoKernel, DemApproximatedSameAsGdal) {
  const Pixels p = expect_same_as_gdal(base(kQb, "dem_out.tif"));
  EXPECT_GT(count_written(p, 0), static_cast<std::size_t>(p.width * p.height / 2));
}

TEST_F(OrthoKernel, DemExactSameAsGdal) {
  OrthoOptions o = base(kQb, "exact.tif");
  o.max_error = 0;
  o.size = std::array<int, 2>{257, 199};
  expect_same_as_gdal(o);
}

TEST_F(OrthoKernel, ConstantHeightSameAsGdal) {
  OrthoOptions o = base(kQb, "height.tif");
  o.heights = HeightSource{};
  o.heights.constant = 703;
  expect_same_as_gdal(o);
}

// A grid twice the footprint: transforms that fail or fall outside the
// image, coordinates within a pixel of its edges (GDAL transforms them again
// alone).
TEST_F(OrthoKernel, ExtentPastTheImageSameAsGdal) {
  OrthoOptions o = base(kQb, "wide.tif");
  const double mx = 0.5 * (kLon1 - kLon0), my = 0.5 * (kLat1 - kLat0);
  o.extent = std::array<double, 4>{kLon0 - mx, kLat0 - my, kLon1 + mx, kLat1 + 0.2 * my};
  o.size = std::array<int, 2>{999, 1001};
  o.dst_nodata = "255";
  const Pixels p = expect_same_as_gdal(o);
  const std::size_t written = count_written(p, 255);
  EXPECT_GT(written, static_cast<std::size_t>(p.width * p.height / 8));
  EXPECT_LT(written, static_cast<std::size_t>(p.width * p.height / 2));
}

// 1 MB of warp memory: GDAL splits the output in many chunks, each with its
// own source window that the kernel must respect.
TEST_F(OrthoKernel, ManySmallChunksSameAsGdal) {
  OrthoOptions o = base(kQb, "chunks.tif");
  o.warp_memory = 1;
  o.size = std::array<int, 2>{1203, 1111};
  expect_same_as_gdal(o);
}

TEST_F(OrthoKernel, MultiBandUInt16WithNodataSameAsGdal) {
  const std::string image = file("u16.tif");
  write_image(image, 3, GDT_UInt16, 257, true);
  OrthoOptions o = base(image, "u16_out.tif");
  const Pixels p = expect_same_as_gdal(o);
  EXPECT_EQ(p.bands, 3);
  EXPECT_EQ(p.type, GDT_UInt16);
  // The holes are there in band 1 (the output's nodata is the source's).
  const std::size_t plane = static_cast<std::size_t>(p.width) * p.height;
  const std::size_t data = count_written(p, 1000);
  EXPECT_GT(data, plane / 2);
  EXPECT_LT(data, plane - plane / 100);
  // Other output nodata values per band: their initial values stay where
  // the source has nodata.
  o.dst_nodata = "7 8 9";
  o.output_path = file("u16_dst.tif");
  expect_same_as_gdal(o);
}

TEST_F(OrthoKernel, Float32WithNodataAndMultiSameAsGdal) {
  const std::string image = file("f32.tif");
  write_image(image, 2, GDT_Float32, 0.37, true);
  OrthoOptions o = base(image, "f32_out.tif");
  o.multi = true;
  o.warp_memory = 2;
  const Pixels p = expect_same_as_gdal(o);
  EXPECT_EQ(p.type, GDT_Float32);
  o.dst_nodata = "nan";
  o.output_path = file("f32_nan.tif");
  expect_same_as_gdal(o);
  // -srcnodata None: the nodata values are warped as data.
  o.src_nodata = "None";
  o.dst_nodata.clear();
  o.output_path = file("f32_none.tif");
  expect_same_as_gdal(o);
}

// A source value equal to the output's nodata is copied as it is, as GDAL's
// nearest kernel does.
TEST_F(OrthoKernel, SourceValueEqualToOutputNodataSameAsGdal) {
  OrthoOptions o = base(kQb, "dst_nd.tif");
  o.dst_nodata = "100";
  o.multi = true;
  expect_same_as_gdal(o);
}

TEST_F(OrthoKernel, OutputTypeWiderThanSourceSameAsGdal) {
  OrthoOptions o = base(kQb, "ot.tif");
  o.output_type = "Float32";
  o.dst_nodata = "-1";
  const Pixels p = expect_same_as_gdal(o);
  EXPECT_EQ(p.type, GDT_Float32);
}

// A format GDAL only CreateCopy()s: the staged GeoTIFF is warped by rfm's
// kernel too.
TEST_F(OrthoKernel, CreateCopyFormatSameAsGdal) {
  OrthoOptions o = base(kQb, "png.png");
  o.format = "PNG";
  expect_same_as_gdal(o);
}

TEST_F(OrthoKernel, ProgressReachesTheEnd) {
  OrthoOptions o = base(kQb, "progress.tif");
  o.warp_memory = 1;
  std::vector<double> seen;
  o.progress = [](double f, const char*, void* arg) {
    static_cast<std::vector<double>*>(arg)->push_back(f);
    return TRUE;
  };
  o.progress_arg = &seen;
  const OrthoResult r = orthorectify(o);
  EXPECT_EQ(r.warp_kernel, "rfm-nearest");
  ASSERT_GT(seen.size(), 4u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  // Stopped by the callback: a clear error and no output.
  o.output_path = file("stopped.tif");
  o.progress = [](double f, const char*, void*) { return f < 0.3 ? TRUE : FALSE; };
  EXPECT_THROW(orthorectify(o), Error);
  EXPECT_FALSE(std::ifstream(o.output_path).good());
}

// What the kernel does not do goes to GDAL's warper, and the report says so.
TEST_F(OrthoKernel, OtherCasesFallBackToGdal) {
  auto kernel_of = [&](OrthoOptions o) {
    const OrthoResult r = orthorectify(o);
    return r.warp_kernel + (r.warp_kernel_reason.empty() ? "" : ": " + r.warp_kernel_reason);
  };
  OrthoOptions o = base(kQb, "fb.tif");
  o.size = std::array<int, 2>{101, 99};
  o.resampling = "bilinear";
  EXPECT_EQ(kernel_of(o), "gdal: resampling other than nearest");
  o.resampling = "near";
  o.dst_alpha = true;
  EXPECT_EQ(kernel_of(o), "gdal: alpha band");
  o.dst_alpha = false;
  o.warp_options = {"SKIP_NOSOURCE=YES"};
  EXPECT_EQ(kernel_of(o), "gdal: warp option SKIP_NOSOURCE=YES");
  o.warp_options = {"RFM_WARP_KERNEL=AUTO"};
  EXPECT_EQ(kernel_of(o), "rfm-nearest");
  o.warp_options = {"RFM_WARP_KERNEL=fast"};
  EXPECT_THROW(orthorectify(o), Error);
  o.warp_options.clear();
  // Explicit source nodata on several bands: GDAL's unified nodata.
  const std::string image = file("fb_u16.tif");
  write_image(image, 2, GDT_UInt16, 1);
  OrthoOptions m = base(image, "fb_u16_out.tif");
  m.size = o.size;
  m.src_nodata = "5";
  EXPECT_EQ(kernel_of(m), "gdal: warp option UNIFIED_SRC_NODATA=YES");
  // A source with a mask band.
  const std::string masked = file("masked.tif");
  write_image(masked, 1, GDT_Byte, 1);
  {
    GDALDatasetH ds = GDALOpen(masked.c_str(), GA_Update);
    ASSERT_NE(ds, nullptr);
    ASSERT_EQ(GDALCreateDatasetMaskBand(ds, GMF_PER_DATASET), CE_None);
    GDALClose(ds);
  }
  OrthoOptions k = base(masked, "masked_out.tif");
  k.size = o.size;
  EXPECT_EQ(kernel_of(k), "gdal: source mask band");
  // A warped VRT: GDAL warps it when it is read.
  o.format = "VRT";
  o.output_path = file("fb.vrt");
  EXPECT_EQ(kernel_of(o), "");
  // The JSON report names the kernel.
  o.format = "GTiff";
  o.output_path = file("fb.tif");
  const std::string json = ortho_result_json(orthorectify(o), o.output_path);
  EXPECT_NE(json.find("\"warp_kernel\": \"rfm-nearest\""), std::string::npos) << json;
}

}  // namespace
