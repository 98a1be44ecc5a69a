// The image-space-corrected RFM (Gong & Zhang 2003, section 5.2): the
// Brown-Conrady distortion, the correction grid and their inverse; the JSON
// form and its refusals; fits from rigorous models that carry a camera's
// lens distortion exactly (OpenSfM/ODM) and follow a pushbroom's attitude
// wobble (WorldView-1), judged at independent check points through
// RfmTransformer (the path of rfm eval, rfm ortho and the plugin).
#include "rfm/model/image_correction.hpp"

#include <gdal.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/json_model_format.hpp"
#include "rfm/fit/image_correction_fit.hpp"
#include "rfm/fit/sensor_fit.hpp"
#include "rfm/formats/model_io.hpp"
#include "rfm/gdal/orthorectify.hpp"
#include "rfm/model/model_description.hpp"
#include "rfm/sensors/frame_camera.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
#include "rfm/transform/rfm_transformer.hpp"
#include "support/cli_runner.hpp"
#include "support/error_message.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

const std::string kOdm = test::shared_data("rigorous/orthority_frame/reconstruction.json");
const std::string kWv1 = test::shared_data("rigorous/rpcm_worldview/rpc_WV1.xml");

BrownConradyDistortion odm_like_distortion() {
  BrownConradyDistortion d;
  d.principal_col = 683.2;
  d.principal_row = 459.8;
  d.scale_col = d.scale_row = 911.7;
  d.k1 = -0.264;
  d.k2 = 0.1019;
  d.k3 = -0.0258;
  d.p1 = -0.00073;
  d.p2 = 0.00026;
  return d;
}

TEST(BrownConradyDistortion, InverseToOneNanopixel) {
  const BrownConradyDistortion d = odm_like_distortion();
  double worst = 0.0, largest = 0.0;
  for (int i = 0; i <= 30; ++i)
    for (int j = 0; j <= 30; ++j) {
      const double row = -0.5 + 912.0 * i / 30.0, col = -0.5 + 1368.0 * j / 30.0;
      double dr = 0, dc = 0, r = 0, c = 0;
      d.distort(row, col, dr, dc);
      largest = std::max(largest, std::hypot(dr - row, dc - col));
      ASSERT_TRUE(d.undistort(dr, dc, r, c));
      worst = std::max(worst, std::hypot(r - row, c - col));
      // And the other way: an observed point undistorted and distorted back.
      ASSERT_TRUE(d.undistort(row, col, r, c));
      d.distort(r, c, dr, dc);
      worst = std::max(worst, std::hypot(dr - row, dc - col));
    }
  std::printf("Brown-Conrady: up to %.1f px of distortion, inverse within %.1e px\n", largest,
              worst);
  EXPECT_GT(largest, 10.0);
  EXPECT_LT(worst, 1e-9);
  // Inside the image the distortion is unfolded; three focal lengths out
  // the polynomial has turned back (k3 < 0) and the point has no image.
  EXPECT_TRUE(distortion_unfolded(d, 0.0, 0.0));
  EXPECT_FALSE(distortion_unfolded(d, d.principal_row, d.principal_col + 3.0 * d.scale_col));
  RfmModel folded;
  folded.distortion = d;
  double fr = 0, fc = 0;
  EXPECT_FALSE(
      image_from_rfm_pixel(folded, d.principal_row, d.principal_col + 3.0 * d.scale_col, fr, fc));
  // The formula at one point, by hand: x = 0.5, y = -0.25.
  double dr = 0, dc = 0;
  d.distort(d.principal_row - 0.25 * d.scale_row, d.principal_col + 0.5 * d.scale_col, dr, dc);
  const double x = 0.5, y = -0.25, r2 = x * x + y * y;
  const double radial = 1 + d.k1 * r2 + d.k2 * r2 * r2 + d.k3 * r2 * r2 * r2;
  EXPECT_NEAR(
      dc, d.principal_col + d.scale_col * (x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x)),
      1e-9);
  EXPECT_NEAR(
      dr, d.principal_row + d.scale_row * (y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y),
      1e-9);
}

CorrectionGrid linear_grid(double a, double b, double c) {
  // Coefficients sampled from a + b row + c col at the nodes: a cubic
  // B-spline reproduces a linear function exactly inside the lattice.
  CorrectionGrid g;
  g.row_origin = -100.0;
  g.col_origin = -50.0;
  g.row_spacing = 100.0;
  g.col_spacing = 50.0;
  g.rows = 12;
  g.cols = 9;
  for (int i = 0; i < g.rows; ++i)
    for (int j = 0; j < g.cols; ++j) {
      const double row = g.row_origin + i * g.row_spacing, col = g.col_origin + j * g.col_spacing;
      g.d_row.push_back(a + b * row + c * col);
      g.d_col.push_back(-a + c * row - b * col);
    }
  return g;
}

TEST(CorrectionGrid, ReproducesALinearFieldAndInverts) {
  const CorrectionGrid g = linear_grid(0.3, 2e-4, -1e-4);
  for (double row : {0.0, 123.4, 777.7})
    for (double col : {0.0, 66.6, 299.0}) {
      double dr = 0, dc = 0;
      g.displacement(row, col, dr, dc);
      EXPECT_NEAR(dr, 0.3 + 2e-4 * row - 1e-4 * col, 1e-12);
      EXPECT_NEAR(dc, -0.3 - 1e-4 * row - 2e-4 * col, 1e-12);
    }
  // Far outside the lattice the edge coefficients hold: finite, bounded.
  double dr = 0, dc = 0;
  g.displacement(1e12, -1e12, dr, dc);
  EXPECT_TRUE(std::isfinite(dr) && std::isfinite(dc));

  // The composed correction (distortion, grid, affine) and its inverse.
  RfmModel m;
  m.distortion = odm_like_distortion();
  m.correction_grid = g;
  AffineCorrection a;
  a.row = {1.0001, 2e-5, 0.7};
  a.col = {-3e-5, 0.9998, -1.2};
  m.affine_correction = a;
  double worst = 0.0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const double row = 912.0 * i / 20.0, col = 1368.0 * j / 20.0;
      double r = 0, c = 0, br = 0, bc = 0;
      ASSERT_TRUE(image_from_rfm_pixel(m, row, col, r, c));
      ASSERT_TRUE(rfm_from_image_pixel(m, r, c, br, bc));
      worst = std::max(worst, std::hypot(br - row, bc - col));
    }
  std::printf("distortion + grid + affine: inverse within %.1e px\n", worst);
  EXPECT_LT(worst, 1e-9);
  // The prepared kernel of RfmTransformer gives the same, and refuses the
  // same points beyond the fold.
  const ImageCorrectionKernel kernel(m);
  ASSERT_TRUE(kernel.active());
  double kernel_worst = 0.0;
  for (int i = -5; i <= 25; ++i)
    for (int j = -5; j <= 25; ++j) {
      const double row = 912.0 * i / 20.0, col = 1368.0 * j / 20.0;
      double r = 0, c = 0, kr = 0, kc = 0;
      const bool ok = image_from_rfm_pixel(m, row, col, r, c);
      ASSERT_EQ(kernel.image_from_rfm(row, col, kr, kc), ok) << row << " " << col;
      if (ok) kernel_worst = std::max(kernel_worst, std::hypot(kr - r, kc - c));
    }
  EXPECT_LT(kernel_worst, 1e-9);
  double fr = 0, fc = 0;
  EXPECT_FALSE(kernel.image_from_rfm(m.distortion->principal_row,
                                     m.distortion->principal_col + 3.0 * m.distortion->scale_col,
                                     fr, fc));
}

RfmModel corrected_sample_model() {
  RfmModel m = read_model(test::kDgRpb);
  m.distortion = odm_like_distortion();
  m.correction_grid = linear_grid(0.1, 1e-5, 2e-5);
  return m;
}

TEST(ImageCorrectionJson, RoundTripAndRefusals) {
  const RfmModel m = corrected_sample_model();
  const std::string text = format_json_model(m);
  const RfmModel back = parse_json_model(text, ErrorLocation("m.json"));
  ASSERT_TRUE(back.distortion && back.correction_grid);
  EXPECT_EQ(back.distortion->k3, m.distortion->k3);
  EXPECT_EQ(back.distortion->principal_row, m.distortion->principal_row);
  EXPECT_EQ(back.correction_grid->d_col, m.correction_grid->d_col);
  EXPECT_EQ(back.correction_grid->rows, 12);
  EXPECT_FALSE(is_plain_rpc00b(back));
  // The plain formats refuse it rather than drop the correction.
  test::TempDir dir;
  EXPECT_NE(test::message_of([&] { write_model(back, dir.file("x.RPB"), false); }).find("JSON"),
            std::string::npos);

  auto refusal = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    return test::message_of([&] { parse_json_model(t, ErrorLocation("m.json")); });
  };
  EXPECT_NE(refusal("\"scale_col\": ", "\"scale_col\": -").find("key distortion.scale_col"),
            std::string::npos);
  EXPECT_NE(refusal("\"k1\": ", "\"k9\": 1, \"k1\": ").find("distortion.k9: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("\"rows\": 12", "\"rows\": 11").find("correction_grid.d_row"),
            std::string::npos);
  EXPECT_NE(refusal("\"rows\": 12", "\"rows\": 0").find("correction_grid.rows"), std::string::npos);
  EXPECT_NE(refusal("\"rows\": 12", "\"rows\": 12.5").find("correction_grid.rows"),
            std::string::npos);
  EXPECT_NE(refusal("\"row_spacing\": 100.0", "\"row_spacing\": 0.001").find("slope bound"),
            std::string::npos);
  EXPECT_NE(refusal("\"d_col\": [", "\"d_col\": [\"x\", ").find("correction_grid.d_col"),
            std::string::npos);

  // rfm info describes it.
  const ModelDescription d = describe_model(back);
  const std::string info = description_to_text(d);
  EXPECT_NE(info.find("Lens distortion (Brown-Conrady"), std::string::npos) << info;
  EXPECT_NE(info.find("Correction grid (cubic B-spline): 12 x 9 nodes"), std::string::npos) << info;
  EXPECT_GT(d.distortion_max_px, 1.0);
  EXPECT_NE(description_to_json(d).find("\"correction_grid\""), std::string::npos);
}

// Independent check points: an n x n image grid offset from every fit grid,
// at `heights`, through the rigorous model (image + height -> ground) and
// back through the corrected model in RfmTransformer; and the transformer's
// inverse (image -> ground) against the rigorous ground point.
struct CheckResult {
  double max_px = 0.0, rms_px = 0.0, inverse_max_px = 0.0;
  std::size_t count = 0;
};

CheckResult check_against_rigorous(const SensorModel& sensor, const RfmModel& model, int n,
                                   const std::vector<double>& heights) {
  CheckResult r;
  const RfmTransformer t(model, {});
  double sum = 0.0;
  for (double h : heights) {
    std::vector<CartesianPoint> ground;
    std::vector<ImagePoint> image;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const ImagePoint p{sensor.width() * (j + 0.37) / n, sensor.height() * (i + 0.61) / n};
        image.push_back(p);
        ground.push_back(sensor.image_to_ground(p, h));
      }
    const std::vector<GroundPoint> geo = to_wgs84_geographic(sensor.crs(), ground);
    for (std::size_t k = 0; k < geo.size(); ++k) {
      double col = 0, row = 0;
      EXPECT_TRUE(t.ground_to_image_at(geo[k].lon, geo[k].lat, h, col, row));
      const double d = std::hypot(col - image[k].col, row - image[k].row);
      r.max_px = std::max(r.max_px, d);
      sum += d * d;
      ++r.count;
      // Image -> ground through the inverse of C, measured back in pixels.
      GroundPoint g;
      EXPECT_TRUE(t.image_to_ground(image[k].col, image[k].row, h, g));
      const ImagePoint back = sensor.ground_to_image(from_wgs84_geographic(sensor.crs(), {g})[0]);
      r.inverse_max_px =
          std::max(r.inverse_max_px, std::hypot(back.col - image[k].col, back.row - image[k].row));
    }
  }
  r.rms_px = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(r.count, 1)));
  return r;
}

// The layers of the ODM fits: 100 to 150 m below the cameras (as the
// reader's test), the same range for the four images.
HeightRange odm_heights(const std::vector<NamedSensorModel>& cams) {
  double hc = 0.0;
  for (const auto& c : cams)
    hc += c.model->height_of(dynamic_cast<const FrameCamera&>(*c.model).exterior().position);
  hc /= static_cast<double>(cams.size());
  return {hc - 150.0, hc - 100.0};
}

TEST(ImageCorrectionFit, OpenSfmImagesReproduceTheCamera) {
  const auto cams = read_sensor_models(kOdm);
  ASSERT_EQ(cams.size(), 4u);
  const HeightRange range = odm_heights(cams);
  test::TempDir dir;
  SensorFitOptions o;
  o.model_path = kOdm;
  o.height_range = range;
  o.outputs = {dir.file("{name}.json"), dir.file("{name}.RPB")};
  const SensorFitResult result = run_sensor_fit(o);
  ASSERT_EQ(result.images.size(), 4u);
  // The RPB holds the plain RFM and a warning says so, with its error.
  EXPECT_EQ(std::count_if(result.warnings.begin(), result.warnings.end(),
                          [](const std::string& w) {
                            return w.find("RPB holds the plain RFM") != std::string::npos;
                          }),
            4);
  const std::vector<double> heights{range.min, range.min + 17.0, range.max - 9.0, range.max};
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const SensorFitImage& image = result.images[i];
    EXPECT_EQ(image.correction.applied, ImageCorrectionMode::Distortion);
    const RfmModel corrected = read_model(dir.file(cams[i].name + ".json"));
    const RfmModel plain = read_model(dir.file(cams[i].name + ".RPB"));
    ASSERT_TRUE(corrected.distortion.has_value());
    const CheckResult c = check_against_rigorous(*cams[i].model, corrected, 25, heights);
    const CheckResult p = check_against_rigorous(*cams[i].model, plain, 25, heights);
    std::printf(
        "ODM %s at %zu independent check points: corrected max %.2e px rms %.2e px "
        "(inverse max %.2e px); plain RPC max %.2f px rms %.2f px; report check max %.2e / "
        "%.2f px\n",
        cams[i].name.c_str(), c.count, c.max_px, c.rms_px, c.inverse_max_px, p.max_px, p.rms_px,
        image.correction.corrected_check.max_px, image.correction.plain_check.max_px);
    EXPECT_LT(c.max_px, 0.01) << cams[i].name;
    EXPECT_LT(c.inverse_max_px, 0.01) << cams[i].name;
    EXPECT_GT(p.max_px, 1.0) << cams[i].name;  // 1.8-2.7 px: the cubic cannot follow the lens
    EXPECT_LT(image.correction.corrected_check.max_px, 0.01);
    EXPECT_GT(image.correction.plain_check.max_px, 1.0);
  }
  // none: no correction in the JSON.
  o.outputs = {dir.file("none_{name}.json")};
  o.image_correction = ImageCorrectionMode::None;
  run_sensor_fit(o);
  EXPECT_FALSE(read_model(dir.file("none_" + cams[0].name + ".json")).distortion.has_value());
  // distortion on a model without it is refused.
  o = SensorFitOptions{};
  o.model_path = kWv1;
  o.height_range = HeightRange{0.0, 100.0};
  o.outputs = {dir.file("wv1.json")};
  o.image_correction = ImageCorrectionMode::Distortion;
  EXPECT_NE(test::message_of([&] { run_sensor_fit(o); }).find("needs a frame camera"),
            std::string::npos);
}

// A two-band Float64 image whose values are the pixel centre's column and
// row: warped bilinearly, an ortho pixel holds the source position the
// transformer gave it (bilinear interpolation of a linear function is exact).
void write_coordinate_image(const std::string& path, int w, int h) {
  GDALDriverH gtiff = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(gtiff, path.c_str(), w, h, 2, GDT_Float64, nullptr);
  ASSERT_NE(ds, nullptr);
  std::vector<double> cols(static_cast<std::size_t>(w) * h), rows(cols.size());
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      cols[static_cast<std::size_t>(r) * w + c] = c + 0.5;
      rows[static_cast<std::size_t>(r) * w + c] = r + 0.5;
    }
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, w, h, cols.data(), w, h,
                         GDT_Float64, 0, 0),
            CE_None);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 2), GF_Write, 0, 0, w, h, rows.data(), w, h,
                         GDT_Float64, 0, 0),
            CE_None);
  GDALClose(ds);
}

// The largest distance (px) between an ortho's coordinate bands and the
// rigorous camera's image position of each ortho pixel centre at height h,
// over pixels whose source position is at least `margin` px inside the image.
double ortho_vs_rigorous(const std::string& ortho, const SensorModel& cam, double h, int margin,
                         std::size_t* compared) {
  GDALDatasetH ds = GDALOpen(ortho.c_str(), GA_ReadOnly);
  EXPECT_NE(ds, nullptr);
  if (!ds) return 1e9;
  const int w = GDALGetRasterXSize(ds), hh = GDALGetRasterYSize(ds);
  double gt[6];
  GDALGetGeoTransform(ds, gt);
  std::vector<double> a(static_cast<std::size_t>(w) * hh), b(a.size());
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, w, hh, a.data(), w, hh,
                         GDT_Float64, 0, 0),
            CE_None);
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 2), GF_Read, 0, 0, w, hh, b.data(), w, hh,
                         GDT_Float64, 0, 0),
            CE_None);
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(GDALGetRasterBand(ds, 1), &has_nodata);
  GDALClose(ds);
  std::vector<GroundPoint> geo;
  std::vector<std::size_t> index;
  for (int r = 0; r < hh; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * w + c;
      if ((has_nodata && a[k] == nodata) || a[k] == 0.0) continue;
      if (a[k] < margin || b[k] < margin || a[k] > cam.width() - margin ||
          b[k] > cam.height() - margin)
        continue;
      geo.push_back({gt[0] + (c + 0.5) * gt[1], gt[3] + (r + 0.5) * gt[5], h});
      index.push_back(k);
    }
  const std::vector<CartesianPoint> xyz = from_wgs84_geographic(cam.crs(), geo);
  double worst = 0.0;
  std::size_t off = 0;
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const ImagePoint p = cam.ground_to_image(xyz[i]);
    const double d = std::hypot(p.col - a[index[i]], p.row - b[index[i]]);
    if (d > 0.02 && off++ < 5)
      std::printf("  off by %.3f px at ortho pixel %zu, %zu (source %.2f, %.2f)\n", d,
                  index[i] % static_cast<std::size_t>(w), index[i] / static_cast<std::size_t>(w),
                  a[index[i]], b[index[i]]);
    worst = std::max(worst, d);
  }
  if (off) std::printf("  %zu pixels off by more than 0.02 px\n", off);
  *compared = xyz.size();
  return worst;
}

// Pixels (any band) whose values differ between two rasters of one size.
std::size_t different_values(const std::string& a, const std::string& b) {
  GDALDatasetH da = GDALOpen(a.c_str(), GA_ReadOnly), db = GDALOpen(b.c_str(), GA_ReadOnly);
  EXPECT_TRUE(da && db);
  if (!da || !db) return ~std::size_t{0};
  const int w = GDALGetRasterXSize(da), h = GDALGetRasterYSize(da), n = GDALGetRasterCount(da);
  EXPECT_EQ(w, GDALGetRasterXSize(db));
  EXPECT_EQ(h, GDALGetRasterYSize(db));
  EXPECT_EQ(n, GDALGetRasterCount(db));
  std::size_t differ = 0;
  std::vector<double> va(static_cast<std::size_t>(w) * h), vb(va.size());
  for (int band = 1; band <= n && w == GDALGetRasterXSize(db) && h == GDALGetRasterYSize(db);
       ++band) {
    EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(da, band), GF_Read, 0, 0, w, h, va.data(), w, h,
                           GDT_Float64, 0, 0),
              CE_None);
    EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(db, band), GF_Read, 0, 0, w, h, vb.data(), w, h,
                           GDT_Float64, 0, 0),
              CE_None);
    for (std::size_t k = 0; k < va.size(); ++k) differ += va[k] != vb[k] ? 1 : 0;
  }
  GDALClose(da);
  GDALClose(db);
  return differ;
}

TEST(ImageCorrectionFit, OpenSfmOrthoEqualsTheRigorousOrtho) {
  GDALAllRegister();
  const auto cams = read_sensor_models(kOdm);
  const HeightRange range = odm_heights(cams);
  const SensorModel& cam = *cams[0].model;
  test::TempDir dir;
  SensorFitOptions o;
  o.model_path = kOdm;
  o.height_range = range;
  o.outputs = {dir.file("{name}.json")};
  run_sensor_fit(o);
  const std::string image = dir.file("coords.tif");
  write_coordinate_image(image, cam.width(), cam.height());
  const double h = 0.5 * (range.min + range.max);
  for (const std::string& model : {dir.file(cams[0].name + ".json")}) {
    OrthoOptions oo;
    oo.image_path = image;
    oo.model_path = model;
    oo.output_path = dir.file("ortho.tif");
    oo.heights.constant = h;
    oo.resampling = "bilinear";
    oo.max_error = 0.0;  // the exact transformer: this compares the models
    orthorectify(oo);
    std::size_t n = 0;
    const double worst = ortho_vs_rigorous(oo.output_path, cam, h, 2, &n);
    std::printf("ODM %s ortho (corrected RFM) vs the rigorous camera at %zu pixels: max %.2e px\n",
                cams[0].name.c_str(), n, worst);
    EXPECT_GT(n, 100000u);
    EXPECT_LT(worst, 0.01);
    // The plain RFM's ortho is pixels off.
    RfmModel plain = without_image_correction(read_model(model));
    plain.source_path.clear();
    write_model(plain, dir.file("plain.json"), false);
    oo.model_path = dir.file("plain.json");
    oo.output_path = dir.file("ortho_plain.tif");
    orthorectify(oo);
    const double plain_worst = ortho_vs_rigorous(oo.output_path, cam, h, 2, &n);
    std::printf("  the same without the distortion: max %.1f px\n", plain_worst);
    EXPECT_GT(plain_worst, 10.0);
  }
}

std::vector<double> heights_of(const RfmModel& rpc) {
  const double o = rpc.norm.height_off, s = rpc.norm.height_scale;
  return {o - s, o - 0.37 * s, o + 0.21 * s, o + s};
}

TEST(ImageCorrectionFit, Wv1GridFollowsTheAttitudeWobble) {
  const auto models = read_sensor_models(kWv1);
  const SensorModel& sensor = *models.at(0).model;
  const RfmModel vendor = read_model(kWv1);
  const double ho = vendor.norm.height_off, hs = vendor.norm.height_scale;
  test::TempDir dir;
  SensorFitOptions o;
  o.model_path = kWv1;
  o.height_range = HeightRange{ho - hs, ho + hs};
  o.outputs = {dir.file("wv1.json"), dir.file("wv1.RPB")};
  const SensorFitResult result = run_sensor_fit(o);
  const SensorFitImage& image = result.images.at(0);
  std::printf("%s", format_image_correction_text(image.correction).c_str());
  ASSERT_EQ(image.correction.applied, ImageCorrectionMode::Grid) << image.correction.note;
  const RfmModel corrected = read_model(dir.file("wv1.json"));
  const RfmModel plain = read_model(dir.file("wv1.RPB"));
  const auto heights = heights_of(vendor);
  const CheckResult c = check_against_rigorous(sensor, corrected, 41, heights);
  const CheckResult p = check_against_rigorous(sensor, plain, 41, heights);
  std::printf(
      "WV1 at %zu independent check points: corrected max %.4f px rms %.4f px (inverse max %.4f "
      "px); plain max %.4f px rms %.4f px\n",
      c.count, c.max_px, c.rms_px, c.inverse_max_px, p.max_px, p.rms_px);
  EXPECT_LT(c.max_px, 0.01);
  EXPECT_LT(c.inverse_max_px, 0.01);
  EXPECT_GT(p.max_px, 0.1);
}

TEST(ImageCorrectionFit, PleiadesAndSpotNoWorseThanPlain) {
  test::TempDir dir;
  const std::string spot5 = dir.file("METADATA.DIM");
  ASSERT_EQ(test::run_command("gunzip -c '" +
                              test::shared_data("rigorous/cosicorr_noncommercial/SPOT5.DIM.gz") +
                              "' > '" + spot5 + "'"),
            0);
  struct Case {
    std::string name, path;
    HeightRange range;
  };
  const Case cases[] = {
      {"PHR",
       test::shared_data("rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML"),
       {-30.0, 1202.5}},
      {"SPOT5", spot5, {500.0, 3500.0}},
      {"SPOT6", test::shared_data("rigorous/cosicorr_noncommercial/SPOT6.XML"), {0.0, 2000.0}}};
  for (const Case& k : cases) {
    const auto models = read_sensor_models(k.path);
    SensorFitOptions o;
    o.model_path = k.path;
    o.height_range = k.range;
    o.outputs = {dir.file(k.name + ".json"), dir.file(k.name + ".RPB")};
    const SensorFitResult result = run_sensor_fit(o);
    const ImageCorrectionResult& ic = result.images.at(0).correction;
    const RfmModel corrected = read_model(dir.file(k.name + ".json"));
    const RfmModel plain = read_model(dir.file(k.name + ".RPB"));
    const double mid = 0.5 * (k.range.min + k.range.max);
    const std::vector<double> heights{k.range.min, mid, k.range.max};
    const CheckResult c = check_against_rigorous(*models.at(0).model, corrected, 21, heights);
    const CheckResult p = check_against_rigorous(*models.at(0).model, plain, 21, heights);
    std::printf("%s: %s; at %zu independent check points: with it max %.4f px, plain max %.4f px\n",
                k.name.c_str(), ic.applied == ImageCorrectionMode::Grid ? "grid" : ic.note.c_str(),
                c.count, c.max_px, p.max_px);
    EXPECT_LE(c.max_px, p.max_px * 1.02 + 1e-6) << k.name;
  }
}

TEST(ImageCorrectionCli, FitOrthoVrtAndInfo) {
  test::TempDir dir;
  const auto cams = read_sensor_models(kOdm);
  const HeightRange range = odm_heights(cams);
  char heights[128];
  std::snprintf(heights, sizeof heights, "%.3f %.3f", range.min, range.max);
  std::string out;
  ASSERT_EQ(test::run_command(test::kCli + " fit -q --model '" + kOdm + "' --height-range " +
                                  heights + " -o '" + dir.file("{name}.json") + "'",
                              &out),
            0)
      << out;
  const std::string model = dir.file(cams[0].name + ".json");
  const std::string info = test::stdout_of(test::kCli + " info '" + model + "'");
  EXPECT_NE(info.find("Lens distortion (Brown-Conrady"), std::string::npos) << info;
  // rfm eval through the correction equals the library's transformer.
  const RfmTransformer t(read_model(model), {});
  double col = 0, row = 0;
  const GroundPoint g = [&] {
    const CartesianPoint p = cams[0].model->image_to_ground({30.0, 40.0}, range.min);
    return to_wgs84_geographic(cams[0].model->crs(), {p})[0];
  }();
  ASSERT_TRUE(t.ground_to_image_at(g.lon, g.lat, g.height, col, row));
  EXPECT_NEAR(col, 30.0, 0.01);
  EXPECT_NEAR(row, 40.0, 0.01);
  char point[160];
  std::snprintf(point, sizeof point, "%.12f %.12f %.6f", g.lon, g.lat, g.height);
  const std::string eval = test::stdout_of("echo '" + std::string(point) + "' | " + test::kCli +
                                           " eval '" + model + "'");
  double ec = 0, er = 0;
  ASSERT_EQ(std::sscanf(eval.c_str(), "%lf %lf", &ec, &er), 2) << eval;
  EXPECT_NEAR(ec, col, 1e-6);
  EXPECT_NEAR(er, row, 1e-6);

  // A warped VRT through the plugin: gdalinfo, gdal_translate and gdalwarp
  // open it, and its pixels equal the GeoTIFF ortho's.
  const std::string image = dir.file("coords.tif");
  write_coordinate_image(image, cams[0].model->width(), cams[0].model->height());
  char h[64];
  std::snprintf(h, sizeof h, "%.3f", 0.5 * (range.min + range.max));
  const std::string ortho = test::kCli + " ortho '" + image + "' --model '" + model +
                            "' --height " + h + " -r bilinear -q ";
  ASSERT_EQ(test::run_command(ortho + "'" + dir.file("o.tif") + "'", &out), 0) << out;
  // The defaults: the VRT's blocks sample with the whole output's kernel
  // scale (warp_kernel_scale.hpp), as the GeoTIFF's one chunk.
  ASSERT_EQ(test::run_command(ortho + "-of VRT '" + dir.file("o.vrt") + "'", &out), 0) << out;
  const std::string env = "GDAL_DRIVER_PATH='" + std::string(RFM_PLUGIN_DIR) + "' ";
  ASSERT_EQ(test::run_command(env + "gdalinfo -checksum '" + dir.file("o.vrt") + "'", &out), 0)
      << out;
  EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
  ASSERT_EQ(
      test::run_command(
          env + "gdal_translate -q '" + dir.file("o.vrt") + "' '" + dir.file("t.tif") + "'", &out),
      0)
      << out;
  ASSERT_EQ(test::run_command(env + "gdalwarp -q -overwrite '" + dir.file("o.vrt") + "' '" +
                                  dir.file("w.tif") + "'",
                              &out),
            0)
      << out;
  // The translated VRT is the GeoTIFF ortho, value for value.
  EXPECT_EQ(different_values(dir.file("o.tif"), dir.file("t.tif")), 0u);
  // The translated VRT and the GeoTIFF ortho: the same source positions.
  std::size_t n1 = 0, n2 = 0;
  const double h_m = std::atof(h);
  const double a = ortho_vs_rigorous(dir.file("o.tif"), *cams[0].model, h_m, 2, &n1);
  const double b = ortho_vs_rigorous(dir.file("t.tif"), *cams[0].model, h_m, 2, &n2);
  std::printf("ODM ortho GeoTIFF vs rigorous max %.2e px (%zu px), VRT %.2e px (%zu px)\n", a, n1,
              b, n2);
  EXPECT_GT(n2, 100000u);
  EXPECT_LT(a, 0.02);  // with the default approximation (0.01 px)
  EXPECT_LT(b, 0.02);
}

// A one-band Byte image with a texture of values 1..247 (0 is left for the
// ortho's area outside the image).
void write_texture_image(const std::string& path, int w, int h) {
  GDALDriverH gtiff = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(gtiff, path.c_str(), w, h, 1, GDT_Byte, nullptr);
  ASSERT_NE(ds, nullptr);
  std::vector<unsigned char> v(static_cast<std::size_t>(w) * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      v[static_cast<std::size_t>(r) * w + c] =
          static_cast<unsigned char>(124.0 + 123.0 * std::sin(c / 17.0) * std::cos(r / 11.0));
  ASSERT_EQ(
      GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Byte, 0, 0),
      CE_None);
  GDALClose(ds);
}

// The first ODM camera fitted with its lens carried over, a texture image of
// its size and the middle of its height range (as --height text), in `dir`.
struct OdmOrthoCase {
  std::string model, image, height;
};
OdmOrthoCase fit_first_odm_camera(const test::TempDir& dir) {
  const auto cams = read_sensor_models(kOdm);
  const HeightRange range = odm_heights(cams);
  SensorFitOptions o;
  o.model_path = kOdm;
  o.height_range = range;
  o.outputs = {dir.file("{name}.json")};
  run_sensor_fit(o);
  OdmOrthoCase c;
  c.model = dir.file(cams[0].name + ".json");
  c.image = dir.file("texture.tif");
  write_texture_image(c.image, cams[0].model->width(), cams[0].model->height());
  char h[64];
  std::snprintf(h, sizeof h, "%.3f", 0.5 * (range.min + range.max));
  c.height = h;
  return c;
}

// QGIS (headless) renders the warped VRT of a lens-corrected model through
// the plugin: with the gray renderer and no contrast stretch each rendered
// pixel's gray level is the value QGIS read, compared with gdal_translate of
// the same VRT (GDAL's own read of it) at every pixel of the image.
TEST(ImageCorrectionCli, QgisRendersTheCorrectedVrt) {
  if (test::run_command("QT_QPA_PLATFORM=offscreen /usr/bin/python3 -c 'import qgis.core'") != 0)
    GTEST_SKIP() << "python3-qgis is not installed (apt-get install python3-qgis); not rendering";
  GDALAllRegister();
  test::TempDir dir;
  const OdmOrthoCase c = fit_first_odm_camera(dir);
  const std::string &model = c.model, &image = c.image, &h = c.height;
  ASSERT_TRUE(read_model(model).distortion.has_value());
  std::string out;
  ASSERT_EQ(
      test::run_command(test::kCli + " ortho '" + image + "' --model '" + model + "' --height " +
                            h + " -r bilinear -q -of VRT '" + dir.file("o.vrt") + "'",
                        &out),
      0)
      << out;
  const std::string env = "GDAL_DRIVER_PATH='" + std::string(RFM_PLUGIN_DIR) + "' ";
  ASSERT_EQ(
      test::run_command(
          env + "gdal_translate -q '" + dir.file("o.vrt") + "' '" + dir.file("t.tif") + "'", &out),
      0)
      << out;
  ASSERT_EQ(test::run_command(env + "QT_QPA_PLATFORM=offscreen /usr/bin/python3 '" +
                                  std::string(RFM_SOURCE_DIR) + "/tests/qgis_render.py' --gray '" +
                                  dir.file("o.vrt") + "' '" + dir.file("o.png") + "' '" +
                                  dir.file("t.tif") + "'",
                              &out),
            0)
      << out;
  std::printf("%s", out.c_str());
  EXPECT_NE(out.find("rendered gray levels equal"), std::string::npos) << out;
}

// Coarser than the image (the warper widens the kernel): the warped VRT's
// blocks used to measure their own scale, which the lens changes from block
// to block (24% of the pixels of this ortho differed from the GeoTIFF's, by
// up to 3 DN); with the whole output's scale they equal the GeoTIFF, and the
// kernel is still widened (XSCALE < 1 in the VRT).
TEST(ImageCorrectionCli, CoarseVrtEqualsTheGeoTiff) {
  GDALAllRegister();
  test::TempDir dir;
  const OdmOrthoCase c = fit_first_odm_camera(dir);
  const std::string &model = c.model, &image = c.image, &h = c.height;
  const std::string env = "GDAL_DRIVER_PATH='" + std::string(RFM_PLUGIN_DIR) + "' ";
  std::string out;
  for (const char* r : {"bilinear", "cubic"}) {
    const std::string ortho = test::kCli + " ortho '" + image + "' --model '" + model +
                              "' --height " + h + " -tr 0.0000063 0.0000063 -r " + r +
                              " -q --overwrite ";
    ASSERT_EQ(test::run_command(ortho + "'" + dir.file("o.tif") + "'", &out), 0) << out;
    ASSERT_EQ(test::run_command(ortho + "-of VRT '" + dir.file("o.vrt") + "'", &out), 0) << out;
    ASSERT_EQ(test::run_command(
                  env + "gdal_translate -q '" + dir.file("o.vrt") + "' '" + dir.file("t.tif") + "'",
                  &out),
              0)
        << out;
    EXPECT_EQ(different_values(dir.file("o.tif"), dir.file("t.tif")), 0u) << r;
    const std::string vrt = test::read_all(dir.file("o.vrt"));
    const std::size_t at = vrt.find("name=\"XSCALE\">");
    ASSERT_NE(at, std::string::npos) << vrt;
    const double xscale = std::atof(vrt.c_str() + at + 14);
    EXPECT_GT(xscale, 0.3) << r;
    EXPECT_LT(xscale, 0.8) << r;
  }
}

}  // namespace
}  // namespace rfm
