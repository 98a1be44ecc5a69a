#include "formats/rpc_text_support.hpp"

#include <cctype>

#include "rfm/util/error.hpp"

namespace rfm::detail {

void require_text(const std::string& text, const ErrorLocation& where,
                  const std::string& what_format) {
  bool blank = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == ' ') continue;
    if (c < 0x20 || c == 0x7f)
      throw Error(ErrorKind::InvalidContent, where,
                  "binary data at byte " + std::to_string(i) + "; expected " + what_format);
    blank = false;
  }
  if (blank)
    throw Error(ErrorKind::InvalidContent, where, "the file is empty; expected " + what_format);
}

std::string excerpt(const std::string& s, std::size_t max_chars) {
  std::string e = s.size() > max_chars ? s.substr(0, max_chars) + "..." : s;
  for (char& c : e)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return e;
}

RfmModel model_from_items(const KeyValues& items, const ErrorLocation& where,
                          const KeyLocator& locate) {
  try {
    return model_from_rpc_metadata(items, where);
  } catch (const Error& e) {
    // Only errors at a key; a missing key (named by the message) has no
    // place in the file.
    const ErrorLocation& at = e.location();
    if (at.key.empty() || at.key_label.empty() || !locate) throw;
    const std::optional<ErrorLocation> in_file = locate(at.key);
    if (!in_file) throw;
    throw e.restated(*in_file, e.message());
  }
}

KeyLocator exact_key_locator(const KeyLocations& located) {
  return [&located](const std::string& rpc_key) -> std::optional<ErrorLocation> {
    const auto it = located.find(rpc_key);
    if (it == located.end()) return std::nullopt;
    return it->second;
  };
}

RfmModel text_reader_model(const KeyValues& items, const ErrorLocation& where,
                           const KeyLocator& locate, const std::string& source_format) {
  RfmModel model = model_from_items(items, where, locate);
  model.source_path = where.file;
  model.source_format = source_format;
  return model;
}

}  // namespace rfm::detail
