// The serve loop's UDP links over loopback: telemetry from the accepted sender only reaches the
// MotionServer (an oversized datagram as "too long"), one tick's control datagrams give the
// command that wins (a stop), foreign senders are refused and the time budget ends the read,
// and every output send is counted with the errno of a failure.
#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <optional>
#include <string_view>
#include <vector>

#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/server/control_port.hpp"
#include "mpcue/server/motion_server.hpp"
#include "mpcue/server/output_link.hpp"
#include "mpcue/server/telemetry_input.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {
namespace {

constexpr UdpEndpoint kAnyLoopbackPort{kLoopbackAddress, 0};

std::span<const std::uint8_t> bytes_of(std::string_view text) {
  return {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()};
}

MotionServer washout_server() {
  return MotionServer(default_configuration(), "washout",
                      resolve_platform_description("generic-mid"), ServerSettings{});
}

std::array<std::uint8_t, native::kInputPacketSize> input_packet(std::uint32_t sequence) {
  native::InputPacket in;
  in.sequence = sequence;
  in.sample.t = 0.01 * sequence;
  in.sample.specific_force = {0.0, 0.0, kGravity};
  std::array<std::uint8_t, native::kInputPacketSize> bytes{};
  native::encode_input(in, bytes);
  return bytes;
}

TEST(TelemetryInput, HandsOverOnlyTheAcceptedSendersDatagrams) {
  const UdpSocket simulator;
  for (const std::uint32_t source : {0x7f000002u, kLoopbackAddress}) {
    MotionServer server = washout_server();
    TelemetryInput input(kAnyLoopbackPort, source);
    for (std::uint32_t k = 1; k <= 3; ++k)
      ASSERT_EQ(simulator.send(input_packet(k), input.local_endpoint()), 0);
    const std::vector<std::uint8_t> oversized(3000, 0);
    ASSERT_EQ(simulator.send(oversized, input.local_endpoint()), 0);
    // Loopback delivers at the send; read all four.
    const std::size_t handed = input.read_into(server);
    if (source == kLoopbackAddress) {
      EXPECT_EQ(handed, 4u);
      EXPECT_EQ(server.counters().decode.accepted(), 3u);
      EXPECT_EQ(server.counters().decode[DecodeStatus::kTooLong], 1u);
    } else {  // the simulator sends from 127.0.0.1: not the accepted 127.0.0.2
      EXPECT_EQ(handed, 0u);
      EXPECT_EQ(server.counters().decode.accepted() + server.counters().decode.rejected(), 0u);
    }
    EXPECT_EQ(input.read_into(server), 0u);  // nothing left
  }
}

TEST(ControlPort, OneTicksCommandsGiveTheStopAndTheQuit) {
  ControlPort port(kAnyLoopbackPort, {});
  const UdpSocket operator_socket;
  for (const char* text : {"resume", "stop\n", "park", "quit", "junk", "resume"})
    ASSERT_EQ(operator_socket.send(bytes_of(text), port.local_endpoint()), 0);
  const ControlRequest request = port.read(1e300);
  EXPECT_EQ(request.motion, ControlCommand::kEmergencyStop);
  EXPECT_TRUE(request.quit);
  EXPECT_EQ(port.counters().accepted, 5u);
  EXPECT_EQ(port.counters().ignored, 1u);
  EXPECT_EQ(port.counters().refused, 0u);
  const ControlRequest quiet = port.read(1e300);  // the next tick: nothing new
  EXPECT_EQ(quiet.motion, ControlCommand::kNone);
  EXPECT_FALSE(quiet.quit);
}

TEST(ControlPort, CommandsFromAnAddressNotAllowedAreRefused) {
  std::optional<UdpSocket> foreign;
  try {
    foreign.emplace(UdpEndpoint{0x7f000002, 0});  // 127.0.0.2: another host on loopback
  } catch (const std::exception& e) {
    GTEST_SKIP() << e.what();
  }
  ControlPort closed(kAnyLoopbackPort, {});
  ASSERT_EQ(foreign->send(bytes_of("stop"), closed.local_endpoint()), 0);
  EXPECT_EQ(closed.read(1e300).motion, ControlCommand::kNone);
  EXPECT_EQ(closed.counters().refused, 1u);
  EXPECT_EQ(closed.counters().accepted, 0u);
  const std::array<std::uint32_t, 1> allowed{0x7f000002};
  ControlPort open(kAnyLoopbackPort, allowed);
  ASSERT_EQ(foreign->send(bytes_of("stop"), open.local_endpoint()), 0);
  EXPECT_EQ(open.read(1e300).motion, ControlCommand::kEmergencyStop);
  EXPECT_EQ(open.counters().accepted, 1u);
}

TEST(ControlPort, ABudgetAlreadySpentEndsTheReadAfterOneBlock) {
  ControlPort port(kAnyLoopbackPort, {});
  const UdpSocket flood;
  for (int i = 0; i < 200; ++i) ASSERT_EQ(flood.send(bytes_of("junk"), port.local_endpoint()), 0);
  // The clock is looked at every 64 datagrams: with the budget over, 63 are read.
  (void)port.read(0.0);
  EXPECT_EQ(port.counters().ignored, 63u);
  (void)port.read(1e300);
  EXPECT_EQ(port.counters().ignored, 200u);
}

TEST(OutputLink, CountsEverySendAndTheReasonOfAFailure) {
  const UdpSocket controller(kAnyLoopbackPort);
  OutputLink link(controller.local_endpoint());
  const std::array<std::uint8_t, native::kOutputPacketSize> packet{};
  link.send(packet);
  link.send(packet);
  EXPECT_EQ(link.counters().packets_sent, 2u);
  EXPECT_EQ(link.counters().send_errors, 0u);
  std::array<std::uint8_t, 512> buffer{};
  EXPECT_EQ(controller.receive(buffer).size, packet.size());
  // Broadcast without permission: every send fails with EACCES.
  OutputLink nowhere(UdpEndpoint{0xffffffff, 5602});
  nowhere.send(packet);
  EXPECT_EQ(nowhere.counters().packets_sent, 0u);
  EXPECT_EQ(nowhere.counters().send_errors, 1u);
  EXPECT_EQ(nowhere.counters().last_send_error, EACCES);
}

}  // namespace
}  // namespace mpcue
