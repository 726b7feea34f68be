#pragma once
// The body shared by the libFuzzer targets of the telemetry decoders (fuzz_<format>.cpp, one per
// format's decoder, a TelemetryDecoder; docs/protocol.md, "Bad input and fuzzing").
// Aborts if an accepted sample is outside the documented bounds (check_sample) or a rejection
// touched the output; ASan/UBSan catch every out-of-bounds read.

#include <cstdint>
#include <cstdlib>
#include <span>

#include "mpcue/telemetry/telemetry_adapter.hpp"

namespace mpcue::fuzz {

inline int fuzz_telemetry_decoder(TelemetryDecoder decode, const std::uint8_t* data,
                                  std::size_t size) {
  TelemetrySample s;
  s.vehicle.t = -12345.0;
  const DecodeStatus status = decode(std::span(data, size), s);
  if (status == DecodeStatus::kOk) {
    if (check_sample(s.vehicle) != DecodeStatus::kOk) std::abort();
  } else if (s.vehicle.t != -12345.0) {
    std::abort();
  }
  return 0;
}

}  // namespace mpcue::fuzz
