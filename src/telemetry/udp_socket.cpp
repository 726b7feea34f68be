#include "mpcue/telemetry/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace mpcue {
namespace {

sockaddr_in to_sockaddr(const UdpEndpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  a.sin_addr.s_addr = htonl(e.address);
  return a;
}

UdpEndpoint from_sockaddr(const sockaddr_in& a) noexcept {
  return {ntohl(a.sin_addr.s_addr), ntohs(a.sin_port)};
}

// A new non-blocking datagram socket (set-up: throws).
int open_socket() {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0)
    throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  const int flags = fcntl(fd, F_GETFL, 0);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int err = errno;
    close(fd);
    throw std::runtime_error(std::string("cannot make a UDP socket non-blocking: ") +
                             std::strerror(err));
  }
  return fd;
}

}  // namespace

std::uint32_t parse_ipv4_address(std::string_view host) {
  const std::string text = host == "localhost" ? std::string("127.0.0.1") : std::string(host);
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1)
    throw std::invalid_argument("not an IPv4 address: '" + std::string(host) + "'");
  return ntohl(a.s_addr);
}

UdpEndpoint parse_udp_endpoint(std::string_view text) {
  std::string quoted = "'";  // appended, not "'" + ...: GCC 12 reports a false -Wrestrict
  quoted.append(text).push_back('\'');
  const auto colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("expected HOST:PORT, got " + quoted);
  const std::string_view digits = text.substr(colon + 1);
  long port = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (ec == std::errc::result_out_of_range)
    throw std::invalid_argument("port out of range in " + quoted);
  if (ec != std::errc{} || end != digits.data() + digits.size())
    throw std::invalid_argument("bad port in " + quoted);
  if (port < 1 || port > 65535) throw std::invalid_argument("port out of range in " + quoted);
  return {parse_ipv4_address(text.substr(0, colon)), static_cast<std::uint16_t>(port)};
}

std::string to_string(const UdpEndpoint& e) {
  std::string text;
  for (int shift = 24; shift >= 0; shift -= 8) {
    text += std::to_string((e.address >> shift) & 0xffu);
    text += shift > 0 ? '.' : ':';
  }
  return text += std::to_string(e.port);
}

UdpSocket::UdpSocket() : fd_(open_socket()) {}

UdpSocket::UdpSocket(const UdpEndpoint& local) : fd_(open_socket()) {
  const sockaddr_in a = to_sockaddr(local);
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    close(fd_);
    throw std::runtime_error("cannot listen on " + to_string(local) + ": " + std::strerror(err));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

UdpReceipt UdpSocket::receive(std::span<std::uint8_t> buffer) const noexcept {
  UdpReceipt r;
  sockaddr_in from{};
  socklen_t length = sizeof from;
  // MSG_TRUNC: the datagram's own length even when it does not fit, so truncation is known.
  const ssize_t n = recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                             reinterpret_cast<sockaddr*>(&from), &length);
  if (n < 0) {
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK) return r;
    r.status = UdpReceipt::Status::kError;
    r.error = err;
    return r;
  }
  const auto full = static_cast<std::size_t>(n);
  r.status = UdpReceipt::Status::kDatagram;
  r.truncated = full > buffer.size();
  r.size = r.truncated ? buffer.size() : full;
  r.from = from_sockaddr(from);
  return r;
}

int UdpSocket::send(std::span<const std::uint8_t> bytes, const UdpEndpoint& to) const noexcept {
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n =
      sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n < 0 ? errno : 0;
}

bool UdpSocket::set_receive_buffer(int bytes) const noexcept {
  return setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) == 0;
}

bool UdpSocket::wait_readable(int timeout_ms) const noexcept {
  pollfd p{fd_, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

UdpEndpoint UdpSocket::local_endpoint() const noexcept {
  sockaddr_in a{};
  socklen_t length = sizeof a;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length) != 0) return {};
  return from_sockaddr(a);
}

}  // namespace mpcue
