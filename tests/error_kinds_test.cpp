// rfm::Error as callers use it: the kind of each bad input (not a model,
// invalid content, I/O, usage, unsupported, numerical) and its structured
// location (file, line, key or element), read without parsing the message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "rfm/formats/model_io.hpp"
#include "rfm/gcps/gcp_io.hpp"
#include "rfm/model/image_to_ground.hpp"
#include "rfm/sensors/readers/sensor_model_io.hpp"
#include "rfm/sensors/sensor_model.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "support/gdal_oracle.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace rfm {
namespace {

using namespace test;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}

// The rfm::Error `f` throws; a failed expectation when it throws none.
Error error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no rfm::Error thrown";
  return Error(ErrorKind::Usage, {}, "(none)");
}

Error read_error(const std::string& path) {
  return error_of([&] { read_model(path); });
}

// ---- read_model: not a model ---------------------------------------------

TEST(ErrorKinds, DigitalGlobeImdIsNotAModel) {
  // The .IMD has "BEGIN_GROUP = IMAGE_1", which is not the RPB's IMAGE group.
  const std::string imd = shared_data("rpc/gdal_autotest/md_dg.IMD");
  const Error e = read_error(imd);
  EXPECT_EQ(e.kind(), ErrorKind::NotAModel) << e.what();
  EXPECT_EQ(e.location().file, imd);
  EXPECT_EQ(e.location().line, 0);
  EXPECT_TRUE(e.location().key.empty()) << e.what();
}

TEST(ErrorKinds, PvlAndRandomTextAreNotModels) {
  const std::string pvl = shared_data("rpc/gdal_autotest/md_ov.pvl");
  EXPECT_EQ(read_error(pvl).kind(), ErrorKind::NotAModel) << read_error(pvl).what();
  TempDir dir;
  write_all(dir.file("notes.txt"), "nothing to see here\n");
  const Error e = read_error(dir.file("notes.txt"));
  EXPECT_EQ(e.kind(), ErrorKind::NotAModel) << e.what();
  EXPECT_EQ(e.location().file, dir.file("notes.txt"));
  // what() is the location and the message.
  EXPECT_EQ(std::string(e.what()), dir.file("notes.txt") + ": " + e.message());
}

TEST(ErrorKinds, ImageWithoutRpcAndDimWithoutRfmAreNotModels) {
  TempDir dir;
  test::write_blank_geotiff(dir.file("blank.tif"), 8, 8);
  const Error e = read_error(dir.file("blank.tif"));
  EXPECT_EQ(e.kind(), ErrorKind::NotAModel) << e.what();
  EXPECT_EQ(e.location().file, dir.file("blank.tif"));
  // A DIMAP DIM_*.XML: a DIMAP document, but without the RPC.
  const Error dim = read_error(shared_data("rpc/gdal_autotest/DIM_md_ple.XML"));
  EXPECT_EQ(dim.kind(), ErrorKind::NotAModel) << dim.what();
  // A JSON document that is not an rfm-model one (rpcm's own format).
  const Error rpcm = read_error(shared_data("rpc/rpcm/JAX_068_001_RGB.json"));
  EXPECT_EQ(rpcm.kind(), ErrorKind::NotAModel) << rpcm.what();
}

// ---- the image GCPs were measured in -----------------------------------

TEST(ErrorKinds, ImageBoxOfAnImageIsItsSizeOrSaysWhyNot) {
  TempDir dir;
  test::write_blank_geotiff(dir.file("blank.tif"), 8, 5);
  const ImageBox b = image_box_of_image(dir.file("blank.tif"));
  EXPECT_EQ(b.min_col, 0.0);
  EXPECT_EQ(b.max_col, 8.0);
  EXPECT_EQ(b.min_row, 0.0);
  EXPECT_EQ(b.max_row, 5.0);
  // Missing (also inside a zip): cannot be read at all; a text file: GDAL
  // cannot make an image of it.
  for (const std::string& missing : {dir.file("none.tif"), "/vsizip/" + dir.file("no.zip/a.tif")}) {
    const Error e = error_of([&] { image_box_of_image(missing); });
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
    EXPECT_EQ(e.location().file, missing);
    EXPECT_NE(std::string(e.what()).find("GDAL cannot open the image"), std::string::npos);
  }
  write_all(dir.file("notes.txt"), "nothing to see here\n");
  const Error text = error_of([&] { image_box_of_image(dir.file("notes.txt")); });
  EXPECT_EQ(text.kind(), ErrorKind::InvalidContent) << text.what();
  EXPECT_EQ(text.location().file, dir.file("notes.txt"));
}

// ---- read_model: invalid content -----------------------------------------

TEST(ErrorKinds, RpbWithNonNumericLineOffsetNamesLineAndKey) {
  TempDir dir;
  write_all(dir.file("bad.RPB"),
            replaced(read_text_file(kDgRpb), "lineOffset = 812;", "lineOffset = abc;"));
  const Error e = read_error(dir.file("bad.RPB"));
  EXPECT_EQ(e.kind(), ErrorKind::InvalidContent) << e.what();
  EXPECT_EQ(e.location().file, dir.file("bad.RPB"));
  EXPECT_EQ(e.location().line, 7);
  EXPECT_EQ(e.location().key, "lineOffset");
  EXPECT_EQ(e.message(), "expected a finite number, found 'abc'");
}

TEST(ErrorKinds, RpbMissingKeyKeepsTheKeyOutOfTheText) {
  TempDir dir;
  write_all(dir.file("missing.RPB"), replaced(read_text_file(kDgRpb), "\tlineScale = 938;\n", ""));
  const Error e = read_error(dir.file("missing.RPB"));
  EXPECT_EQ(e.kind(), ErrorKind::InvalidContent) << e.what();
  EXPECT_EQ(e.location().key, "lineScale");
  // The message names the key; the location text does not repeat it.
  EXPECT_EQ(e.location().text(), dir.file("missing.RPB"));
  EXPECT_EQ(e.message().rfind("missing key lineScale in group IMAGE", 0), 0u) << e.what();
}

TEST(ErrorKinds, RpcTxtWithBadLineNamesItsLine) {
  TempDir dir;
  const std::string good = read_text_file(shared_data("rpc/gdal_autotest/test_rpc.txt"));
  // Line 3 becomes a line that is no 'KEY: value'.
  write_all(dir.file("bad_RPC.TXT"),
            replaced(good, "LAT_OFF: -42.86070000 degrees", "this line is no key and value"));
  const Error e = read_error(dir.file("bad_RPC.TXT"));
  EXPECT_EQ(e.kind(), ErrorKind::InvalidContent) << e.what();
  EXPECT_EQ(e.location().file, dir.file("bad_RPC.TXT"));
  EXPECT_EQ(e.location().line, 3);
  EXPECT_TRUE(e.location().key.empty()) << e.what();
  // A bad value: re-addressed from GDAL's key to the line and key of the file.
  write_all(dir.file("nan_RPC.TXT"),
            replaced(good, "LINE_SCALE: +015834.00 pixels", "LINE_SCALE: 0"));
  const Error zero = read_error(dir.file("nan_RPC.TXT"));
  EXPECT_EQ(zero.kind(), ErrorKind::InvalidContent) << zero.what();
  EXPECT_EQ(zero.location().line, 6);
  EXPECT_EQ(zero.location().key, "LINE_SCALE");
  EXPECT_EQ(zero.message(), "a scale must not be zero");
}

TEST(ErrorKinds, AlosFieldNamesItsColumns) {
  TempDir dir;
  std::string s = read_text_file(shared_data("rpc/gdal_autotest/RPC-md_alos.txt"));
  s.replace(66, 12, "abcdefghijkl");
  write_all(dir.file("RPC-bad.txt"), s);
  const Error e = read_error(dir.file("RPC-bad.txt"));
  EXPECT_EQ(e.kind(), ErrorKind::InvalidContent) << e.what();
  EXPECT_EQ(e.location().line, 1);
  EXPECT_EQ(e.location().first_column, 67);
  EXPECT_EQ(e.location().last_column, 78);
  EXPECT_EQ(e.location().key, "LINE_NUM_COEFF_1");
  EXPECT_EQ(e.location().key_label, "field");
}

TEST(ErrorKinds, DigitalGlobeXmlValueNamesTheElement) {
  TempDir dir;
  write_all(dir.file("bad.XML"),
            replaced(read_text_file(shared_data("rpc/gdal_autotest/md_dg_2.XML")),
                     "<HEIGHTSCALE>501</HEIGHTSCALE>", "<HEIGHTSCALE>abc</HEIGHTSCALE>"));
  const Error e = read_error(dir.file("bad.XML"));
  EXPECT_EQ(e.kind(), ErrorKind::InvalidContent) << e.what();
  EXPECT_EQ(e.location().key, "RPB.IMAGE.HEIGHTSCALE");
  EXPECT_EQ(e.location().key_label, "element");
  EXPECT_NE(e.message().find("(RPC HEIGHT_SCALE)"), std::string::npos) << e.what();
}

TEST(ErrorKinds, BinaryJunkIsInvalidContentAndAMissingFileIo) {
  TempDir dir;
  write_all(dir.file("junk.bin"), std::string("\x01\x02\xff\xfe\x00\x10garbage", 14));
  EXPECT_EQ(read_error(dir.file("junk.bin")).kind(), ErrorKind::InvalidContent);
  const Error missing = read_error(dir.file("absent.RPB"));
  EXPECT_EQ(missing.kind(), ErrorKind::Io) << missing.what();
  EXPECT_EQ(missing.location().file, dir.file("absent.RPB"));
  EXPECT_EQ(error_of([&] { read_text_file(dir.file("absent.txt")); }).kind(), ErrorKind::Io);
}

// ---- the other kinds -------------------------------------------------------

TEST(ErrorKinds, OptionsAreUsageNamingTheField) {
  const RfmModel m = read_model(kDgRpb);
  const Error e = error_of([&] { ImageToGround(m, InverseOptions{0.0, 10, 10.0}); });
  EXPECT_EQ(e.kind(), ErrorKind::Usage) << e.what();
  EXPECT_TRUE(e.location().file.empty()) << e.what();
  EXPECT_EQ(e.location().key, "InverseOptions.pixel_tolerance");
  EXPECT_EQ(e.location().key_label, "option");
  const Error d = error_of([] { denominator_from_string("sometimes"); });
  EXPECT_EQ(d.kind(), ErrorKind::Usage);
  EXPECT_EQ(d.location().key, "FitOptions.denominator");
}

TEST(ErrorKinds, ExistingOutputIsIoAndAnUnknownDestinationUnsupported) {
  TempDir dir;
  const RfmModel m = read_model(kDgRpb);
  write_all(dir.file("keep.RPB"), "keep\n");
  const Error e = error_of([&] { write_model(m, dir.file("keep.RPB"), false); });
  EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
  EXPECT_EQ(e.location().file, dir.file("keep.RPB"));
  EXPECT_EQ(e.location().key, "overwrite");
  const Error doc = error_of([&] { write_model(m, dir.file("x.doc"), false); });
  EXPECT_EQ(doc.kind(), ErrorKind::Unsupported) << doc.what();
  EXPECT_EQ(doc.location().file, dir.file("x.doc"));
}

TEST(ErrorKinds, NoIntersectionIsNumerical) {
  const CartesianCrs utm = resolve_cartesian_crs("EPSG:32632", "test");
  const Error e = error_of([&] {
    intersect_height_surface(utm, {0.0, 0.0, 1000.0}, {1.0, 0.0, 0.0}, 0.0, true);
  });
  EXPECT_EQ(e.kind(), ErrorKind::Numerical) << e.what();
  const Error crs = error_of([] { resolve_cartesian_crs("EPSG:4326", "a.json"); });
  EXPECT_EQ(crs.kind(), ErrorKind::Unsupported) << crs.what();
  EXPECT_EQ(crs.location().file, "a.json");
}

// ---- rigorous models and GCP files -----------------------------------------

TEST(ErrorKinds, SensorModelDispatchTellsNonModelsFromBadOnes) {
  TempDir dir;
  // An RPC model is not a rigorous model.
  const Error rpb = error_of([&] { read_sensor_model(kDgRpb); });
  EXPECT_EQ(rpb.kind(), ErrorKind::NotAModel) << rpb.what();
  EXPECT_EQ(rpb.location().file, kDgRpb);
  // Neither is an rfm-model JSON (no "type").
  write_all(dir.file("m.json"), "{\"format\": \"rfm-model\"}");
  const Error json = error_of([&] { read_sensor_model(dir.file("m.json")); });
  EXPECT_EQ(json.kind(), ErrorKind::NotAModel) << json.what();
  EXPECT_EQ(json.location().key, "type");
  // A rigorous frame camera with a bad value is invalid content at its key.
  std::string frame = read_text_file(std::string(RFM_SOURCE_DIR) + "/samples/aerial_frame.json");
  const std::size_t crs = frame.find("\"crs\"");
  ASSERT_NE(crs, std::string::npos);
  frame.insert(crs, "\"colour\": 1, ");
  write_all(dir.file("frame.json"), frame);
  const Error bad = error_of([&] { read_sensor_model(dir.file("frame.json")); });
  EXPECT_EQ(bad.kind(), ErrorKind::InvalidContent) << bad.what();
  EXPECT_EQ(bad.location().key, "colour");
}

TEST(ErrorKinds, GcpFiles) {
  TempDir dir;
  write_all(dir.file("nan.csv"), "id,col,row,lon,lat,h\na,1,2,7,45,100\nb,1,2,7,4x5,100\n");
  const Error nan = error_of([&] { read_gcps(dir.file("nan.csv")); });
  EXPECT_EQ(nan.kind(), ErrorKind::InvalidContent) << nan.what();
  EXPECT_EQ(nan.location().line, 3);
  EXPECT_EQ(nan.location().key, "lat");
  EXPECT_EQ(nan.location().key_label, "column");
  // No GCP format at all: text with another extension, an image without GCPs.
  write_all(dir.file("gcps.dat"), "col row lon lat\n");
  const Error dat = error_of([&] { read_gcps(dir.file("gcps.dat")); });
  EXPECT_EQ(dat.kind(), ErrorKind::NotAModel) << dat.what();
  test::write_blank_geotiff(dir.file("blank.tif"), 8, 8);
  const Error tif = error_of([&] { read_gcps(dir.file("blank.tif")); });
  EXPECT_EQ(tif.kind(), ErrorKind::NotAModel) << tif.what();
  // A GeoJSON feature is an item of the file.
  write_all(dir.file("bad.geojson"),
            R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{"ji":[1]},)"
            R"("geometry":{"type":"Point","coordinates":[7,45,1]}}]})");
  const Error feature = error_of([&] { read_gcps(dir.file("bad.geojson")); });
  EXPECT_EQ(feature.location().item, "feature 0");
  EXPECT_EQ(feature.location().key, "properties.ji");
}

// ---- the location text -----------------------------------------------------

TEST(ErrorLocationText, EachPartAsItIsKnown) {
  EXPECT_EQ(ErrorLocation("a.RPB", 7, "lineOffset").text(), "a.RPB, line 7, key lineOffset");
  EXPECT_EQ(ErrorLocation("a.XML").with_element("RPB.IMAGE.LINEOFFSET").text(),
            "a.XML, element RPB.IMAGE.LINEOFFSET");
  EXPECT_EQ(ErrorLocation("g.csv", 3).with_column("lat").text(), "g.csv, line 3, column lat");
  EXPECT_EQ(ErrorLocation("RPC-x.txt").with_line(1).with_field(67, 78, "LINE_NUM_COEFF_1").text(),
            "RPC-x.txt, line 1, columns 67-78, field LINE_NUM_COEFF_1");
  EXPECT_EQ(ErrorLocation("g.geojson").with_item("feature 0").with_key("properties.ji").text(),
            "g.geojson, feature 0, key properties.ji");
  EXPECT_EQ(ErrorLocation().with_option("FitOptions.order").text(), "option FitOptions.order");
  EXPECT_EQ(ErrorLocation("a.RPB").with_key_in_message("lineScale").text(), "a.RPB");
  EXPECT_TRUE(ErrorLocation().empty());
  const Error e(ErrorKind::Io, {}, "no location");
  EXPECT_EQ(std::string(e.what()), "no location");
  EXPECT_STREQ(to_string(ErrorKind::NotAModel), "not-a-model");
  EXPECT_STREQ(to_string(ErrorKind::InvalidContent), "invalid-content");
}

}  // namespace
}  // namespace rfm
