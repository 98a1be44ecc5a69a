// DIMAP XML: the RPC reader (v1, v2, v3 flavours) and the SPOT 5 (v1),
// Pleiades/SPOT 6-7 (v2) and DIMAP v2 sensor-data readers on the same bytes.
#include "formats/dimap_rpc_format.hpp"
#include "formats/json_model_format.hpp"
#include "fuzz_support.hpp"
#include "sensors/readers/dimap_v2_sensor_model.hpp"
#include "sensors/readers/phr_dimap_sensor_model.hpp"
#include "sensors/readers/spot_dimap_sensor_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rfm::fuzz::check_via(
      data, size, [](const std::string& t) { return rfm::parse_dimap_rpc(t, "fuzz.XML").model; },
      rfm::format_json_model,
      [](const std::string& j) { return rfm::parse_json_model(j, "fuzz.json"); });
  const std::string text(reinterpret_cast<const char*>(data), size);
  rfm::fuzz::only_rfm_errors([&] { rfm::parse_spot5_dimap_sensor_data(text, "fuzz.XML"); });
  rfm::fuzz::only_rfm_errors([&] { rfm::parse_phr_dimap_sensor_data(text, "fuzz.XML"); });
  rfm::fuzz::only_rfm_errors([&] { rfm::parse_dimap_v2_sensor_data(text, "fuzz.XML"); });
  return 0;
}
