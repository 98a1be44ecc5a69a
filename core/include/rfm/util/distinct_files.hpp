// Outputs that would destroy an input or each other: an output that is the
// same file as an input (a symlink, another spelling, a hard link), or two
// outputs that are one file, are refused before any work, whatever
// `overwrite` says. Files are compared by device and inode when they exist,
// by their resolved absolute path otherwise; GDAL virtual paths (/vsi...) by
// their text.
#pragma once

#include <string>
#include <vector>

namespace rfm {

/// A path and what it is to the job, as the message names it ("the image",
/// "the DEM", "the report", "output 2").
struct RoleFile {
  std::string path;
  std::string role;
};

/// Throws rfm::Error (usage) at the output's path when an output is one of
/// the inputs or another output: "the output is the same file as the image
/// (IMG.tif); refusing to replace an input" / "the output and the report are
/// the same file; give each output its own name". Empty paths are skipped.
void require_distinct_files(const std::vector<RoleFile>& inputs,
                            const std::vector<RoleFile>& outputs);

/// Do `a` and `b` name the same file (as require_distinct_files decides)?
bool same_file(const std::string& a, const std::string& b);

}  // namespace rfm
