// End to end with a real simulator: TORCS (Debian's `torcs`, 1.3.7) races one lap of road/forza
// with its berniw robot, paced to wall-clock time, and streams its live telemetry (TLM_UDP of
// tools/torcs/record.sh) straight into `mpcue serve --format torcs`; this test is the
// platform controller that receives the output packets. It checks the rate and the jitter, every
// packet finite, every leg inside its stroke, the pose inside the Cartesian box while cueing, the
// platform's motion against the telemetry (physical signs: the platform sways left in left turns,
// pitches nose up under acceleration) and against an offline `mpcue run` of the same lap (the
// telemetry TORCS recorded while it streamed), and the park at the end. Skipped, saying so, where
// TORCS is not installed (scripts/install-deps.sh --with-torcs installs it). About 110 s.
#include <unistd.h>

#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_runner.hpp"
#include "app/loopback.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/evaluation/metrics.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/report/run_report.hpp"
#include "mpcue/telemetry/native_protocol.hpp"

namespace mpcue {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTorcs = "/usr/games/torcs";

// Linear interpolation of (t, v), t increasing; NaN outside.
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double at) {
  if (t.empty() || at < t.front() || at > t.back()) return std::nan("");
  const auto hi = std::upper_bound(t.begin(), t.end(), at);
  if (hi == t.end()) return v.back();
  const auto i = static_cast<std::size_t>(hi - t.begin());
  if (i == 0) return v.front();
  const double w = (at - t[i - 1]) / (t[i] - t[i - 1]);
  return (1 - w) * v[i - 1] + w * v[i];
}

struct Received {
  double arrival;  // s, the receiver's steady clock
  native::OutputPacket packet;
};

TEST(LiveTorcs, ServesAWholeLapInsideTheLimits) {
  if (!fs::exists(kTorcs))
    GTEST_SKIP() << "TORCS is not installed, so the live end-to-end test cannot run: install it "
                    "with `apt-get install torcs` (scripts/install-deps.sh --with-torcs)";
  // The recorder ships with the repository: missing, it is a broken checkout, not a reason to skip.
  const fs::path record = fs::path(MPCUE_TOOLS_DIR) / "torcs" / "record.sh";
  ASSERT_TRUE(fs::exists(record)) << "the TORCS recorder " << record << " is missing";
  const char* track_env = std::getenv("MPCUE_LIVE_TORCS_TRACK");
  const std::string track = track_env ? track_env : "road/forza";
  const std::string platform = "generic-hexapod";

  const int base = 30000 + static_cast<int>(getpid() % 10000) * 3;
  const int telemetry_port = base, output_port = base + 1, control_port = base + 2;
  // Throws, naming the port, if it is taken.
  std::optional<UdpSocket> receiver = loopback::udp_socket(output_port);
  const fs::path dir = cli_test::fresh_dir("live_torcs_", track.substr(track.find('/') + 1));
  fs::create_directories(dir);
  const fs::path status = dir / "status.jsonl", telemetry_csv = dir / "telemetry.csv";

  std::vector<Received> received;
  const auto start = std::chrono::steady_clock::now();
  const auto now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto drain = [&](int timeout_ms) {
    if (!receiver->wait_readable(timeout_ms)) return;
    std::array<std::uint8_t, 512> buf{};
    for (;;) {
      const UdpReceipt n = receiver->receive(buf);
      if (!n.has_datagram()) break;
      Received r{now(), {}};
      ASSERT_EQ(native::decode_output(std::span<const std::uint8_t>(buf.data(), n.size), r.packet),
                DecodeStatus::kOk)
          << "output packet " << received.size() << " does not decode (or is not finite)";
      received.push_back(r);
    }
  };

  std::optional<cli_test::BackgroundCommand> server;
  server.emplace(fmt::format(
      "{} serve --format torcs --listen 127.0.0.1:{} --send 127.0.0.1:{} --control 127.0.0.1:{} "
      "--algorithm mpc --platform {} --status-json {} --quiet",
      MPCUE_CLI_PATH, telemetry_port, output_port, control_port, platform, status.string()));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the server binds
  ASSERT_FALSE(server->done()) << server->output();
  std::optional<cli_test::BackgroundCommand> torcs;
  torcs.emplace(fmt::format("TLM_UDP={} TLM_REALTIME=1 {} {} berniw 1 {} 5", telemetry_port,
                            record.string(), track, telemetry_csv.string()));
  while (!torcs->done() && now() < 400.0) drain(20);
  for (const double until = now() + 0.5; now() < until;) drain(20);
  loopback::send_text(control_port, "quit");  // the operator: park and exit
  while (!server->done() && now() < 430.0) drain(20);
  drain(50);
  receiver.reset();
  ASSERT_TRUE(torcs->done() && server->done()) << "no end after 430 s";
  ASSERT_EQ(torcs->exit_code(), 0) << torcs->output();
  ASSERT_EQ(server->exit_code(), 0) << server->output();
  torcs.reset();
  server.reset();

  // The telemetry TORCS recorded while it streamed: a whole lap at 100 Hz.
  const VehicleLog lap = read_vehicle_log(telemetry_csv);
  ASSERT_GT(lap.samples.size(), 3000u);
  const double lap_s = lap.samples.back().t;

  // Every packet: finite (decode_output checked), inside the Cartesian box and the strokes.
  const PlatformDescription rig = resolve_platform_description(platform);
  ASSERT_TRUE(rig.hexapod.has_value());
  ASSERT_GT(received.size(), 100u);
  std::size_t cueing = 0, limited = 0;
  for (std::size_t i = 0; i < received.size(); ++i) {
    const native::OutputPacket& p = received[i].packet;
    // The box holds while cueing with the legs unaltered: the park pose lies below it, and the
    // pose of legs the envelope altered answers to the strokes, not the box.
    if (p.state == MotionState::kCueing && !(p.status & native::kEnvelopeLimited)) {
      ASSERT_TRUE(contains(rig.limits, p.pose, 1e-6)) << "packet " << i << " at t " << p.t;
    }
    for (int leg = 0; leg < kLegs; ++leg) {
      const ActuatorLimits& a = rig.hexapod->actuators[static_cast<std::size_t>(leg)];
      ASSERT_GE(p.leg_lengths[static_cast<std::size_t>(leg)], a.min_length - 1e-9) << i;
      ASSERT_LE(p.leg_lengths[static_cast<std::size_t>(leg)], a.max_length + 1e-9) << i;
    }
    if (i > 0) {
      ASSERT_GT(p.sequence, received[i - 1].packet.sequence) << "reordered or duplicated";
    }
    cueing += p.state == MotionState::kCueing ? 1 : 0;
    limited += (p.status & native::kEnvelopeLimited) ? 1 : 0;
  }
  // Nothing lost on loopback, and the platform parked at the end.
  EXPECT_EQ(received.back().packet.sequence - received.front().packet.sequence + 1,
            received.size());
  EXPECT_EQ(received.back().packet.state, MotionState::kParked);

  // Rate and jitter: the server's own whole-run summary (its last status line) and the
  // arrival times seen here.
  nlohmann::json summary;
  {
    std::ifstream in(status);
    for (std::string l; std::getline(in, l);) summary = nlohmann::json::parse(l);
  }
  ASSERT_TRUE(summary.value("summary", false)) << summary.dump();
  std::vector<double> arrival_period;
  for (std::size_t i = 1; i < received.size(); ++i)
    arrival_period.push_back(received[i].arrival - received[i - 1].arrival);
  const Spread arrival = spread(arrival_period);
  EXPECT_NEAR(summary["rate_hz"].get<double>(), 100.0, 1.0);
  EXPECT_NEAR(summary["period_ms_p50"].get<double>(), 10.0, 0.5);
  EXPECT_NEAR(1e3 * arrival.median, 10.0, 0.5);
  // Generous: on this project's shared 2-core VMs a bare 100 Hz clock_nanosleep loop under
  // SCHED_FIFO already wakes more than 5 ms late on 2.5 % of its periods (cyclictest: max 114 ms),
  // and the live lap measured 1.7-4 %. A server that cannot keep up misses nearly every tick.
  EXPECT_LT(summary["deadline_miss_rate"].get<double>(), 0.10);
  EXPECT_EQ(summary["packets_rejected"].get<int>(), 0);
  EXPECT_GT(summary["packets_ok"].get<double>(), 0.9 * static_cast<double>(lap.samples.size()));
  // The platform cues for (nearly) the whole lap: everything but the start ramp and the park.
  EXPECT_GT(static_cast<double>(cueing), 0.9 * 100.0 * lap_s);

  // The live motion on the telemetry's clock: the first packet without the stale bit is the
  // first telemetry's arrival, sim time 0 (TORCS sends its first second on the grid, all
  // stamped 0, at once, then paces itself to wall-clock time).
  double s0 = -1;
  std::vector<double> live_t;
  std::array<std::vector<double>, 6> live_pose;
  for (const Received& r : received) {
    if (s0 < 0 && !(r.packet.status & native::kInputStale)) s0 = r.packet.t;
    if (s0 < 0 || r.packet.state != MotionState::kCueing) continue;
    live_t.push_back(r.packet.t - s0);
    for (std::size_t a = 0; a < 6; ++a) live_pose[a].push_back(r.packet.pose.axes[a].position);
  }
  ASSERT_GT(live_t.size(), 1000u);
  {  // kept beside the status stream and the telemetry, for a look after a failure
    std::ofstream out(dir / "live_output.csv");
    out << "arrival,t,sequence,state,status,x,y,z,roll,pitch,yaw,leg_1,leg_2,leg_3,leg_4,leg_5,"
           "leg_6\n";
    for (const Received& r : received) {
      const native::OutputPacket& p = r.packet;
      out << fmt::format("{:.6f},{:.6f},{},{},{}", r.arrival, p.t, p.sequence,
                         static_cast<int>(p.state), p.status);
      for (const AxisState& a : p.pose.axes) out << fmt::format(",{:.9g}", a.position);
      for (const double l : p.leg_lengths) out << fmt::format(",{:.9g}", l);
      out << "\n";
    }
  }

  // Physical signs against the telemetry itself: sway towards the turn's specific force
  // (left turn: f_y > 0 and +y, ISO 8855), nose up (pitch < 0) under acceleration (f_x > 0).
  std::vector<double> f_x, f_y, sway, pitch;
  for (const VehicleSample& v : lap.samples) {
    if (v.t < 5.0) continue;  // after the start ramp
    const double y = interpolate(live_t, live_pose[1], v.t),
                 th = interpolate(live_t, live_pose[4], v.t);
    if (std::isnan(y) || std::isnan(th)) continue;
    f_x.push_back(v.specific_force.x());
    f_y.push_back(v.specific_force.y());
    sway.push_back(y);
    pitch.push_back(th);
  }
  const double corr_sway = pearson_correlation(sway, f_y),
               corr_pitch = pearson_correlation(pitch, f_x);
  EXPECT_GT(corr_sway, 0.3);
  EXPECT_LT(corr_pitch, -0.3);

  // Against the offline run of the very telemetry that was streamed (same algorithm, same
  // platform): the live path (adapter, newest-wins, timing) must give the same motion. The
  // offline run keeps the log's clock (the last of the equal stamps on the grid is its t = 0);
  // the best lag within ±0.3 s absorbs the arrival offset.
  const fs::path offline = dir / "offline";
  const cli_test::Outcome run =
      cli_test::run(fmt::format("run --input {} --algorithm mpc --platform {} --out {}",
                                telemetry_csv.string(), platform, offline.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto trajectory = cli_test::read_csv(offline / "trajectory.csv");
  const std::array<const char*, 6> names{"platform_x",    "platform_y",     "platform_z",
                                         "platform_roll", "platform_pitch", "platform_yaw"};
  const std::vector<double>& offline_t = trajectory.at("t");  // the log's clock (drive.cpp)
  ASSERT_GT(offline_t.size(), 3000u);
  double best_lag = 0, best = -2;
  const auto replay_corr = [&](std::size_t axis, double lag) {
    std::vector<double> a, b;
    const std::vector<double>& column = trajectory.at(names[axis]);
    for (std::size_t k = 0; k < offline_t.size(); ++k) {
      if (offline_t[k] < 10.0) continue;  // both settled after the live start ramp
      const double v = interpolate(live_t, live_pose[axis], offline_t[k] + lag);
      if (std::isnan(v)) continue;
      a.push_back(column[k]);
      b.push_back(v);
    }
    return pearson_correlation(a, b);
  };
  for (double lag = -0.3; lag <= 0.3 + 1e-9; lag += 0.01) {
    const double c = replay_corr(1, lag);
    if (c > best) best = c, best_lag = lag;
  }
  std::array<double, 6> replay{};
  for (std::size_t a = 0; a < 6; ++a) replay[a] = replay_corr(a, best_lag);

  const std::string figures = fmt::format(
      "live TORCS {} ({:.1f} s lap, {} telemetry samples) -> mpcue serve mpc on {}:\n"
      "  server: rate {:.2f} Hz, period p50 {:.3f} / p99 {:.3f} / max {:.3f} ms, deadline misses "
      "{} of {} ticks ({:.3f} %), tick median {:.0f} us p99 {:.0f} us max {:.0f} us\n"
      "  receiver: {} packets, arrival period p50 {:.3f} / p99 {:.3f} / max {:.3f} ms\n"
      "  cueing {} packets, envelope limited {}; packets ok {} rejected {} stale {}\n"
      "  corr(sway, f_y) {:.3f}, corr(pitch, f_x) {:.3f}; live vs offline (lag {:+.2f} s): x "
      "{:.3f} y {:.3f} z {:.3f} roll {:.3f} pitch {:.3f} yaw {:.3f}\n",
      track, lap_s, lap.samples.size(), platform, summary["rate_hz"].get<double>(),
      summary["period_ms_p50"].get<double>(), summary["period_ms_p99"].get<double>(),
      summary["period_ms_max"].get<double>(), summary["deadline_misses"].get<int>(),
      summary["ticks"].get<int>(), 100.0 * summary["deadline_miss_rate"].get<double>(),
      summary["tick_us_median"].get<double>(), summary["tick_us_p99"].get<double>(),
      summary["tick_us_max"].get<double>(), received.size(), 1e3 * arrival.median,
      1e3 * arrival.p99, 1e3 * arrival.max, cueing, limited, summary["packets_ok"].get<int>(),
      summary["packets_rejected"].get<int>(), summary["packets_stale"].get<int>(), corr_sway,
      corr_pitch, best_lag, replay[0], replay[1], replay[2], replay[3], replay[4], replay[5]);
  std::cout << figures << "  kept in " << dir.string() << "\n";
  RecordProperty("figures", figures);
  // Surge, sway, heave and pitch are pinned by the specific force they render; measured 0.98-1.
  for (const std::size_t a : {0u, 1u, 2u, 4u}) EXPECT_GT(replay[a], 0.9) << names[a];
  // Roll and yaw agree closely at first (within 0.1 mrad for 8 s) and then drift apart
  // (measured 0.80 and 0.85 over the lap): the inputs differ slightly (the CSV's 5 significant
  // digits against the packets' float32, now and then a sample taken a period early or late),
  // and the weakly weighted tilt and yaw, shaped by the actuator envelope (which alters a third
  // of the ticks on this rig), let such differences grow. Still clearly the same motion.
  for (const std::size_t a : {3u, 5u}) EXPECT_GT(replay[a], 0.6) << names[a];
}

}  // namespace
}  // namespace mpcue
