// DigitalGlobe XML: the RPB-in-XML reader and the rigorous (ephemeris,
// attitude, camera) reader on the same bytes.
#include "formats/dg_xml_rpc_format.hpp"
#include "formats/json_model_format.hpp"
#include "fuzz_support.hpp"
#include "sensors/readers/dg_xml_sensor_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rfm::fuzz::check_via(
      data, size, [](const std::string& t) { return rfm::parse_dg_xml_rpc(t, "fuzz.XML"); },
      rfm::format_json_model,
      [](const std::string& j) { return rfm::parse_json_model(j, "fuzz.json"); });
  const std::string text(reinterpret_cast<const char*>(data), size);
  rfm::fuzz::only_rfm_errors([&] { rfm::parse_dg_xml_sensor_model(text, "fuzz.XML"); });
  return 0;
}
