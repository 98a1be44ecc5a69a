// Writing outputs so that nothing is lost: the content goes to a temporary
// file in the destination folder, which is then renamed over the target. An
// existing target is replaced only when `overwrite` is set.
#pragma once

#include <string>

namespace rfm {

/// Throws rfm::Error naming `path` when it exists and !overwrite, or when
/// writing fails (the temporary file is removed, the target untouched).
void write_file_atomically(const std::string& path, const std::string& content, bool overwrite);

/// Reads a whole file; throws rfm::Error naming the path when it cannot.
std::string read_text_file(const std::string& path);

}  // namespace rfm
