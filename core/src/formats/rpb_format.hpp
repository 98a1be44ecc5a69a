// DigitalGlobe/Maxar .RPB files (RPC00B in ODL keyword form), as GDAL 3.6.2
// reads them (gcore/gdal_mdreader.cpp, GDALLoadRPBFile) and writes them.
#pragma once

#include <string>

#include "rfm/model/rfm_model.hpp"

namespace rfm {

/// Parses RPB text. `where` (usually the path) is the location of every
/// error, with the line and key where known.
RfmModel parse_rpb(const std::string& text, const ErrorLocation& where);
/// Reads an .RPB file.
RfmModel read_rpb(const std::string& path);
/// RPB text GDAL 3.6.2 reads: every key it requires, lines <= 100
/// characters, no unit suffixes, shortest round-trip numbers.
std::string format_rpb(const RfmModel& model);

}  // namespace rfm
