#include "util/vsi_input.hpp"

#include <cpl_vsi.h>

#include "rfm/util/text.hpp"
#include "util/gdal_handles.hpp"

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
  const VsiFilePtr f(VSIFOpenL(path.c_str(), "rb"));
  if (!f) return "";
  std::string head(n, '\0');
  head.resize(VSIFReadL(head.data(), 1, n, f.get()));
  return head;
}

std::string format_file_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const std::size_t slash = p.find_last_of('/');
  std::string name = slash == std::string::npos ? p : p.substr(slash + 1);
  if (p.rfind("/vsigzip/", 0) == 0 && name.size() > 3 && iends_with(name, ".gz"))
    name.resize(name.size() - 3);
  return name;
}

}  // namespace rfm::detail
