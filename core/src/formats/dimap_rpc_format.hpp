// Airbus/CNES DIMAP RPC metadata:
// * DIMAP v2 RPC_*.XML of Pleiades 1A/1B and SPOT 6/7 (Dimap_Document,
//   Global_RFM/Inverse_Model = ground->image, Direct_Model = image->ground);
// * DIMAP v3 RPC_*.XML of Pleiades Neo (GroundtoImage_Values,
//   ImagetoGround_Values);
// * CNES PHR DIMAP v1 PHRDIMAP_*.XML (PHR_Dimap_Document,
//   Rational_Sensor_Model/Global_RFM with F_COL/F_ROW/F_LON/F_LAT vectors of
//   20 numerator + 20 denominator coefficients, A = scale, B = offset).
// All three use the RPC00B term order. Pixel offsets are converted to RPC00B
// (0 = centre of the first pixel) the way GDAL 3.6.2 does
// (gcore/mdreader/reader_pleiades.cpp): see kDimap* comments in the .cpp.
#pragma once

#include <optional>
#include <string>

#include "rfm/model/inverse_rfm.hpp"
#include "rfm/model/rfm_model.hpp"

namespace rfm {

enum class DimapFlavour { PhrDimapV1, DimapV2, DimapV3 };

const char* to_string(DimapFlavour f);

struct DimapRpc {
  /// The ground->image RPC (Inverse_Model / GroundtoImage_Values / F_COL,F_ROW).
  RfmModel model;
  DimapFlavour flavour = DimapFlavour::DimapV2;
  /// METADATA_PROFILE: PHR_SENSOR, S6_SENSOR, S7_SENSOR, PNEO_SENSOR,
  /// PHR_SYSTEM_RECTIFIED_PRODUCT, ...
  std::string profile;
  /// What was subtracted from the file's LINE_OFF and SAMP_OFF to get RPC00B
  /// values (1 for the 1-based DIMAP v1/v2, FIRST_COL for v3, as GDAL 3.6.2).
  double offset_shift = 1.0;
  /// The image->ground direct model when the file has a complete, well-formed
  /// one: lon (lat) = LON_NUM/LON_DEN (LAT_NUM/LAT_DEN) of the normalised
  /// (samp, line, height), an inverse RFM in the normalisation of `model`
  /// (offsets already converted to RPC00B's 0-based pixel centre): evaluate
  /// it with evaluate_inverse_rfm(*direct, model.norm, ...).
  std::optional<InverseRfm> direct;
  /// Whether the file has a direct model at all, and why it was not kept
  /// when it is present but unusable (GDAL ignores it; so does reading).
  bool direct_present = false;
  std::string direct_problem;
};

/// The model describes the whole product (its first tile's origin). For a
/// tiled product (IMG_*_R2C1...), GDAL shifts the offsets by the tile position
/// found in DIM_*.XML when it opens the tile image: read the tile image
/// itself (a GDAL source) to get that.
///
/// Parses DIMAP XML text. `where` (usually the path) is the location of every error.
DimapRpc parse_dimap_rpc(const std::string& text, const ErrorLocation& where);
/// Reads a DIMAP RPC file, with everything it holds.
DimapRpc read_dimap_rpc_file(const std::string& path);
/// Reads a DIMAP RPC file: the ground->image model only.
RfmModel read_dimap_rpc(const std::string& path);

/// True for the root element names this reader handles (Dimap_Document,
/// PHR_Dimap_Document).
bool is_dimap_root_element(const std::string& name);

}  // namespace rfm
