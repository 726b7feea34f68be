// The native packets over real UDP on the loopback interface: one packet per datagram, the
// datagram sizes of docs/protocol.md, and nothing lost in the byte order on the way.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>

#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"

namespace mpcue {
namespace {

// A bound loopback socket on a port the system picks.
struct Socket {
  int fd = socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  Socket() {
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof address;
    if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
        getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
      fd = -1;
    }
  }
  ~Socket() {
    if (fd >= 0) close(fd);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
};

TEST(NativeUdp, InputAndOutputPacketsCrossTheLoopback) {
  Socket simulator, server;
  ASSERT_GE(simulator.fd, 0);
  ASSERT_GE(server.fd, 0);
  const auto adapter = make_telemetry_adapter("mpcue");
  for (std::uint32_t k = 0; k < 50; ++k) {
    native::InputPacket in;
    in.sequence = 1000 + k;
    in.sample.t = 0.01 * k;
    in.sample.specific_force = {0.5 * k, -1.0, kGravity};
    std::array<std::uint8_t, native::kInputPacketSize> bytes{};
    native::encode_input(in, bytes);
    ASSERT_EQ(sendto(simulator.fd, bytes.data(), bytes.size(), 0,
                     reinterpret_cast<const sockaddr*>(&server.address), sizeof server.address),
              144);

    pollfd ready{server.fd, POLLIN, 0};
    ASSERT_EQ(poll(&ready, 1, 1000), 1);
    std::array<std::uint8_t, 1500> datagram{};
    const ssize_t n = recv(server.fd, datagram.data(), datagram.size(), 0);
    ASSERT_EQ(n, 144);
    TelemetrySample s;
    const DecodeStatus status =
        adapter->decode(std::span(datagram.data(), static_cast<std::size_t>(n)), s);
    ASSERT_EQ(status, DecodeStatus::kOk);
    EXPECT_EQ(s.sequence, 1000 + k);
    EXPECT_EQ(s.vehicle.specific_force.x(), 0.5 * k);

    // The reply: the platform's command for this tick.
    ActuatorCommand command;
    command.pose.axes[1].position = -0.01 * k;
    for (auto& leg : command.legs) leg.length = 1.0;
    std::array<std::uint8_t, native::kOutputPacketSize> reply{};
    native::encode_output(native::make_output(k, s.vehicle.t, command, MotionState::kCueing, 0),
                          reply);
    ASSERT_EQ(
        sendto(server.fd, reply.data(), reply.size(), 0,
               reinterpret_cast<const sockaddr*>(&simulator.address), sizeof simulator.address),
        216);
    ASSERT_EQ(poll(&(ready = {simulator.fd, POLLIN, 0}), 1, 1000), 1);
    const ssize_t m = recv(simulator.fd, datagram.data(), datagram.size(), 0);
    native::OutputPacket out;
    ASSERT_EQ(native::decode_output(std::span(datagram.data(), static_cast<std::size_t>(m)), out),
              DecodeStatus::kOk);
    EXPECT_EQ(out.sequence, k);
    EXPECT_EQ(out.pose.axes[1].position, -0.01 * k);
    EXPECT_EQ(out.state, MotionState::kCueing);
  }
}

}  // namespace
}  // namespace mpcue
