// ALOS (PRISM/AVNIR-2) RPC-*.txt files: one line of fixed-width fields in the
// NITF RPC00B layout without its SUCCESS, ERR_BIAS and ERR_RAND fields, as
// GDAL 3.6.2 reads them (gcore/mdreader/reader_alos.cpp): LINE_OFF (6
// characters), SAMP_OFF (5), LAT_OFF (8), LONG_OFF (9), HEIGHT_OFF (5),
// LINE_SCALE (6), SAMP_SCALE (5), LAT_SCALE (8), LONG_SCALE (9),
// HEIGHT_SCALE (5), then 4 x 20 coefficients of 12 characters each
// (LINE_NUM, LINE_DEN, SAMP_NUM, SAMP_DEN): 1026 characters.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Parses the text of an ALOS RPC file. `where` (usually the path) prefixes
/// every error message, which names the field and its columns.
RfmModel parse_alos_rpc(const std::string& text, const ErrorLocation& where);
/// Reads an ALOS RPC-*.txt file.
RfmModel read_alos_rpc(const std::string& path);

}  // namespace rfm
