#include "formats/rpc_text_support.hpp"

#include <cctype>

#include "rfm/util/error.hpp"

namespace rfm::detail {

void require_text(const std::string& text, const std::string& where,
                  const std::string& what_format) {
  bool blank = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == ' ') continue;
    if (c < 0x20 || c == 0x7f)
      throw Error(where, "binary data at byte " + std::to_string(i) + "; expected " + what_format);
    blank = false;
  }
  if (blank) throw Error(where, "the file is empty; expected " + what_format);
}

std::string excerpt(const std::string& s, std::size_t max_chars) {
  std::string e = s.size() > max_chars ? s.substr(0, max_chars) + "..." : s;
  for (char& c : e)
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  return e;
}

RfmModel model_from_items(const KeyValues& items, const std::string& where,
                          const KeyLocator& locate) {
  try {
    return model_from_rpc_metadata(items, where);
  } catch (const Error& e) {
    const std::string prefix = where + ", key ";
    if (e.where().compare(0, prefix.size(), prefix) != 0) throw;
    const std::string rpc_key = e.where().substr(prefix.size());
    const std::string location = locate ? locate(rpc_key) : std::string();
    if (location.empty()) throw;
    std::string message = e.what();
    const std::string head = e.where() + ": ";
    if (message.compare(0, head.size(), head) == 0) message = message.substr(head.size());
    throw Error(where + ", " + location, message);
  }
}

}  // namespace rfm::detail
