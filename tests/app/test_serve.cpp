// `mpcue serve` end to end over real UDP sockets on loopback: this test plays the simulator (a
// left turn at 100 Hz with lost, duplicated and garbage datagrams) and the platform controller
// (it receives the output packets). Checks: the rate, every output finite and inside the
// limits, the cue's sign, the status stream, and the clean park at the end; the live view's
// buttons (--http) against the real loop.
#include <unistd.h>

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "app/cli_runner.hpp"
#include "app/loopback.hpp"
#include "app/serve.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "support/native_packets.hpp"
// After Eigen: the resolver header cpp-httplib includes defines the macro `_res`, a parameter
// name in Eigen's products.
#include <httplib.h>

namespace mpcue {
namespace {

using test_support::drain;
using test_support::left_turn_packet;

using loopback::send_to;
using loopback::udp_socket;

std::size_t last_sequence_seen(const std::vector<native::OutputPacket>& outputs) {
  return outputs.empty() ? 0 : outputs.back().sequence;
}

// The server streams from its first tick, so its first output packet says it has bound its
// sockets: the MPC's set-up takes seconds under the sanitizers on a loaded machine, and
// telemetry sent before that would be lost.
bool wait_for_first_output(const UdpSocket& receiver, std::vector<native::OutputPacket>& outputs) {
  const auto ready_by = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (outputs.empty() && std::chrono::steady_clock::now() < ready_by) {
    drain(receiver, outputs);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return !outputs.empty();
}

// Keeps receiving until the server has exited (the socket buffer holds only a few hundred
// packets), then checks that it exited cleanly.
void receive_until_exit(const cli_test::BackgroundCommand& server, const UdpSocket& receiver,
                        std::vector<native::OutputPacket>& outputs) {
  while (!server.done()) {
    drain(receiver, outputs);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  drain(receiver, outputs);
  EXPECT_EQ(server.exit_code(), 0) << server.output();
}

TEST(Serve, StreamsInsideTheLimitsAtTheRateAndParksCleanly) {
  const int base = 20000 + static_cast<int>(getpid() % 20000);
  const int telemetry_port = base, output_port = base + 1;
  const UdpSocket receiver = udp_socket(output_port);  // throws, naming the port, if taken
  const UdpSocket sender = udp_socket(0);
  const std::filesystem::path status =
      std::filesystem::path(testing::TempDir()) / "mpcue_serve_status.jsonl";
  std::filesystem::remove(status);
  std::vector<native::OutputPacket> outputs;
  {
    const cli_test::BackgroundCommand server(
        fmt::format("{} serve --listen 127.0.0.1:{} --send 127.0.0.1:{} --algorithm mpc --platform "
                    "generic-mid --duration 4 --quiet --status-json {}",
                    MPCUE_CLI_PATH, telemetry_port, output_port, status.string()));
    ASSERT_TRUE(wait_for_first_output(receiver, outputs)) << "no output from the server in 30 s";
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 250; ++k) {  // 2.5 s of telemetry at 100 Hz
      const auto bytes = left_turn_packet(k);
      if (u(rng) > 0.1) send_to(sender, telemetry_port, bytes);  // 10 % lost
      if (u(rng) < 0.1) send_to(sender, telemetry_port, bytes);  // duplicated
      if (u(rng) < 0.1) {
        std::array<std::uint8_t, 37> junk{};
        for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
        send_to(sender, telemetry_port, junk);
      }
      drain(receiver, outputs);
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10 * (k + 1)));
    }
    receive_until_exit(server, receiver, outputs);
  }

  // 4 s plus the 3 s wash-out before exit at 100 Hz; loose bounds for a loaded machine.
  EXPECT_GT(outputs.size(), 450u);
  EXPECT_LT(outputs.size(), 800u);
  const PlatformLimits limits = resolve_platform("generic-mid");
  double most_left = 0.0;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    ASSERT_TRUE(contains(limits, outputs[i].pose, 1e-9)) << "packet " << i;
    if (i > 0) {
      EXPECT_GT(outputs[i].sequence, outputs[i - 1].sequence);
    }
    if (outputs[i].t < 2.0) most_left = std::max(most_left, outputs[i].pose[Axis::kSway].position);
  }
  EXPECT_GT(most_left, 0.005);  // a left turn moves the platform left (+y, ISO 8855)
  // Parked: the last packets are at neutral and at rest.
  ASSERT_FALSE(outputs.empty());
  for (const AxisState& a : outputs.back().pose.axes) EXPECT_LT(std::abs(a.position), 0.02);

  std::ifstream in(status);
  int lines = 0;
  nlohmann::json last;
  for (std::string l; std::getline(in, l); ++lines) last = nlohmann::json::parse(l);
  EXPECT_GE(lines, 4);
  // The last line is the whole run's summary.
  EXPECT_TRUE(last.value("summary", false)) << last.dump();
  EXPECT_GT(last["packets_ok"].get<int>(), 200);
  EXPECT_GT(last["packets_rejected"].get<int>(), 5);
  EXPECT_EQ(last["ticks"].get<std::size_t>(), last_sequence_seen(outputs));
  EXPECT_NEAR(last["rate_hz"].get<double>(), 100.0, 5.0);
  EXPECT_NEAR(last["period_ms_p50"].get<double>(), 10.0, 1.0);
  // The summary's miss rate is its misses over its ticks (the quantiles' own bounds are the
  // Histogram tests' business).
  EXPECT_NEAR(last["deadline_miss_rate"].get<double>(),
              last["deadline_misses"].get<double>() / last["ticks"].get<double>(), 1e-6);
  EXPECT_LT(last["deadline_miss_rate"].get<double>(), 0.1);
  EXPECT_EQ(last["send_errors"].get<int>(), 0);
  EXPECT_EQ(last["sequence_resyncs"].get<int>(), 0);
}

// --output-rate 500: five packets per control period, four of them carried forward between
// ticks; all inside the limits, numbered in order, at the output rate.
TEST(Serve, OutputRateAboveTheControlRateFillsThePeriodsInsideTheLimits) {
  const int base = 24000 + static_cast<int>(getpid() % 20000);
  const int telemetry_port = base, output_port = base + 1;
  const UdpSocket receiver = udp_socket(output_port);  // throws, naming the port, if taken
  const UdpSocket sender = udp_socket(0);
  std::vector<native::OutputPacket> outputs;
  {
    const cli_test::BackgroundCommand server(
        fmt::format("{} serve --listen 127.0.0.1:{} --send 127.0.0.1:{} --algorithm mpc --platform "
                    "generic-mid --output-rate 500 --duration 2 --quiet",
                    MPCUE_CLI_PATH, telemetry_port, output_port));
    ASSERT_TRUE(wait_for_first_output(receiver, outputs)) << "no output from the server in 30 s";
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 200; ++k) {  // 2 s of a left turn at 100 Hz
      send_to(sender, telemetry_port, left_turn_packet(k));
      drain(receiver, outputs);
      std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10 * (k + 1)));
    }
    receive_until_exit(server, receiver, outputs);
  }
  // 2 s plus the 3 s wash-out at 500 packets a second; loose for a loaded machine.
  ASSERT_GT(outputs.size(), 2000u);
  EXPECT_LT(outputs.size(), 2700u);
  const PlatformLimits limits = resolve_platform("generic-mid");
  std::size_t between = 0;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    ASSERT_TRUE(contains(limits, outputs[i].pose, 1e-9)) << "packet " << i;
    if (i > 0) {
      EXPECT_GT(outputs[i].sequence, outputs[i - 1].sequence);
      EXPECT_GE(outputs[i].t, outputs[i - 1].t);
    }
    between += (outputs[i].status & native::kExtrapolated) ? 1 : 0;
  }
  const double share = static_cast<double>(between) / static_cast<double>(outputs.size());
  EXPECT_NEAR(share, 0.8, 0.05);
}

// Issue 9, item 6: 15 000 garbage datagrams a second on the control port (from the allowed
// address; 150 a tick, which the default 208 KiB socket buffer still holds) do not delay a
// `stop`: the output packets show it at the next tick (the slack of a few packets is what may
// be on the wire or a descheduled test thread; before the fix the stop never acted). A `resume`
// from another address (127.0.0.2) is refused and counted: the stopped rig stays stopped.
TEST(Serve, StopActsWithinATickUnderAControlFloodAndForeignCommandsAreRefused) {
  const int base = 28000 + static_cast<int>(getpid() % 10000);
  const int telemetry_port = base, output_port = base + 1, control_port = base + 2;
  const UdpSocket receiver = udp_socket(output_port);  // throws, naming the port, if taken
  const UdpSocket operator_socket = udp_socket(0);     // 127.0.0.1, the allowed address
  const std::optional<UdpSocket> foreign = loopback::udp_socket_from("127.0.0.2");
  if (!foreign) GTEST_SKIP() << "cannot bind a socket to 127.0.0.2";
  const std::filesystem::path status =
      std::filesystem::path(testing::TempDir()) / "mpcue_serve_control_status.jsonl";
  std::filesystem::remove(status);
  std::vector<native::OutputPacket> outputs;
  std::uint32_t sent_at = 0, before_quit = 0;
  {
    const cli_test::BackgroundCommand server(fmt::format(
        "{} serve --listen 127.0.0.1:{} --send 127.0.0.1:{} --control 127.0.0.1:{} --algorithm "
        "washout --platform generic-hexapod --duration 10 --quiet --status-json {}",
        MPCUE_CLI_PATH, telemetry_port, output_port, control_port, status.string()));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the server binds
    std::mt19937 rng(3);
    std::array<std::uint8_t, 64> junk{};
    const auto flood = [&](int periods) {  // 150 datagrams every 10 ms
      for (int p = 0; p < periods; ++p) {
        for (int i = 0; i < 150; ++i) {
          for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
          send_to(operator_socket, control_port, junk);
        }
        drain(receiver, outputs);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    };
    flood(50);
    drain(receiver, outputs);
    sent_at = static_cast<std::uint32_t>(last_sequence_seen(outputs));
    loopback::send_text(operator_socket, control_port, "stop");
    flood(30);
    loopback::send_text(*foreign, control_port, "resume");
    loopback::send_text(*foreign, control_port, "quit");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    drain(receiver, outputs);
    before_quit = static_cast<std::uint32_t>(last_sequence_seen(outputs));
    loopback::send_text(operator_socket, control_port, "quit");
    receive_until_exit(server, receiver, outputs);
  }
  ASSERT_GT(sent_at, 0u);
  std::uint32_t first_stopped = 0;
  for (const native::OutputPacket& p : outputs) {
    const bool stopped = p.state == MotionState::kEmergencyStop || p.state == MotionState::kStopped;
    if (first_stopped == 0 && stopped) first_stopped = p.sequence;
    if (first_stopped > 0 && p.sequence <= before_quit) {
      EXPECT_TRUE(stopped) << "packet " << p.sequence << ": " << to_string(p.state);
    }
  }
  ASSERT_GT(first_stopped, 0u) << "the stop never acted";
  EXPECT_LE(first_stopped, sent_at + 5) << "stop sent after packet " << sent_at;
  std::ifstream in(status);
  nlohmann::json last;
  for (std::string l; std::getline(in, l);) last = nlohmann::json::parse(l);
  EXPECT_TRUE(last.value("summary", false)) << last.dump();
  EXPECT_EQ(last["control_refused"].get<int>(), 2);  // the foreign resume and quit
  EXPECT_GT(last["control_ignored"].get<int>(), 6000);
}

// Issue 16: the live view's buttons reach the loop of the real command. Park without the token is
// refused (the rig keeps cueing), a stop without one acts within a few ticks.
TEST(Serve, TheLiveViewStopsWithoutTheTokenAndRefusesItsParkWithout) {
  const int base = 38000 + static_cast<int>(getpid() % 10000);
  const int telemetry_port = base, output_port = base + 1, http_port = base + 2;
  const int control_port = base + 3;
  const UdpSocket receiver = udp_socket(output_port);
  const UdpSocket simulator = udp_socket(0);
  std::vector<native::OutputPacket> outputs;
  std::uint32_t stop_after = 0;
  int park_status = 0, stop_status = 0;
  {
    const cli_test::BackgroundCommand server(fmt::format(
        "{} serve --listen 127.0.0.1:{} --send 127.0.0.1:{} --http 127.0.0.1:{} --control "
        "127.0.0.1:{} --algorithm washout --platform generic-hexapod --duration 20 --quiet",
        MPCUE_CLI_PATH, telemetry_port, output_port, http_port, control_port));
    ASSERT_TRUE(wait_for_first_output(receiver, outputs)) << server.output();
    httplib::Client http("127.0.0.1", http_port);
    http.set_read_timeout(5);
    int k = 0;
    const auto feed_until = [&](auto done, int max_ticks) {
      for (int i = 0; i < max_ticks && !done(); ++i, ++k) {
        send_to(simulator, telemetry_port, left_turn_packet(k));
        drain(receiver, outputs);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    };
    feed_until([&] { return !outputs.empty() && outputs.back().state == MotionState::kCueing; },
               3000);
    ASSERT_EQ(outputs.back().state, MotionState::kCueing);
    const auto park = http.Post("/api/park", "", "text/plain");
    ASSERT_TRUE(park);
    park_status = park->status;
    feed_until([] { return false; }, 30);  // 0.3 s: still cueing
    EXPECT_EQ(outputs.back().state, MotionState::kCueing);
    stop_after = outputs.back().sequence;
    const auto stop = http.Post("/api/stop", "", "text/plain");
    ASSERT_TRUE(stop);
    stop_status = stop->status;
    feed_until([] { return false; }, 30);
    loopback::send_text(control_port, "quit");
    receive_until_exit(server, receiver, outputs);
  }
  EXPECT_EQ(park_status, 403);
  EXPECT_EQ(stop_status, 200);
  std::uint32_t first_stopped = 0;
  for (const native::OutputPacket& p : outputs)
    if (first_stopped == 0 &&
        (p.state == MotionState::kEmergencyStop || p.state == MotionState::kStopped))
      first_stopped = p.sequence;
  ASSERT_GT(first_stopped, 0u) << "the stop never acted";
  // The POST returns once the mailbox has it; the loop takes it at its next tick.
  EXPECT_LE(first_stopped, stop_after + 10);
}

// Issue 9, item 10: a destination no packet can reach (broadcast without permission: every
// sendto fails) is an error with one line, not a silent run that exits 0.
TEST(Serve, OutputThatCannotBeSentIsAnError) {
  const int port = 38000 + static_cast<int>(getpid() % 2000);
  const cli_test::Outcome run = cli_test::run(fmt::format(
      "serve --listen 127.0.0.1:{} --send 255.255.255.255:5602 --duration 3 --quiet", port));
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("error"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("255.255.255.255:5602"), std::string::npos) << run.output;
  EXPECT_EQ(std::count(run.output.begin(), run.output.end(), '\n'), 1) << run.output;
}

TEST(Serve, ControlDatagramsAreParsedWithoutSurprises) {
  const auto parse = [](std::string_view text) {
    return parse_control_command(std::span<const std::uint8_t>(
        reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  };
  EXPECT_EQ(parse("park"), ControlCommand::kPark);
  EXPECT_EQ(parse("resume\n"), ControlCommand::kResume);
  EXPECT_EQ(parse("  stop\r\n"), ControlCommand::kEmergencyStop);
  EXPECT_EQ(parse("quit"), ControlCommand::kQuit);
  for (const std::string_view bad : {"", "Park", "stopp", "st op", "park now", "\n"})
    EXPECT_EQ(parse(bad), ControlCommand::kNone) << bad;
  const std::string with_nul("stop\0", 5);  // NUL is not white space
  EXPECT_EQ(parse(with_nul), ControlCommand::kNone);
}

// Of the commands read in one tick, a stop wins whatever came with it and in whatever order; a
// park wins over a resume; a quit or garbage changes nothing.
TEST(Serve, AStopWinsOverEveryOtherCommandOfTheSameTick) {
  using C = ControlCommand;
  const std::array<C, 5> all{C::kNone, C::kResume, C::kPark, C::kEmergencyStop, C::kQuit};
  for (const C a : all) {
    for (const C b : all) {
      const C ab = prevailing_command(a, b), ba = prevailing_command(b, a);
      EXPECT_EQ(ab, ba);
      if (a == C::kEmergencyStop || b == C::kEmergencyStop) {
        EXPECT_EQ(ab, C::kEmergencyStop);
      } else if (a == C::kPark || b == C::kPark) {
        EXPECT_EQ(ab, C::kPark);
      } else if (a == C::kResume || b == C::kResume) {
        EXPECT_EQ(ab, C::kResume);
      } else {
        EXPECT_EQ(ab, C::kNone);
      }
    }
  }
  // A whole tick's worth: stop first, then a hundred resumes.
  C tick = C::kNone;
  tick = prevailing_command(tick, C::kEmergencyStop);
  for (int i = 0; i < 100; ++i) tick = prevailing_command(tick, C::kResume);
  EXPECT_EQ(tick, C::kEmergencyStop);
}

// --realtime either runs (root or CAP_SYS_NICE, as here) or stops before any motion with an
// error that says what to do; it never runs silently without it.
TEST(Serve, RealtimeSchedulingRunsOrRefusesClearly) {
  const int port = 40000 + static_cast<int>(getpid() % 20000);
  const cli_test::Outcome run = cli_test::run(
      fmt::format("serve --listen 127.0.0.1:{} --send 127.0.0.1:{} --realtime --duration 0.2 "
                  "--status-json - --quiet",
                  port, port + 1));
  if (run.exit_code == 0) {
    EXPECT_NE(run.output.find("\"summary\": true"), std::string::npos) << run.output;
  } else {
    EXPECT_NE(run.output.find("--realtime"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("error"), std::string::npos) << run.output;
  }
  const cli_test::Outcome bad = cli_test::run("serve --realtime --rt-priority 0 --duration 0.1");
  EXPECT_NE(bad.exit_code, 0) << bad.output;
  EXPECT_NE(bad.output.find("rt-priority"), std::string::npos) << bad.output;
}

TEST(Serve, BadOptionsGiveAClearError) {
  for (const std::string args :
       {"--listen nowhere", "--listen 127.0.0.1:99999", "--rate 0", "--format carrier-pigeon",
        "--platform no-such-rig", "--output-rate 150", "--output-rate 4000", "--pause-after -1",
        "--pause-after 9", "--control-source 127.0.0.2",
        "--control 127.0.0.1:45999 --control-source nowhere", "--http nowhere:80",
        "--http 127.0.0.1:99999", "--http 8080x"}) {
    const cli_test::Outcome run = cli_test::run("serve --duration 0.1 " + args);
    EXPECT_NE(run.exit_code, 0) << args;
    EXPECT_NE(run.output.find("error"), std::string::npos) << args << ": " << run.output;
  }
}

}  // namespace
}  // namespace mpcue
