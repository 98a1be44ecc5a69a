// Writes the orthorectification sample (samples/ortho/README.md) into a
// folder, deterministically:
//   rfm_make_ortho_sample [OUTPUT_DIR]    (default: samples/ortho/)
// * ortho_image.tif: 600 x 400 Byte, a checkerboard of 50 px squares with
//   grid lines every 100 px and each 100 px cell labelled "RC" (its row and
//   column), so that a wrong mapping is visible by eye;
// * ortho_image.RPB: its RFM (written with rfm::write_model), a rational
//   model of a 2 m pushbroom-like scene near 7.0 E 45.0 N looking about 10
//   degrees off nadir (0.09 px of column per metre of height);
// * ortho_affine.json: the same RFM with an image-space affine correction
//   (affine-corrected RFM, affine_correction.hpp);
// * ortho_dem.tif: Float32 EPSG:4326 DEM (about 20 m posts) covering the
//   scene with a margin: a 450 m hill on a tilted plane, ellipsoidal heights.
#include <gdal.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rfm/formats/model_io.hpp"
#include "rfm/model/rfm_model.hpp"
#include "rfm/util/error.hpp"
#include "sample_dem.hpp"

namespace {

using namespace rfm;

constexpr int kWidth = 600, kHeight = 400;

// 3 x 5 bitmaps of the digits 0-9, one string of 15 cells per digit.
constexpr const char* kDigits[10] = {
    "111101101101111", "010110010010111", "111001111100111", "111001111001111", "101101111001001",
    "111100111001111", "111100111101111", "111001001001001", "111101111101111", "111101111001111"};

void draw_digit(std::vector<unsigned char>& img, int digit, int x0, int y0, int scale) {
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 3; ++c)
      if (kDigits[digit][r * 3 + c] == '1')
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int x = x0 + c * scale + dx, y = y0 + r * scale + dy;
            if (x >= 0 && x < kWidth && y >= 0 && y < kHeight)
              img[static_cast<std::size_t>(y) * kWidth + x] = 0;
          }
}

std::vector<unsigned char> make_image() {
  std::vector<unsigned char> img(static_cast<std::size_t>(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      unsigned char v = ((x / 50 + y / 50) % 2) ? 200 : 90;
      if (x % 100 < 2 || y % 100 < 2) v = 255;
      img[static_cast<std::size_t>(y) * kWidth + x] = v;
    }
  for (int r = 0; r < kHeight / 100; ++r)
    for (int c = 0; c < kWidth / 100; ++c) {
      draw_digit(img, r, c * 100 + 8, r * 100 + 8, 4);
      draw_digit(img, c, c * 100 + 24, r * 100 + 8, 4);
    }
  return img;
}

RfmModel make_model() {
  RfmModel m;
  m.norm.samp_off = 299.5;
  m.norm.samp_scale = 300.0;
  m.norm.line_off = 199.5;
  m.norm.line_scale = 200.0;
  m.norm.lon_off = 7.0;
  m.norm.lat_off = 45.0;
  // 300 px * 2 m = 600 m east, 200 px * 2 m = 400 m north.
  m.norm.lon_scale = 600.0 / (111319.49 * std::cos(45.0 * 3.14159265358979323846 / 180.0));
  m.norm.lat_scale = 400.0 / 111131.75;
  m.norm.height_off = 500.0;
  m.norm.height_scale = 500.0;
  // RPC00B terms: 0:1 1:L 2:P 3:H 4:LP 5:LH 6:PH 7:L2 8:P2 9:H2 ...
  m.samp_num = {0.002, 1.0, 0.04, 0.15, 0.01, 0.002, 0.0, 0.006, 0.0, 0.0};
  m.samp_den = {1.0, 0.015, 0.008, 0.002};
  m.line_num = {-0.003, -0.03, -1.0, 0.05, 0.0, 0.0, 0.003, 0.0, 0.008, 0.0};
  m.line_den = {1.0, 0.01, -0.012, 0.001};
  m.err_bias = 1.5;
  m.err_rand = 0.5;
  return m;
}

void write_image(const std::string& path) {
  const std::vector<unsigned char> img = make_image();
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  const char* options[] = {"COMPRESS=DEFLATE", "ZLEVEL=9", nullptr};
  GDALDatasetH ds =
      GDALCreate(drv, path.c_str(), kWidth, kHeight, 1, GDT_Byte, const_cast<char**>(options));
  if (!ds) throw Error(ErrorKind::Io, path, "cannot create the image");
  if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, kWidth, kHeight,
                   const_cast<unsigned char*>(img.data()), kWidth, kHeight, GDT_Byte, 0,
                   0) != CE_None)
    throw Error(ErrorKind::Io, path, "cannot write the pixels");
  GDALClose(ds);
  std::printf("wrote %s\n", path.c_str());
}

void write_dem(const std::string& path) {
  const double x0 = 6.986, y0 = 45.0075, dx = 0.00025, dy = 0.00018;
  const int nx = 112, ny = 84;
  std::vector<float> h(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double lon = x0 + (i + 0.5) * dx, lat = y0 - (j + 0.5) * dy;
      const double e = (lon - 7.0) * 78715.0, n = (lat - 45.0) * 111132.0;  // metres
      const double hill =
          450.0 * std::exp(-((e - 120) * (e - 120) + (n + 60) * (n + 60)) / (2.0 * 260.0 * 260.0));
      h[static_cast<std::size_t>(j) * nx + i] = static_cast<float>(420.0 + 0.08 * e + hill);
    }
  samples::write_dem(path, "EPSG:4326", x0, y0, dx, dy, nx, ny, h);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    GDALAllRegister();
    const std::string dir = argc > 1 ? argv[1] : RFM_ORTHO_SAMPLES_DIR;
    write_image(dir + "/ortho_image.tif");
    RfmModel model = make_model();
    write_model(model, dir + "/ortho_image.RPB", true);
    std::printf("wrote %s\n", (dir + "/ortho_image.RPB").c_str());
    AffineCorrection c;
    c.row = {1.002, 0.0015, -3.5};
    c.col = {-0.001, 0.997, 4.25};
    model.affine_correction = c;
    write_model(model, dir + "/ortho_affine.json", true);
    std::printf("wrote %s\n", (dir + "/ortho_affine.json").c_str());
    write_dem(dir + "/ortho_dem.tif");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rfm_make_ortho_sample: %s\n", e.what());
    return 1;
  }
}
