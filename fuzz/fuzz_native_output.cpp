// libFuzzer target: native::decode_output on arbitrary bytes; an accepted packet must re-encode
// to the same bytes except the reserved ones (the codec is exact for every finite value).

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "mpcue/telemetry/native_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mpcue::native;
  OutputPacket p;
  p.sequence = 0xDEADBEEF;
  const mpcue::DecodeStatus status = decode_output(std::span(data, size), p);
  if (status != mpcue::DecodeStatus::kOk) {
    if (p.sequence != 0xDEADBEEF) std::abort();
    return 0;
  }
  std::array<std::uint8_t, kOutputPacketSize> again{};
  encode_output(p, again);
  std::array<std::uint8_t, kOutputPacketSize> original{};
  std::memcpy(original.data(), data, size);
  for (std::size_t i = kOutReserved; i < kOutReserved + 3; ++i) original[i] = 0;
  if (original != again) std::abort();
  return 0;
}
