// The native packets over real UDP on the loopback interface: one packet per datagram, the
// datagram sizes of docs/protocol.md, and nothing lost in the byte order on the way.

#include <gtest/gtest.h>

#include <array>

#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {
namespace {

TEST(NativeUdp, InputAndOutputPacketsCrossTheLoopback) {
  // Bound on loopback ports the system picks.
  const UdpSocket simulator(UdpEndpoint{kLoopbackAddress, 0}),
      server(UdpEndpoint{kLoopbackAddress, 0});
  const UdpEndpoint to_server = server.local_endpoint(), to_simulator = simulator.local_endpoint();
  const auto adapter = make_telemetry_adapter("mpcue");
  for (std::uint32_t k = 0; k < 50; ++k) {
    native::InputPacket in;
    in.sequence = 1000 + k;
    in.sample.t = 0.01 * k;
    in.sample.specific_force = {0.5 * k, -1.0, kGravity};
    std::array<std::uint8_t, native::kInputPacketSize> bytes{};
    native::encode_input(in, bytes);
    ASSERT_EQ(simulator.send(bytes, to_server), 0);

    ASSERT_TRUE(server.wait_readable(1000));
    std::array<std::uint8_t, 1500> datagram{};
    const UdpReceipt n = server.receive(datagram);
    ASSERT_TRUE(n.has_datagram());
    ASSERT_EQ(n.size, 144u);
    EXPECT_EQ(n.from, to_simulator);
    TelemetrySample s;
    const DecodeStatus status = adapter->decode(std::span(datagram.data(), n.size), s);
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
    ASSERT_EQ(server.send(reply, n.from), 0);
    ASSERT_TRUE(simulator.wait_readable(1000));
    const UdpReceipt m = simulator.receive(datagram);
    ASSERT_TRUE(m.has_datagram());
    ASSERT_EQ(m.size, 216u);
    native::OutputPacket out;
    ASSERT_EQ(native::decode_output(std::span(datagram.data(), m.size), out), DecodeStatus::kOk);
    EXPECT_EQ(out.sequence, k);
    EXPECT_EQ(out.pose.axes[1].position, -0.01 * k);
    EXPECT_EQ(out.state, MotionState::kCueing);
  }
}

}  // namespace
}  // namespace mpcue
