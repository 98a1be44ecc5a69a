// The kind of error when a reader (GDAL, PROJ) cannot open a path: an
// existing regular file holds data it cannot parse, anything else (a missing
// file, a folder, an unreachable connection string) cannot be opened at all.
#pragma once

#include <filesystem>
#include <string>

#include "rfm/util/error.hpp"

namespace rfm::detail {

inline ErrorKind open_failure_kind(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) ? ErrorKind::InvalidContent : ErrorKind::Io;
}

}  // namespace rfm::detail
