#pragma once
// What every telemetry decoder produces from one datagram: the vehicle sample and, for formats
// that carry one, the sender's sequence number (docs/protocol.md, "Adapters").

#include <cstdint>

#include "mpcue/types.hpp"

namespace mpcue {

/// One decoded datagram.
struct TelemetrySample {
  VehicleSample vehicle;
  /// The sender's packet counter or clock, for dropping duplicate and out-of-order packets;
  /// meaningful only if has_sequence (formats without one: order by vehicle.t).
  std::uint32_t sequence = 0;
  bool has_sequence = false;
};

/// Serial-number order of 32-bit sequence numbers (RFC 1982): true if `candidate` comes after
/// `last`, across the wrap from 2^32 - 1 to 0 (a half-range jump counts as older). Equal is not
/// newer: a duplicate.
[[nodiscard]] constexpr bool sequence_is_newer(std::uint32_t candidate,
                                               std::uint32_t last) noexcept {
  const std::uint32_t ahead = candidate - last;  // modulo 2^32
  return ahead != 0 && ahead < 0x80000000u;
}

}  // namespace mpcue
