// Writing outputs so that nothing is lost: the content goes to a temporary
// file in the destination folder, which is then renamed over the target. An
// existing target is replaced only when `overwrite` is set. Replacing keeps
// the target's permission bits, and a target that is a symlink stays one:
// the file it points to is replaced (as GDAL's own drivers write through a
// link). The temporary file is removed on SIGTERM/SIGINT/SIGHUP
// (temporary_files.hpp).
#pragma once

#include <string>

namespace rfm {

/// Throws rfm::Error (ErrorKind::Io) naming `path` when it exists and
/// !overwrite (location option "overwrite"), or when writing fails (the
/// temporary file is removed, the target untouched).
void write_file_atomically(const std::string& path, const std::string& content, bool overwrite);

/// The file that replacing `path` writes: `path`, or when it is a symlink
/// the file the chain of links ends at (resolved even when it does not exist
/// yet).
std::string replacement_target(const std::string& path);

/// Gives the file open as `fd` the permission bits of `existing` when that
/// exists; otherwise 0666 minus the umask (what a newly created file gets).
void give_permissions_of(const std::string& existing, int fd);

/// Reads a whole file; throws rfm::Error naming the path when it cannot
/// (ErrorKind::Io), or when it is larger than any model file (256 MiB,
/// ErrorKind::NotAModel).
std::string read_text_file(const std::string& path);

}  // namespace rfm
