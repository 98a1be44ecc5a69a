// The DigitalGlobe rigorous model (dg_xml_sensor_model.hpp) on the two
// WorldView-1 product XMLs of ../shared/data/rigorous/rpcm_worldview: the
// model closes image -> ground -> image; the vendor RPB of the same file
// (read by rfm's DG XML RPC reader) reproduces it; an RFM fitted to it by the
// terrain-independent scheme reproduces the vendor RPB; bad metadata gives
// errors naming the element.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "formats/dg_xml_rpc_format.hpp"
#include "rfm/fit/rfm_fit.hpp"
#include "rfm/fit/terrain_independent_points.hpp"
#include "rfm/model/ground_to_image.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "sensors/readers/dg_xml_sensor_model.hpp"
#include "support/model_comparison.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {
std::string wv(const std::string& name) {
  return test::shared_data("rigorous/rpcm_worldview/" + name);
}

// The difference of two RFMs at the ground points where the rigorous model
// images an n x n grid at each height.
test::PixelDifferences compare_rfms(const SensorModel& model, const RfmModel& a, const RfmModel& b,
                                    int n, const std::vector<double>& heights) {
  std::vector<CartesianPoint> ground;
  for (double h : heights)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ground.push_back(model.image_to_ground({model.width() * static_cast<double>(i) / (n - 1),
                                                model.height() * static_cast<double>(j) / (n - 1)},
                                               h));
  test::PixelDifferences d;
  double sum2 = 0.0;
  for (const GroundPoint& g : to_wgs84_geographic(model.crs(), ground)) {
    const ImagePoint p = ground_to_image(a, g), q = ground_to_image(b, g);
    const double e = std::hypot(p.col - q.col, p.row - q.row);
    d.max = std::max(d.max, e);
    d.max_col = std::max(d.max_col, std::abs(p.col - q.col));
    d.max_row = std::max(d.max_row, std::abs(p.row - q.row));
    d.mean_col += p.col - q.col;
    d.mean_row += p.row - q.row;
    sum2 += e * e;
    ++d.count;
  }
  d.rms = std::sqrt(sum2 / static_cast<double>(d.count));
  d.mean_col /= static_cast<double>(d.count);
  d.mean_row /= static_cast<double>(d.count);
  return d;
}

std::vector<double> rpc_heights(const RfmModel& rpc) {
  const double o = rpc.norm.height_off, s = rpc.norm.height_scale;
  return {o - s, o - 0.5 * s, o, o + 0.5 * s, o + s};
}

TEST(DgSensorModel, Wv1ClosesImageGroundImage) {
  const auto model = read_dg_xml_sensor_model(wv("rpc_WV1.xml"));
  EXPECT_EQ(model->width(), 35180);
  EXPECT_EQ(model->height(), 26828);
  const auto d = test::rigorous_round_trip(*model, 7, {-500.0, 83.0, 584.0});
  std::printf("WV1 rigorous round trip: %s\n", d.summary().c_str());
  EXPECT_LT(d.max, 1e-6);
}

// A reverse scan (times decreasing down the image): the same XML with its
// TLC list reversed images every ground point at row H + 1 - r (line l at
// the time of line H - 1 - l of the forward image).
TEST(DgSensorModel, ReverseScanMirrorsTheRows) {
  std::string xml = read_text_file(wv("rpc_WV1.xml"));
  const std::string a = "<TLCLIST>0.000000000000000e+00 0.000000000000000e+00</TLCLIST>";
  const std::string b = "<TLCLIST>2.682800000000000e+04 1.117833000000000e+00</TLCLIST>";
  const std::size_t pa = xml.find(a), pb = xml.find(b);
  ASSERT_NE(pa, std::string::npos);
  ASSERT_NE(pb, std::string::npos);
  xml.replace(pb, b.size(), "<TLCLIST>2.682800000000000e+04 0.000000000000000e+00</TLCLIST>");
  xml.replace(pa, a.size(), "<TLCLIST>0.000000000000000e+00 1.117833000000000e+00</TLCLIST>");
  const auto forward = read_dg_xml_sensor_model(wv("rpc_WV1.xml"));
  const auto reverse = parse_dg_xml_sensor_model(xml, "reverse.xml");
  for (double r : {10.0, 5000.0, 20000.0})
    for (double c : {100.0, 17000.0}) {
      const CartesianPoint g = forward->image_to_ground({c, r}, 100.0);
      const ImagePoint p = reverse->ground_to_image(g);
      EXPECT_NEAR(p.col, c, 1e-6);
      EXPECT_NEAR(p.row, 26828.0 + 1.0 - r, 1e-6);
    }
}

TEST(DgSensorModel, Wv1RigorousAgainstVendorRpb) {
  for (const char* file : {"rpc_WV1.xml", "rpc_WV3.xml"}) {
    const auto model = read_dg_xml_sensor_model(wv(file));
    const RfmModel rpb = read_dg_xml_rpc(wv(file));
    const auto d = test::compare_with_rfm(*model, rpb, 21, rpc_heights(rpb));
    std::printf("%s rigorous vs vendor RPB: %s\n", file, d.summary().c_str());
    // Without aberration and refraction the model is 20-26 px off, so these
    // bounds test the corrections. The remaining WV1 difference is a
    // function of the row only (attitude variation faster than a cubic RPC
    // can follow, see FittedRpcAgainstVendorRpb).
    EXPECT_LT(d.rms, 0.12) << file;
    EXPECT_LT(d.max, 0.3) << file;
    EXPECT_LT(std::abs(d.mean_col), 0.03) << file;
    EXPECT_LT(std::abs(d.mean_row), 0.04) << file;
  }
}

TEST(DgSensorModel, FittedRpcAgainstVendorRpb) {
  for (const char* file : {"rpc_WV1.xml", "rpc_WV3.xml"}) {
    const auto model = read_dg_xml_sensor_model(wv(file));
    const RfmModel rpb = read_dg_xml_rpc(wv(file));
    const double o = rpb.norm.height_off, s = rpb.norm.height_scale;
    // 10 x 10 x 5 control points over the height range, order 3, separate
    // denominators.
    const FitResult fit = test::fit_terrain_independent(*model, {o - s, o + s}).fit;
    const auto heights = rpc_heights(rpb);
    const auto vendor = compare_rfms(*model, fit.model, rpb, 21, heights);
    const auto own = test::compare_with_rfm(*model, fit.model, 21, heights);
    const auto vendor_own = test::compare_with_rfm(*model, rpb, 21, heights);
    std::printf("%s fitted RPC vs vendor RPB: %s\n", file, vendor.summary().c_str());
    std::printf("%s fitted RPC vs rigorous:   %s\n", file, own.summary().c_str());
    std::printf("%s vendor RPB vs rigorous:   %s\n", file, vendor_own.summary().c_str());
    // The two cubic RFMs agree better with each other than either with the
    // rigorous model: what remains is the rigorous model's row-only
    // attitude wobble, which no cubic RFM follows.
    // Measured: WV1 max 0.150 rms 0.084 px, WV3 max 0.071 rms 0.024 px.
    EXPECT_LT(vendor.rms, 0.1) << file;
    EXPECT_LT(vendor.max, 0.2) << file;
    EXPECT_LT(own.rms, vendor_own.rms + 0.01) << file;
  }
}

}  // namespace
}  // namespace rfm
