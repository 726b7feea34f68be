#pragma once
// Native protocol datagrams as a simulator sends them and a platform controller reads them, for
// the tests that drive `mpcue serve` or its core: encoded with the protocol's own encoder (the
// decoder's tests check the layout against docs/protocol.md independently).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/udp_socket.hpp"
#include "mpcue/types.hpp"

namespace mpcue::test_support {

/// A version 1 input datagram of `sample` with `sequence`.
inline std::array<std::uint8_t, native::kInputPacketSize> input_packet(
    std::uint32_t sequence, const VehicleSample& sample) {
  std::array<std::uint8_t, native::kInputPacketSize> bytes{};
  native::encode_input({sequence, sample}, bytes);
  return bytes;
}

/// A steady left turn at 20 m/s with `lateral` m/s^2 (and the yaw rate lateral / 20) at time t.
inline VehicleSample turning_left(double t, double lateral = 3.0) {
  VehicleSample v;
  v.t = t;
  v.velocity = {20.0, 0.0, 0.0};
  v.specific_force = {0.0, lateral, kGravity};
  v.angular_velocity = {0.0, 0.0, lateral / 20.0};
  return v;
}

/// Tick k (100 Hz) of that turn at 3 m/s^2 as a datagram, sequence k + 1.
inline std::array<std::uint8_t, native::kInputPacketSize> left_turn_packet(int k) {
  return input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k));
}

/// Every output packet waiting on the (non-blocking) receiver, decoded, appended to `outputs`.
inline void drain(const UdpSocket& receiver, std::vector<native::OutputPacket>& outputs) {
  std::array<std::uint8_t, 512> buf{};
  for (UdpReceipt r; (r = receiver.receive(buf)).has_datagram();) {
    native::OutputPacket p;
    if (native::decode_output(std::span<const std::uint8_t>(buf.data(), r.size), p) ==
        DecodeStatus::kOk)
      outputs.push_back(p);
  }
}

}  // namespace mpcue::test_support
