#pragma once
// The output packet as a platform controller reads it: encoded to its bytes and decoded back,
// so a test checks what crosses the wire, not the server's in-memory struct.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "mpcue/telemetry/native_protocol.hpp"

namespace mpcue::test_support {

inline native::OutputPacket on_the_wire(const native::OutputPacket& out) {
  std::array<std::uint8_t, native::kOutputPacketSize> bytes{};
  native::encode_output(out, bytes);
  native::OutputPacket back;
  EXPECT_EQ(native::decode_output(bytes, back), DecodeStatus::kOk);
  return back;
}

}  // namespace mpcue::test_support
