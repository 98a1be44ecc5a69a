#include "rfm/version.hpp"

namespace rfm {

const char* library_version() noexcept {
  return RFM_VERSION_STRING;
}

}  // namespace rfm
