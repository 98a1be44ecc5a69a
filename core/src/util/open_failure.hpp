// The kind of error when a reader (GDAL, PROJ) cannot open a path: an
// existing file (local or through GDAL's virtual file system) holds data it
// cannot parse; anything else (a missing file, a folder, an unreachable
// connection string) cannot be opened at all.
#pragma once

#include <string>

#include "rfm/util/error.hpp"
#include "util/vsi_input.hpp"

namespace rfm::detail {

inline ErrorKind open_failure_kind(const std::string& path) {
  return is_input_file(path) ? ErrorKind::InvalidContent : ErrorKind::Io;
}

}  // namespace rfm::detail
