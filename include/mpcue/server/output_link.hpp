#pragma once
// Where `mpcue serve` sends its output packets: an unbound UDP socket and the platform
// controller's address. A send that fails is counted with its reason, never retried or thrown:
// the next tick sends a newer command anyway, and the status line shows the errors (a
// destination no packet reaches is an error of the loop, not of one send).

#include <cstdint>
#include <span>

#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {

/// Output packets since start.
struct OutputCounters {
  std::uint64_t packets_sent = 0;
  std::uint64_t send_errors = 0;  ///< sends that failed
  int last_send_error = 0;        ///< the errno of the last one
};

class OutputLink {
 public:
  /// Set-up: throws std::runtime_error when no socket can be opened.
  explicit OutputLink(const UdpEndpoint& destination);

  /// One packet to the destination, counted. Real-time: no allocation, no exceptions.
  void send(std::span<const std::uint8_t> packet) noexcept;

  [[nodiscard]] const OutputCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const UdpEndpoint& destination() const noexcept { return destination_; }

 private:
  UdpSocket socket_;
  UdpEndpoint destination_;
  OutputCounters counters_;
};

}  // namespace mpcue
