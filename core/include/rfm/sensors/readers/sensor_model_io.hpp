// Reading a rigorous sensor model from any supported metadata, format
// detected by content or named (`rfm fit --model-format`):
// * "json": the project's rigorous-model JSON (rigorous_model_json.hpp);
// * "dg-xml": a DigitalGlobe/Maxar product XML with EPH/ATT/GEO/IMD blocks
//   (dg_xml_sensor_model.hpp);
// * "phr-dimap": a CNES Pleiades PHR DIMAP v1 document's physical model
//   (phr_dimap_sensor_model.hpp);
// * "spot5-dimap": a SPOT 5 METADATA.DIM's physical model
//   (spot_dimap_sensor_model.hpp);
// * "dimap-v2": an Airbus DIMAP v2 DIM (SPOT 6/7, Pleiades) physical model
//   (dimap_v2_sensor_model.hpp);
// * "location-grid": a CNES location grid GeoTIFF (location_grid_model.hpp);
// * "opensfm": an OpenSfM/ODM reconstruction.json with exactly one shot
//   (several: use read_opensfm_reconstruction for the batch).
// Detection: XML root <isd> -> dg-xml, <PHR_Dimap_Document> -> phr-dimap,
// <Dimap_Document> with a Refined_Model -> dimap-v2, of MISSION SPOT with a
// Data_Strip -> spot5-dimap; a JSON array -> opensfm;
// a JSON object -> json; a GDAL raster with ALTITUDE_B0 metadata -> location-grid.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rfm/sensors/sensor_model.hpp"

namespace rfm {

enum class SensorModelFormat {
  Auto,
  Json,
  DigitalGlobeXml,
  PhrDimap,
  Spot5Dimap,
  DimapV2,
  LocationGrid,
  OpenSfm
};

/// "auto", "json", "dg-xml", "phr-dimap", "spot5-dimap", "dimap-v2",
/// "location-grid", "opensfm".
const char* to_string(SensorModelFormat f);
/// Parses those names; throws rfm::Error (usage, option model_format)
/// naming the accepted ones.
SensorModelFormat sensor_model_format_from_string(const std::string& name);

/// Reads one rigorous model. Throws rfm::Error naming the file (and the
/// element or key): ErrorKind::NotAModel when the file is in none of these
/// formats (an RPC model, another XML, random text), ErrorKind::InvalidContent
/// when the content of a recognised format is bad, ErrorKind::Io when it
/// cannot be read.
std::unique_ptr<SensorModel> read_sensor_model(const std::string& path,
                                               SensorModelFormat format = SensorModelFormat::Auto);

/// One model of a file that holds several (an image name and its model).
struct NamedSensorModel {
  std::string name;
  std::unique_ptr<SensorModel> model;
};

/// Every model of a file: all shots of an OpenSfM reconstruction, otherwise
/// the one model (named after the file). For orthority CSV/GeoJSON + interior
/// files use read_orthority_frame_cameras (frame_camera_readers.hpp).
std::vector<NamedSensorModel> read_sensor_models(
    const std::string& path, SensorModelFormat format = SensorModelFormat::Auto);

}  // namespace rfm
