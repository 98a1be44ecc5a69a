#include "formats/rpb_format.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rfm::fuzz::check(
      data, size, [](const std::string& t) { return rfm::parse_rpb(t, "fuzz.RPB"); },
      rfm::format_rpb);
  return 0;
}
