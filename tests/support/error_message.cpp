#include "support/error_message.hpp"

#include "rfm/util/error.hpp"

namespace rfm::test {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no rfm::Error thrown)";
}

}  // namespace rfm::test
