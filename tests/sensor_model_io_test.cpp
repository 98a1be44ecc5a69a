// read_sensor_model: format detection by content, named formats, and
// truncated or inconsistent metadata reported with the file and element.
#include "rfm/sensors/readers/sensor_model_io.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <string>

#include "rfm/sensors/orbital_pushbroom.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "support/error_message.hpp"
#include "support/test_data.hpp"

namespace rfm {
namespace {

using test::message_of;

std::string write(const test::TempDir& dir, const std::string& name, const std::string& text) {
  std::FILE* f = std::fopen(dir.file(name).c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
  return dir.file(name);
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const std::size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

const std::string kWv1 = test::shared_data("rigorous/rpcm_worldview/rpc_WV1.xml");

TEST(ReadSensorModel, DetectsEachFormat) {
  EXPECT_STREQ(read_sensor_model(kWv1)->type(), "orbital_pushbroom");
  EXPECT_STREQ(
      read_sensor_model(
          test::shared_data("rigorous/shareloc_pleiades/GRID_P1BP--2018122638935449CP.tif"))
          ->type(),
      "location_grid");
  EXPECT_STREQ(
      read_sensor_model(std::string(RFM_SOURCE_DIR) + "/samples/aerial_frame.json")->type(),
      "frame");
  EXPECT_STREQ(
      read_sensor_model(
          test::shared_data("rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML"))
          ->type(),
      "orbital_pushbroom");
  EXPECT_EQ(
      read_sensor_model(test::shared_data("rigorous/cosicorr_noncommercial/SPOT6.XML"))->width(),
      25669);
  EXPECT_STREQ(read_sensor_model(kWv1, SensorModelFormat::DigitalGlobeXml)->type(),
               "orbital_pushbroom");
  EXPECT_NE(message_of([] {
              read_sensor_model(test::shared_data("rigorous/orthority_frame/reconstruction.json"));
            }).find("has 4 shots"),
            std::string::npos);
  EXPECT_EQ(sensor_model_format_from_string("dg-xml"), SensorModelFormat::DigitalGlobeXml);
  EXPECT_NE(message_of([] {
              sensor_model_format_from_string("spot");
            }).find("unknown format 'spot'; expected auto, json, dg-xml, phr-dimap"),
            std::string::npos);
}

TEST(ReadSensorModel, BatchReadsEveryShot) {
  const auto all =
      read_sensor_models(test::shared_data("rigorous/orthority_frame/reconstruction.json"));
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].name, "100_0005_0018");
  EXPECT_STREQ(all[0].model->type(), "frame");
  const auto one = read_sensor_models(kWv1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "rpc_WV1.xml");
  EXPECT_EQ(one[0].model->height(), 26828);
}

TEST(ReadSensorModel, TruncatedOrInconsistentDgMetadata) {
  test::TempDir dir;
  const std::string xml = read_text_file(kWv1);
  // A missing ephemeris block.
  const std::size_t a = xml.find("<EPH>"), b = xml.find("</EPH>") + 6;
  const std::string no_eph = write(dir, "no_eph.xml", xml.substr(0, a) + xml.substr(b));
  EXPECT_NE(message_of([&] { read_sensor_model(no_eph); }).find("no_eph.xml, element EPH: missing"),
            std::string::npos)
      << message_of([&] { read_sensor_model(no_eph); });
  // Ephemeris points out of order.
  const std::string swapped = write(
      dir, "order.xml",
      replace_once(xml, "<EPHEMLIST>2.000000000000000e+00", "<EPHEMLIST>0.500000000000000e+00"));
  EXPECT_NE(message_of([&] {
              read_sensor_model(swapped);
            }).find("order.xml, element EPH.EPHEMLISTList.EPHEMLIST[2]: times out of order"),
            std::string::npos)
      << message_of([&] { read_sensor_model(swapped); });
  // A truncated list (NUMPOINTS disagrees).
  const std::size_t last = xml.rfind("<EPHEMLIST>");
  const std::size_t last_end = xml.find("</EPHEMLIST>", last) + 12;
  const std::string truncated = write(dir, "trunc.xml", xml.substr(0, last) + xml.substr(last_end));
  EXPECT_NE(message_of([&] { read_sensor_model(truncated); })
                .find("trunc.xml, element EPH.EPHEMLISTList: NUMPOINTS says 1036 points, the list "
                      "has 1035"),
            std::string::npos)
      << message_of([&] { read_sensor_model(truncated); });
  // Image lines outside the ephemeris span: the first line 30 s later.
  const std::string late = write(dir, "late.xml",
                                 replace_once(xml, "<TLCTIME>2017-05-25T13:37:39.990312Z",
                                              "<TLCTIME>2017-05-25T13:38:09.990312Z"));
  EXPECT_NE(message_of([&] {
              read_sensor_model(late);
            }).find("late.xml, element EPH.EPHEMLISTList: image rows 0.5 .. 26827.5 (row centres"),
            std::string::npos)
      << message_of([&] { read_sensor_model(late); });
  EXPECT_NE(message_of([&] { read_sensor_model(late); }).find("outside the ephemeris span"),
            std::string::npos);
  // A bad number names the element.
  const std::string bad_pd =
      write(dir, "pd.xml", replace_once(xml, "<PD>7.949165000000000e+03", "<PD>abc"));
  EXPECT_NE(message_of([&] { read_sensor_model(bad_pd); })
                .find("pd.xml, element GEO.PRINCIPAL_DISTANCE.PD: expected a finite number, "
                      "found 'abc'"),
            std::string::npos)
      << message_of([&] { read_sensor_model(bad_pd); });
  // An XML that is not a DG product.
  const std::string other = write(dir, "other.xml", "<?xml version=\"1.0\"?><Dimap_Document/>");
  EXPECT_NE(message_of([&] {
              read_sensor_model(other);
            }).find("other.xml: XML with root <Dimap_Document> is not a supported rigorous model"),
            std::string::npos);
}

TEST(ReadSensorModel, BadPleiadesAndSpotMetadataNameTheElement) {
  test::TempDir dir;
  // PHR DIMAP v1 without its ephemeris.
  const std::string phr = read_text_file(
      test::shared_data("rigorous/shareloc_pleiades/PHRDIMAP_P1BP--2018122638935449CP.XML"));
  const std::size_t a = phr.find("<Sensor_Ephemeris>");
  const std::size_t b = phr.find("</Sensor_Ephemeris>") + 19;
  ASSERT_NE(a, std::string::npos);
  const std::string no_eph = write(dir, "phr.XML", phr.substr(0, a) + phr.substr(b));
  EXPECT_NE(message_of([&] { read_sensor_model(no_eph); })
                .find("phr.XML, element Geometric_Data.Sensor_Model_Characteristics.Sensor_"
                      "Ephemeris.Point_List: missing"),
            std::string::npos)
      << message_of([&] { read_sensor_model(no_eph); });
  // SPOT 6 with two quaternions swapped in time.
  const std::string spot6 =
      read_text_file(test::shared_data("rigorous/cosicorr_noncommercial/SPOT6.XML"));
  const std::string swapped =
      write(dir, "s6.XML",
            replace_once(spot6, "<TIME>2018-09-15T18:19:32.528005Z</TIME>\n          </Quaternion>",
                         "<TIME>2018-09-15T18:19:26.000000Z</TIME>\n          </Quaternion>"));
  EXPECT_NE(message_of([&] { read_sensor_model(swapped); })
                .find("s6.XML, element Geometric_Data.Refined_Model.Attitudes.Quaternion_List: "
                      "attitude times out of order"),
            std::string::npos)
      << message_of([&] { read_sensor_model(swapped); });
  // A CNES grid whose altitude metadata is missing is refused by name.
  EXPECT_NE(message_of([&] {
              read_sensor_model(
                  test::shared_data("rigorous/shareloc_pleiades/MNT_P1BP--2018122638935449CP.tif"));
            }).find("MNT_P1BP--2018122638935449CP.tif"),
            std::string::npos);
}

TEST(ReadSensorModel, ImageRowOutsideTheEphemerisIsAnError) {
  const auto model = read_sensor_model(kWv1);
  const auto& op = dynamic_cast<const OrbitalPushbroom&>(*model);
  EXPECT_NE(message_of([&] {
              model->image_to_ground({100.0, op.max_row() + 10.0}, 0.0);
            }).find("rpc_WV1.xml, element EPH.EPHEMLISTList: image row"),
            std::string::npos);
}

}  // namespace
}  // namespace rfm
