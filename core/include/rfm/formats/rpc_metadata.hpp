// GDAL's RPC metadata domain (RFC 22; the GeoTIFF RPC proposal): the
// key/value list that GDAL datasets, .aux.xml files and VRTs carry, and that
// every text format of this project maps onto.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rfm/model/rfm_model.hpp"
#include "rfm/util/error.hpp"

namespace rfm {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

/// Builds a model from RPC domain items (LINE_OFF ... SAMP_DEN_COEFF,
/// optional ERR_BIAS, ERR_RAND, MIN_LONG, MIN_LAT, MAX_LONG, MAX_LAT).
/// Values may carry unit suffixes ("+003754.00 pixels"). Keys are matched
/// case-insensitively. Throws rfm::Error (ErrorKind::InvalidContent) at
/// `where` with the key that is missing or wrong, and what was expected.
RfmModel model_from_rpc_metadata(const KeyValues& items, const ErrorLocation& where);

/// The RPC domain items of a model, numbers in shortest round-trip form and
/// no unit suffixes. Coefficient lists are space separated, as GDAL writes
/// them.
KeyValues rpc_metadata_from_model(const RfmModel& model);

/// Looks a key up case-insensitively; nullptr when absent.
const std::string* find_key(const KeyValues& items, const std::string& key);

}  // namespace rfm
