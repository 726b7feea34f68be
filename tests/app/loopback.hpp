#pragma once
// UDP on the loopback interface for the tests that play simulator and platform controller
// around a running `mpcue serve`.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <span>
#include <string_view>

namespace mpcue::loopback {

/// A non-blocking UDP socket, bound to 127.0.0.1:port when port > 0 (-1 if that fails), with a
/// receive buffer large enough that a test thread descheduled for a while loses nothing.
inline int udp_socket(int port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  const int buffer = 4 << 20;
  (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  if (port > 0) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      close(fd);
      return -1;
    }
  }
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
  return fd;
}

/// A non-blocking UDP socket bound to `address` (a loopback address such as 127.0.0.2, to play
/// a sender on another host) and an ephemeral port; -1 if that fails.
inline int udp_socket_from(const char* address) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (inet_pton(AF_INET, address, &a.sin_addr) != 1 ||
      bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
  return fd;
}

/// One datagram from `fd` to 127.0.0.1:port.
inline void send_to(int fd, int port, std::span<const std::uint8_t> bytes) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  (void)sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
}

/// One text datagram from `fd` to 127.0.0.1:port.
inline void send_text(int fd, int port, std::string_view text) {
  send_to(fd, port,
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                        text.size()));
}

/// One text datagram (a control command) to 127.0.0.1:port, from a socket of its own.
inline void send_text(int port, std::string_view text) {
  const int fd = udp_socket(0);
  send_to(fd, port,
          std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                        text.size()));
  close(fd);
}

}  // namespace mpcue::loopback
