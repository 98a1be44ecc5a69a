#include "rfm/sensors/readers/sensor_model_io.hpp"

#include <new>
#include <nlohmann/json.hpp>

#include "formats/dg_xml_rpc_format.hpp"
#include "rfm/sensors/orbital_pushbroom.hpp"
#include "rfm/sensors/readers/frame_camera_readers.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"
#include "rfm/util/atomic_file.hpp"
#include "rfm/util/error.hpp"
#include "sensors/location_grid_model.hpp"
#include "sensors/readers/dg_xml_sensor_model.hpp"
#include "sensors/readers/dimap_v2_sensor_model.hpp"
#include "sensors/readers/phr_dimap_sensor_model.hpp"
#include "sensors/readers/spot_dimap_sensor_model.hpp"
#include "util/cpl_xml_document.hpp"

namespace rfm {

namespace {

char first_non_blank(const std::string& text) {
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < text.size() &&
         (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n'))
    ++i;
  return i < text.size() ? text[i] : '\0';
}

std::unique_ptr<SensorModel> single_shot(const std::string& text, const std::string& path) {
  auto cams = parse_opensfm_reconstruction(text, path);
  if (cams.size() != 1)
    throw Error(ErrorKind::Unsupported, path,
                "the reconstruction has " + std::to_string(cams.size()) +
                    " shots; one model per file is read here (use the batch reader "
                    "read_opensfm_reconstruction for all of them)");
  return std::move(cams.front().model);
}

}  // namespace

const char* to_string(SensorModelFormat f) {
  switch (f) {
    case SensorModelFormat::Auto:
      return "auto";
    case SensorModelFormat::Json:
      return "json";
    case SensorModelFormat::DigitalGlobeXml:
      return "dg-xml";
    case SensorModelFormat::LocationGrid:
      return "location-grid";
    case SensorModelFormat::OpenSfm:
      return "opensfm";
    case SensorModelFormat::PhrDimap:
      return "phr-dimap";
    case SensorModelFormat::Spot5Dimap:
      return "spot5-dimap";
    case SensorModelFormat::DimapV2:
      return "dimap-v2";
  }
  return "auto";
}

SensorModelFormat sensor_model_format_from_string(const std::string& name) {
  for (SensorModelFormat f :
       {SensorModelFormat::Auto, SensorModelFormat::Json, SensorModelFormat::DigitalGlobeXml,
        SensorModelFormat::LocationGrid, SensorModelFormat::OpenSfm, SensorModelFormat::PhrDimap,
        SensorModelFormat::Spot5Dimap, SensorModelFormat::DimapV2})
    if (name == to_string(f)) return f;
  throw Error(ErrorKind::Usage, ErrorLocation().with_option("model_format"),
              "unknown format '" + name +
                  "'; expected auto, json, dg-xml, phr-dimap, spot5-dimap, "
                  "dimap-v2, location-grid or opensfm");
}

namespace {

std::unique_ptr<SensorModel> read_one(const std::string& path, SensorModelFormat format) {
  switch (format) {
    case SensorModelFormat::Json:
      return read_rigorous_model(path);
    case SensorModelFormat::DigitalGlobeXml:
      return read_dg_xml_sensor_model(path);
    case SensorModelFormat::LocationGrid:
      return read_location_grid(path);
    case SensorModelFormat::OpenSfm:
      return single_shot(read_text_file(path), path);
    case SensorModelFormat::PhrDimap:
      return read_phr_dimap_sensor_model(path);
    case SensorModelFormat::Spot5Dimap:
      return read_spot5_dimap_sensor_model(path);
    case SensorModelFormat::DimapV2:
      return read_dimap_v2_sensor_model(path);
    case SensorModelFormat::Auto:
      break;
  }
  // Rasters first (binary content), then text formats by their first bytes.
  if (is_location_grid(path)) return read_location_grid(path);
  const std::string text = read_text_file(path);
  const char c = first_non_blank(text);
  if (c == '<') {
    const std::string root = detail::xml_root_element(text);
    if (is_dg_xml_root_element(root)) return parse_dg_xml_sensor_model(text, path);
    if (root == "Dimap_Document" && is_dimap_v2_physical(text))
      return std::make_unique<OrbitalPushbroom>(parse_dimap_v2_sensor_data(text, path));
    if (root == "Dimap_Document" && is_spot5_dimap(text))
      return std::make_unique<OrbitalPushbroom>(parse_spot5_dimap_sensor_data(text, path));
    if (is_phr_dimap_root_element(root))
      return std::make_unique<OrbitalPushbroom>(parse_phr_dimap_sensor_data(text, path));
    throw Error(ErrorKind::NotAModel, path,
                "XML with root <" + root +
                    "> is not a supported rigorous model; expected a DigitalGlobe <isd> "
                    "product XML, a Pleiades <PHR_Dimap_Document>, a SPOT 5 "
                    "METADATA.DIM or a DIMAP v2 DIM with a Refined_Model");
  }
  if (c == '[') return single_shot(text, path);
  if (c == '{') return parse_rigorous_model(text, path);
  throw Error(ErrorKind::NotAModel, path,
              "not a recognised rigorous model (expected rigorous-model JSON, DigitalGlobe XML, "
              "an OpenSfM reconstruction.json or a CNES location grid GeoTIFF)");
}

std::vector<NamedSensorModel> read_all(const std::string& path, SensorModelFormat format) {
  std::vector<NamedSensorModel> out;
  bool opensfm = format == SensorModelFormat::OpenSfm;
  if (format == SensorModelFormat::Auto && !is_location_grid(path))
    opensfm = first_non_blank(read_text_file(path)) == '[';
  if (opensfm) {
    for (auto& cam : read_opensfm_reconstruction(path))
      out.push_back({cam.name, std::move(cam.model)});
    return out;
  }
  const std::size_t slash = path.find_last_of('/');
  out.push_back(
      {slash == std::string::npos ? path : path.substr(slash + 1), read_one(path, format)});
  return out;
}

// Runs a reader so that no exception of its libraries reaches the caller
// raw: every failure is an rfm::Error naming the file.
template <class Read>
auto guarded(const std::string& path, Read read) {
  try {
    return read();
  } catch (const nlohmann::json::exception& e) {
    // The readers check what they access; a value nlohmann still refuses
    // is bad content of the file.
    throw Error(ErrorKind::InvalidContent, path,
                std::string("unexpected JSON content in the sensor model: ") + e.what());
  } catch (const std::bad_alloc&) {
    throw Error(ErrorKind::Io, path, "out of memory while reading the sensor model");
  }
}

}  // namespace

std::unique_ptr<SensorModel> read_sensor_model(const std::string& path, SensorModelFormat format) {
  return guarded(path, [&] { return read_one(path, format); });
}

std::vector<NamedSensorModel> read_sensor_models(const std::string& path,
                                                 SensorModelFormat format) {
  return guarded(path, [&] { return read_all(path, format); });
}

}  // namespace rfm
