// Input files through GDAL's virtual file system (VSI), so that every path a
// user may give GDAL works for rfm too: local files, /vsizip/, /vsigzip/,
// /vsicurl/, /vsis3/, /vsimem/. Outputs stay local (util/atomic_file).
#pragma once

#include <cstddef>
#include <string>

namespace rfm::detail {

/// True when GDAL's virtual file system finds something (file or folder) at
/// `path`.
bool input_exists(const std::string& path);

/// True when `path` is a regular file for GDAL's virtual file system (a file
/// inside a zip, a gzip stream, an object in a bucket).
bool is_input_file(const std::string& path);

/// The first `n` bytes of the file, fewer when it is shorter; "" when it
/// cannot be opened.
std::string read_file_head(const std::string& path, std::size_t n);

/// The name that tells a file's format: the last component of the path
/// ("/vsizip/a.zip/x.RPB" -> "x.RPB"), without the ".gz" that /vsigzip/
/// decompresses ("/vsigzip/x.RPB.gz" -> "x.RPB").
std::string format_file_name(const std::string& path);

}  // namespace rfm::detail
