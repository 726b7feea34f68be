// libFuzzer target: decode_native_telemetry on arbitrary bytes (the checks:
// telemetry_fuzz_target.hpp).

#include "mpcue/telemetry/native_protocol.hpp"
#include "telemetry_fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mpcue::fuzz::fuzz_telemetry_decoder(mpcue::decode_native_telemetry, data, size);
}
