#include "util/vsi_input.hpp"

#include <cpl_vsi.h>

#include <cctype>

namespace rfm::detail {

bool input_exists(const std::string& path) {
  VSIStatBufL st;
  return !path.empty() && VSIStatExL(path.c_str(), &st, VSI_STAT_EXISTS_FLAG) == 0;
}

bool is_input_file(const std::string& path) {
  VSIStatBufL st;
  if (path.empty() || VSIStatExL(path.c_str(), &st, VSI_STAT_EXISTS_FLAG | VSI_STAT_NATURE_FLAG))
    return false;
  return VSI_ISREG(st.st_mode);
}

std::string read_file_head(const std::string& path, std::size_t n) {
  VSILFILE* f = VSIFOpenL(path.c_str(), "rb");
  if (!f) return "";
  std::string head(n, '\0');
  const std::size_t got = VSIFReadL(head.data(), 1, n, f);
  VSIFCloseL(f);
  head.resize(got);
  return head;
}

std::string format_file_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const std::size_t slash = p.find_last_of('/');
  std::string name = slash == std::string::npos ? p : p.substr(slash + 1);
  const auto ends_with_gz = [](const std::string& s) {
    return s.size() > 3 && s[s.size() - 3] == '.' &&
           std::tolower(static_cast<unsigned char>(s[s.size() - 2])) == 'g' &&
           std::tolower(static_cast<unsigned char>(s[s.size() - 1])) == 'z';
  };
  if (p.rfind("/vsigzip/", 0) == 0 && ends_with_gz(name)) name.resize(name.size() - 3);
  return name;
}

}  // namespace rfm::detail
