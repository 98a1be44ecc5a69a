// `KEY: value` RPC text files: GDAL's _RPC.TXT / _rpc.txt (IKONOS/GeoEye,
// OrbView, Planet, SkySat), KOMPSAT .rpc and EROS .rpc, which share that
// layout (LINE_NUM_COEFF_1 ... _20), with or without unit suffixes.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

RfmModel parse_rpc_txt(const std::string& text, const ErrorLocation& where);
RfmModel read_rpc_txt(const std::string& path);
/// _RPC.TXT text as GDAL 3.6.2 reads it (GDALReadRPCTXTFile).
std::string format_rpc_txt(const RfmModel& model);

}  // namespace rfm
