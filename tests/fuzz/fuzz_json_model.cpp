#include "formats/json_model_format.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rfm::fuzz::check(
      data, size, [](const std::string& t) { return rfm::parse_json_model(t, "fuzz.json"); },
      rfm::format_json_model);
  return 0;
}
