#include "rfm/util/distinct_files.hpp"

#include <sys/stat.h>

#include <filesystem>

#include "rfm/util/error.hpp"

namespace rfm {

namespace {

bool is_virtual(const std::string& p) {
  return p.rfind("/vsi", 0) == 0;
}

// The absolute path with every symlink of its existing part resolved.
std::string resolved(const std::string& p) {
  std::error_code ec;
  const std::filesystem::path r = std::filesystem::weakly_canonical(p, ec);
  if (ec) return std::filesystem::absolute(p, ec).lexically_normal().string();
  return r.string();
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  if (is_virtual(a) || is_virtual(b)) return a == b;
  struct stat sa {
  }, sb{};
  const bool ea = ::stat(a.c_str(), &sa) == 0, eb = ::stat(b.c_str(), &sb) == 0;
  if (ea && eb) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (ea != eb) return false;
  return resolved(a) == resolved(b);
}

void require_distinct_files(const std::vector<RoleFile>& inputs,
                            const std::vector<RoleFile>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const RoleFile& out = outputs[i];
    if (out.path.empty()) continue;
    for (const RoleFile& in : inputs)
      if (same_file(out.path, in.path))
        throw Error(ErrorKind::Usage, ErrorLocation(out.path),
                    out.role + " is the same file as " + in.role +
                        (in.path != out.path ? " (" + in.path + ")" : std::string()) +
                        "; refusing to replace an input, even with overwrite: give " + out.role +
                        " another name");
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(out.path, outputs[j].path))
        throw Error(ErrorKind::Usage, ErrorLocation(out.path),
                    outputs[j].role + " and " + out.role +
                        " are the same file; give each output its own name");
  }
}

}  // namespace rfm
