#pragma once
// One IPv4 UDP socket: what `mpcue serve` receives telemetry and control datagrams on and sends
// output packets from, and what the example client and the tests play simulator and platform
// controller with. Written once here so that every user binds, receives and reports errors the
// same way.
//
// Always non-blocking: a receive with nothing waiting returns at once, so a real-time tick can
// read "everything waiting" without a clock of its own. receive() and send() are called every
// tick: they allocate nothing and throw nothing (a status and the errno instead). Construction
// and the address parsers are set-up: they may allocate and throw, with one line naming the
// address.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace mpcue {

/// An IPv4 address and UDP port, both in host byte order (127.0.0.1 is 0x7f000001).
struct UdpEndpoint {
  std::uint32_t address = 0;
  std::uint16_t port = 0;
  bool operator==(const UdpEndpoint&) const = default;
};

inline constexpr std::uint32_t kLoopbackAddress = 0x7f000001;  ///< 127.0.0.1

/// "a.b.c.d" (an IPv4 dotted quad) or "localhost" -> address. Throws std::invalid_argument
/// ("not an IPv4 address: 'HOST'").
[[nodiscard]] std::uint32_t parse_ipv4_address(std::string_view host);

/// "HOST:PORT", HOST as parse_ipv4_address, PORT in [1, 65535]. Throws std::invalid_argument
/// with a one-line message quoting the text.
[[nodiscard]] UdpEndpoint parse_udp_endpoint(std::string_view text);

/// "a.b.c.d:port", for messages.
[[nodiscard]] std::string to_string(const UdpEndpoint& endpoint);

/// What one UdpSocket::receive found.
struct UdpReceipt {
  enum class Status : std::uint8_t {
    kDatagram,        ///< one datagram, in the buffer
    kNothingPending,  ///< nothing waiting (the socket is non-blocking)
    kError,           ///< the receive failed: `error` says why
  };
  Status status = Status::kNothingPending;
  /// Bytes in the buffer: a datagram longer than the buffer is cut to the buffer's size (and
  /// `truncated`), so that it is still "too long" for any decoder whose packet is shorter.
  std::size_t size = 0;
  bool truncated = false;
  UdpEndpoint from;  ///< the sender (kDatagram only)
  int error = 0;     ///< the errno (kError only)

  [[nodiscard]] bool has_datagram() const noexcept { return status == Status::kDatagram; }
};

/// An IPv4 UDP socket, non-blocking, optionally bound; closed on destruction. Move-only.
class UdpSocket {
 public:
  /// Unbound: sends from a port the system picks at the first send. Throws std::runtime_error
  /// (no socket could be created).
  UdpSocket();
  /// Bound to `local` (port 0: a port the system picks; local_endpoint() tells which). Throws
  /// std::runtime_error "cannot listen on HOST:PORT: <strerror>".
  explicit UdpSocket(const UdpEndpoint& local);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// One waiting datagram into `buffer`, or nothing pending, or an error. Real-time.
  [[nodiscard]] UdpReceipt receive(std::span<std::uint8_t> buffer) const noexcept;
  /// One datagram to `to`: 0 if it went out, else the errno (EACCES for a broadcast address
  /// without permission, ECONNREFUSED after an ICMP port unreachable, ...). Real-time.
  [[nodiscard]] int send(std::span<const std::uint8_t> bytes, const UdpEndpoint& to) const noexcept;

  /// Asks for a receive buffer of about `bytes` (the kernel caps it at net.core.rmem_max), so
  /// that a burst between two reads is not dropped; false if refused. Set-up.
  bool set_receive_buffer(int bytes) const noexcept;
  /// Blocks until a datagram is waiting or `timeout_ms` passed; true if one is. Not for a
  /// real-time loop (it waits): for clients and tests.
  [[nodiscard]] bool wait_readable(int timeout_ms) const noexcept;
  /// The address and port the socket is bound to (port 0 before it is bound or has sent).
  [[nodiscard]] UdpEndpoint local_endpoint() const noexcept;

 private:
  int fd_ = -1;
};

}  // namespace mpcue
