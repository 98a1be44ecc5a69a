// Writing outputs so that nothing is lost: the content goes to a temporary
// file in the destination folder, which is then renamed over the target. An
// existing target is replaced only when `overwrite` is set.
#pragma once

#include <string>

namespace rfm {

/// Throws rfm::Error (ErrorKind::Io) naming `path` when it exists and
/// !overwrite (location option "overwrite"), or when writing fails (the
/// temporary file is removed, the target untouched).
void write_file_atomically(const std::string& path, const std::string& content, bool overwrite);

/// Reads a whole file; throws rfm::Error naming the path when it cannot
/// (ErrorKind::Io), or when it is larger than any model file (256 MiB,
/// ErrorKind::NotAModel).
std::string read_text_file(const std::string& path);

}  // namespace rfm
