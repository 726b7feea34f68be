#pragma once
// UDP on the loopback interface for the tests that play simulator and platform controller
// around a running `mpcue serve`: mpcue's own UdpSocket (non-blocking), bound or sending to
// 127.0.0.1.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string_view>

#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue::loopback {

/// 127.0.0.1:port.
inline UdpEndpoint at(int port) { return {kLoopbackAddress, static_cast<std::uint16_t>(port)}; }

/// A socket bound to 127.0.0.1:port when port > 0 (throws std::runtime_error naming the port if
/// that fails; unbound otherwise), with a receive buffer large enough that a test thread
/// descheduled for a while loses nothing.
inline UdpSocket udp_socket(int port) {
  UdpSocket s = port > 0 ? UdpSocket(at(port)) : UdpSocket();
  (void)s.set_receive_buffer(4 << 20);
  return s;
}

/// A socket bound to `address` (a loopback address such as 127.0.0.2, to play a sender on
/// another host) and an ephemeral port; nothing if that fails.
inline std::optional<UdpSocket> udp_socket_from(const char* address) {
  try {
    return UdpSocket(UdpEndpoint{parse_ipv4_address(address), 0});
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// One datagram from `socket` to 127.0.0.1:port (a failed send is the test's to notice).
inline void send_to(const UdpSocket& socket, int port, std::span<const std::uint8_t> bytes) {
  (void)socket.send(bytes, at(port));
}

/// One text datagram from `socket` to 127.0.0.1:port.
inline void send_text(const UdpSocket& socket, int port, std::string_view text) {
  send_to(socket, port,
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                        text.size()));
}

/// One text datagram (a control command) to 127.0.0.1:port, from a socket of its own.
inline void send_text(int port, std::string_view text) { send_text(UdpSocket(), port, text); }

}  // namespace mpcue::loopback
