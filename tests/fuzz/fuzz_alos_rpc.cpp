#include "formats/alos_rpc_format.hpp"
#include "formats/rpc_txt_format.hpp"
#include "fuzz_support.hpp"

// ALOS has no writer: a parsed model is checked through the RPC text writer
// and reader instead, which must accept whatever the ALOS reader accepts.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rfm::RfmModel model;
  try {
    model = rfm::parse_alos_rpc(text, "RPC-fuzz.txt");
  } catch (const rfm::Error&) {
    return 0;
  }
  const rfm::RfmModel back = rfm::parse_rpc_txt(rfm::format_rpc_txt(model), "fuzz_RPC.TXT");
  if (!rfm::fuzz::same_numbers(model, back)) std::abort();
  return 0;
}
