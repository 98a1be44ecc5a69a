#include "formats/rpc_txt_format.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rfm::fuzz::check(
      data, size, [](const std::string& t) { return rfm::parse_rpc_txt(t, "fuzz_RPC.TXT"); },
      rfm::format_rpc_txt);
  return 0;
}
