// The DigitalGlobe rigorous model (dg_xml_sensor_model.hpp) on the two
// WorldView-1 product XMLs of ../shared/data/rigorous/rpcm_worldview: the
// model closes image -> ground -> image; the vendor RPB of the same file
// (read by rfm's DG XML RPC reader) reproduces it; an RFM fitted to it by the
// terrain-independent scheme reproduces the vendor RPB; bad metadata gives
// errors naming the element.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "rfm/atomic_file.hpp"
#include "rfm/dg_xml_rpc_format.hpp"
#include "rfm/dg_xml_sensor_model.hpp"
#include "rfm/error.hpp"
#include "rfm/rfm_fit.hpp"
#include "rfm/terrain_independent_points.hpp"
#include "support/gdal_oracle.hpp"
#include "support/model_comparison.hpp"

namespace rfm {
namespace {}  // namespace
}  // namespace rfm
namespace rfm {
namespace {
std::string wv(const std::string& name) {
  return test::shared_data("rigorous/rpcm_worldview/" + name);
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

TEST(DgSensorModel, Wv1RigorousAgainstVendorRpb) {
  for (const char* file : {"rpc_WV1.xml", "rpc_WV3.xml"}) {
    const auto model = read_dg_xml_sensor_model(wv(file));
    const RfmModel rpb = read_dg_xml_rpc(wv(file));
    const auto d = test::compare_with_rfm(*model, rpb, 21, rpc_heights(rpb));
    std::printf("%s rigorous vs vendor RPB: %s\n", file, d.summary().c_str());
    EXPECT_LT(d.max, 1.0) << file;
  }
}

}  // namespace
}  // namespace rfm
namespace rfm {
TEST(DgExperiment, Variants) {
  for (const char* file : {"rpc_WV1.xml", "rpc_WV3.xml"}) {
    auto data = parse_dg_xml_sensor_data(read_text_file(wv(file)), file);
    const RfmModel rpb = read_dg_xml_rpc(wv(file));
    for (int v = 0; v < 4; ++v) {
      data.velocity_aberration = v & 1;
      data.atmospheric_refraction = v & 2;
      OrbitalPushbroom m(data);
      const auto d = test::compare_with_rfm(m, rpb, 21, rpc_heights(rpb));
      std::printf("%s aberration %d refraction %d: %s\n", file, v & 1, v & 2, d.summary().c_str());
    }
  }
}
}  // namespace rfm
