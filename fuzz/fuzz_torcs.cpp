// libFuzzer target: decode_torcs_telemetry on arbitrary bytes (the checks:
// telemetry_fuzz_target.hpp).

#include "mpcue/telemetry/torcs.hpp"
#include "telemetry_fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return mpcue::fuzz::fuzz_telemetry_decoder(mpcue::decode_torcs_telemetry, data, size);
}
