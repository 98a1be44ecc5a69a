#include "standard_input.hpp"

#include <cpl_vsi.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "commands.hpp"
#include "rfm/util/error.hpp"

namespace rfm::cli {

namespace {

constexpr const char* kDisplayName = "standard input";
// Larger than any model or GCP file; an image piped by mistake stops here.
constexpr std::size_t kMaxBytes = std::size_t{1} << 30;

/// The temporary path of standard input once read ("" before).
std::string& stdin_path() {
  static std::string path;
  return path;
}

std::string read_all_of_stdin() {
  std::string content;
  char buffer[65536];
  for (;;) {
    const std::size_t n = std::fread(buffer, 1, sizeof buffer, stdin);
    content.append(buffer, n);
    if (content.size() > kMaxBytes)
      throw rfm::Error(ErrorKind::Io, ErrorLocation(kDisplayName),
                       "is larger than 1 GiB; expected a model or GCP file");
    if (n < sizeof buffer) break;
  }
  if (std::ferror(stdin))
    throw rfm::Error(ErrorKind::Io, ErrorLocation(kDisplayName),
                     std::string("cannot read: ") + std::strerror(errno));
  return content;
}

/// The name a GCP table on standard input gets, from its first bytes.
const char* gcp_extension(const std::string& content) {
  std::size_t i = 0;
  while (i < content.size() && std::isspace(static_cast<unsigned char>(content[i]))) ++i;
  if (i < content.size() && content[i] == '{') return ".geojson";
  const std::string head = content.substr(0, 4096);
  if (head.rfind("#CRS:", i) == i || head.find("mapX") != std::string::npos) return ".points";
  return ".csv";
}

}  // namespace

std::string input_path(const std::string& arg, StandardInputKind kind, const std::string& what) {
  if (arg != "-") return arg;
  if (!stdin_path().empty())
    throw UsageError(what + " is '-', but standard input was already read for another input");
  const std::string content = read_all_of_stdin();
  std::string path = "/vsimem/rfm-standard-input/stdin";
  if (kind == StandardInputKind::GcpTable) path += gcp_extension(content);
  // GDAL owns the copy from here on and frees it on VSIUnlink.
  GByte* data = static_cast<GByte*>(VSIMalloc(content.empty() ? 1 : content.size()));
  if (!data)
    throw rfm::Error(ErrorKind::Io, ErrorLocation(kDisplayName),
                     "not enough memory for its content");
  std::memcpy(data, content.data(), content.size());
  VSILFILE* f = VSIFileFromMemBuffer(path.c_str(), data, content.size(), TRUE);
  if (!f) {
    VSIFree(data);
    throw rfm::Error(ErrorKind::Io, ErrorLocation(kDisplayName), "cannot hold it in memory");
  }
  VSIFCloseL(f);
  stdin_path() = path;
  return path;
}

std::string display_name(const std::string& path) {
  return !stdin_path().empty() && path == stdin_path() ? kDisplayName : path;
}

StandardInputScope::~StandardInputScope() {
  if (stdin_path().empty()) return;
  VSIUnlink(stdin_path().c_str());
  stdin_path().clear();
}

bool StandardInputScope::used() const {
  return !stdin_path().empty();
}

std::string with_display_names(std::string text) {
  const std::string& path = stdin_path();
  if (path.empty()) return text;
  for (std::size_t at = text.find(path); at != std::string::npos;
       at = text.find(path, at + std::strlen(kDisplayName)))
    text.replace(at, path.size(), kDisplayName);
  return text;
}

}  // namespace rfm::cli
