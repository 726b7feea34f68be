// `mpcue serve --controller-output` end to end (docs/controller-output.md): the frames a
// controller receives over UDP decode, with a decoder written here, to the legs of the output
// packets of the same tick within one count; a serial port whose controller goes away (a
// pseudo-terminal pair whose master is closed) stops the controller output, parks the platform
// and ends the run with an error.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_runner.hpp"
#include "app/loopback.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "support/native_packets.hpp"

namespace mpcue {
namespace {

using test_support::drain;
using test_support::left_turn_packet;

using loopback::send_to;
using loopback::udp_socket;

// A receiver on 127.0.0.1 at a port the system picks.
UdpSocket receiver() {
  UdpSocket s(UdpEndpoint{kLoopbackAddress, 0});
  (void)s.set_receive_buffer(4 << 20);
  return s;
}

// A port the system had free a moment ago (the server binds it itself).
int free_port() {
  const UdpSocket s(UdpEndpoint{kLoopbackAddress, 0});
  return s.local_endpoint().port;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path p = cli_test::fresh_dir("controller_", name);
  std::filesystem::create_directories(p);
  const std::filesystem::path f = p / "controller.toml";
  std::ofstream(f) << text;
  return f;
}

TEST(ServeController, FramesOverUdpDecodeToTheLegsOfTheSameTickWithinOneCount) {
  const UdpSocket native_receiver = receiver();
  const UdpSocket controller_receiver = receiver();
  const int telemetry_port = free_port();
  const std::filesystem::path file = write_file(
      "udp", fmt::format("frame = '#{{seq}};{{leg1:0:4095}};{{leg2:0:4095}};{{leg3:0:4095}};"
                         "{{leg4:0:4095}};{{leg5:0:4095}};{{leg6:0:4095}}\\n'\n"
                         "transport = 'udp'\naddress = '127.0.0.1:{}'\n",
                         controller_receiver.local_endpoint().port));
  const UdpSocket sender = udp_socket(0);
  std::vector<native::OutputPacket> outputs;
  std::map<long, std::array<long, kLegs>> frames;  // by the frame's sequence number
  const auto read_frames = [&] {
    std::array<std::uint8_t, 512> buf{};
    for (UdpReceipt r; (r = controller_receiver.receive(buf)).has_datagram();) {
      const std::string line(reinterpret_cast<const char*>(buf.data()), r.size);
      long seq = 0;
      std::array<long, kLegs> legs{};
      ASSERT_EQ(std::sscanf(line.c_str(), "#%ld;%ld;%ld;%ld;%ld;%ld;%ld", &seq, &legs[0], &legs[1],
                            &legs[2], &legs[3], &legs[4], &legs[5]),
                7)
          << line;
      ASSERT_EQ(line.back(), '\n');
      frames[seq] = legs;
    }
  };
  {
    const cli_test::BackgroundCommand server(fmt::format(
        "{} serve --listen 127.0.0.1:{} --send {} --algorithm washout --platform generic-hexapod "
        "--duration 4 --quiet --controller-output {}",
        MPCUE_CLI_PATH, telemetry_port, to_string(native_receiver.local_endpoint()),
        file.string()));
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 350 && !server.done(); ++k) {
      send_to(sender, telemetry_port, left_turn_packet(k));
      drain(native_receiver, outputs);
      read_frames();
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10 * (k + 1)));
    }
    while (!server.done()) {
      drain(native_receiver, outputs);
      read_frames();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    drain(native_receiver, outputs);
    read_frames();
    EXPECT_EQ(server.exit_code(), 0) << server.output();
  }
  const HexapodGeometry hexapod = *resolve_platform_description("generic-hexapod").hexapod;
  ASSERT_GT(outputs.size(), 300u);
  std::size_t matched = 0, moving = 0;
  for (const native::OutputPacket& p : outputs) {
    // One frame a tick: frame k (from 0) is the tick of output packet k + 1.
    const auto f = frames.find(static_cast<long>(p.sequence) - 1);
    if (f == frames.end()) continue;
    ++matched;
    for (int i = 0; i < kLegs; ++i) {
      const ActuatorLimits& l = hexapod.actuators[static_cast<std::size_t>(i)];
      const double leg =
          l.min_length + static_cast<double>(f->second[static_cast<std::size_t>(i)]) / 4095.0 *
                             (l.max_length - l.min_length);
      EXPECT_NEAR(leg, p.leg_lengths[static_cast<std::size_t>(i)],
                  (l.max_length - l.min_length) / 4095.0)
          << "packet " << p.sequence << " leg " << i + 1;
    }
    moving += f->second != frames.begin()->second ? 1 : 0;
  }
  EXPECT_GT(matched, outputs.size() * 9 / 10) << "frames lost on loopback";
  EXPECT_GT(moving, 100u) << "the legs moved (start ramp, cueing, park)";
}

TEST(ServeController, ASerialErrorParksThePlatformStopsTheFramesAndEndsWithAnError) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  // Not inherited by the server (or its shell): closing it here must unplug the controller.
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  const std::string slave = ::ptsname(master);
  const std::filesystem::path file =
      write_file("serial", fmt::format("preset = 'smc3'\ndevice = '{}'\n", slave));
  const UdpSocket native_receiver = receiver();
  const int telemetry_port = free_port(), control_port = free_port();
  const UdpSocket sender = udp_socket(0);
  std::vector<native::OutputPacket> outputs;
  std::size_t bytes_before_close = 0;
  double t_close = -1.0;
  int quit_sent = 0;
  std::string output;
  {
    const cli_test::BackgroundCommand server(fmt::format(
        "{} serve --listen 127.0.0.1:{} --send {} --control 127.0.0.1:{} --algorithm washout "
        "--platform generic-hexapod --duration 30 --quiet --controller-output {}",
        MPCUE_CLI_PATH, telemetry_port, to_string(native_receiver.local_endpoint()), control_port,
        file.string()));
    const auto t0 = std::chrono::steady_clock::now();
    std::array<std::uint8_t, 4096> buf{};
    for (int k = 0; !server.done(); ++k) {
      send_to(sender, telemetry_port,
              left_turn_packet(k));  // telemetry all along: only the error parks
      drain(native_receiver, outputs);
      if (t_close < 0.0) {
        for (ssize_t r; (r = ::read(master, buf.data(), buf.size())) > 0;)
          bytes_before_close += static_cast<std::size_t>(r);
        if (!outputs.empty() && outputs.back().state == MotionState::kCueing) {
          t_close = outputs.back().t;
          ::close(master);  // the controller is unplugged
        }
      } else if (!outputs.empty() && outputs.back().state == MotionState::kParked &&
                 quit_sent < 3) {
        loopback::send_text(control_port, "quit");
        ++quit_sent;
      }
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10 * (k + 1)));
      if (k > 4000) break;  // 40 s: the assertions below say what did not happen
    }
    while (!server.done()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    drain(native_receiver, outputs);
    output = server.output();
    EXPECT_NE(server.exit_code(), 0) << output;
  }
  ASSERT_GT(t_close, 0.0) << "never cueing: " << output;
  EXPECT_GT(bytes_before_close, 0u);
  EXPECT_NE(output.find("controller output stopped after a serial error (Input/output error)"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("the platform was parked"), std::string::npos) << output;
  // Within a few ticks of the close the platform parks, and never cues again although the
  // telemetry kept coming.
  bool parking = false;
  for (const native::OutputPacket& p : outputs) {
    if (p.t <= t_close) continue;
    if (p.state == MotionState::kParking || p.state == MotionState::kParked) {
      if (!parking) {
        EXPECT_LT(p.t - t_close, 0.3) << "parked late";
      }
      parking = true;
    } else {
      EXPECT_FALSE(parking) << "cueing again at t = " << p.t;
    }
  }
  EXPECT_TRUE(parking);
  EXPECT_EQ(outputs.back().state, MotionState::kParked);
}

}  // namespace
}  // namespace mpcue
