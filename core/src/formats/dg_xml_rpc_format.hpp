// DigitalGlobe/Maxar product XML (<isd> root with IMD, TIL, EPH, ATT, GEO and
// an <RPB> block holding RPC00B values) as GDAL 3.6.2 reads it
// (gcore/mdreader/reader_digital_globe.cpp): RPB.IMAGE.LINEOFFSET ...,
// LINENUMCOEFList.LINENUMCOEF with the 20 coefficients, ERRBIAS, ERRRAND.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Parses DG XML text. `where` (usually the path) is the location of every error.
RfmModel parse_dg_xml_rpc(const std::string& text, const ErrorLocation& where);
/// Reads a DG .XML file.
RfmModel read_dg_xml_rpc(const std::string& path);

/// True for the root element name of DG product XML ("isd").
bool is_dg_xml_root_element(const std::string& name);

}  // namespace rfm
