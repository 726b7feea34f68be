#pragma once
// Where `mpcue serve` takes the simulator's telemetry in: a bound UDP socket, read empty at
// every control tick (bounded), every datagram from the accepted sender handed to the
// MotionServer, which decodes, counts and anti-alias filters them. Only the loop's I/O is here;
// what a datagram means is MotionServer's business.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "mpcue/server/motion_server.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {

class TelemetryInput {
 public:
  /// Datagrams read per tick at most: bounds the tick's time against a flood (a sender at
  /// 1 kHz sends 10 per 100 Hz tick).
  static constexpr int kMaxDatagramsPerTick = 256;

  /// Set-up: binds `listen`; with `source`, datagrams from any other address are dropped
  /// unread (`--source`). Throws std::runtime_error naming the address.
  explicit TelemetryInput(const UdpEndpoint& listen,
                          std::optional<std::uint32_t> source = std::nullopt);

  /// Every waiting datagram (at most kMaxDatagramsPerTick) into server.receive; returns how many
  /// were handed over. A datagram longer than the buffer arrives cut to its 2048 bytes, still
  /// "too long" for every format. Real-time: no allocation, no exceptions.
  std::size_t read_into(MotionServer& server) noexcept;
  /// Where it is bound (the port the system picked, for port 0).
  [[nodiscard]] UdpEndpoint local_endpoint() const noexcept { return socket_.local_endpoint(); }

 private:
  UdpSocket socket_;
  std::optional<std::uint32_t> source_;
  std::array<std::uint8_t, 2048> buffer_{};
};

}  // namespace mpcue
