// The rigorous-model JSON (frame cameras, pushbrooms, DLT, location grids).
#include "fuzz_support.hpp"
#include "rfm/sensors/readers/rigorous_model_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rfm::fuzz::only_rfm_errors([&] { rfm::parse_rigorous_model(text, "fuzz.json"); });
  return 0;
}
