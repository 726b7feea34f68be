// The deterministic core of `mpcue serve`, tick by tick: the cue follows the telemetry with the
// right sign, duplicates and late packets are dropped (a restarted sender is followed again),
// garbage never moves the platform outside its limits, the watchdog washes out and parks, a
// lasting paused flag parks (a flicker does not), the emergency stop stops, and neither
// receive() nor tick() allocates.
#include "mpcue/server/motion_server.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/cueing/algorithm_factory.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/allocation_counter.hpp"
#include "support/native_packets.hpp"
#include "support/on_the_wire.hpp"
#include "support/oval_circuit.hpp"

namespace mpcue {
namespace {

using test_support::input_packet;
using test_support::turning_left;

using test_support::on_the_wire;

MotionServer server(const std::string& platform, const std::string& algorithm = "washout") {
  return MotionServer(default_configuration(), algorithm, resolve_platform_description(platform),
                      ServerSettings{});
}

// The recorded TORCS lap shipped in data/ (empty when it is missing).
std::vector<VehicleSample> repository_lap() {
  const std::filesystem::path log =
      std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  return std::filesystem::exists(log) ? read_vehicle_log(log).samples
                                      : std::vector<VehicleSample>{};
}

// A steady left turn for `ticks` ticks from tick k (advanced), every packet marked `paused`.
void turn_left_for(MotionServer& s, int& k, int ticks, bool paused) {
  for (int i = 0; i < ticks; ++i, ++k) {
    VehicleSample v = turning_left(0.01 * k);
    v.paused = paused;
    s.receive(input_packet(static_cast<std::uint32_t>(k + 1), v));
    (void)s.tick(0.01 * k);
  }
}

TEST(MotionServer, SustainedLeftTurnIsCuedAndStalePacketsAreDropped) {
  MotionServer s = server("generic-mid");
  double most_left = 0.0, most_right = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const auto p = input_packet(static_cast<std::uint32_t>(k), turning_left(0.01 * k));
    s.receive(p);
    s.receive(p);                                                               // duplicate
    if (k > 1) s.receive(input_packet(static_cast<std::uint32_t>(k - 1), {}));  // late
    const double sway = on_the_wire(s.tick(0.01 * k)).pose[Axis::kSway].position;
    if (k <= 50) most_left = std::max(most_left, sway), most_right = std::min(most_right, sway);
  }
  // The onset of a left turn (f_y > 0, ISO 8855) moves the platform to the left, +y: the late
  // packets (all zeros, no turn) did not get through.
  EXPECT_GT(most_left, 0.005);
  EXPECT_GT(most_right, -1e-9);
  EXPECT_EQ(s.counters().stale_sequence, 2u * 400u - 1u);
  EXPECT_EQ(s.counters().decode.accepted(), 3u * 400u - 1u);
  EXPECT_FALSE(s.input_stale());
  EXPECT_EQ(s.state(), MotionState::kCueing);
}

TEST(MotionServer, GarbageAndSpikesNeverLeaveTheLimits) {
  const PlatformLimits limits = resolve_platform("generic-mid");
  MotionServer s = server("generic-mid");
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 300);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uint32_t sequence = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<std::uint8_t> junk(static_cast<std::size_t>(length(rng)));
    for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng));
    s.receive(junk);
    if (k % 3 != 0) {  // packet loss: a third of the ticks get no valid sample
      VehicleSample v = turning_left(0.01 * k, 8.0 * n(rng));
      if (k % 17 == 0) v.specific_force.x() = 150.0;  // a kerb strike far beyond the platform
      if (k % 29 == 0) v.angular_velocity.z() = NAN;  // rejected as non-finite
      s.receive(input_packet(++sequence, v));
    }
    const native::OutputPacket out = on_the_wire(s.tick(0.01 * k));
    ASSERT_TRUE(contains(limits, out.pose, 1e-9)) << "tick " << k;
  }
  EXPECT_GT(s.counters().decode.rejected(), 3000u - 10u);
  EXPECT_GT(s.counters().decode[DecodeStatus::kNonFinite], 0u);
}

TEST(MotionServer, WatchdogWashesOutThenTheHexapodParksAndResumes) {
  MotionServer s = server("dim-hexapod");
  const HexapodGeometry g = hexapod_preset("dim-hexapod");
  EXPECT_EQ(s.state(), MotionState::kParked);
  int k = 0;
  const auto run = [&](int ticks, bool send) {
    for (int i = 0; i < ticks; ++i, ++k) {
      if (send) s.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
      const native::OutputPacket out = on_the_wire(s.tick(0.01 * k));
      for (int leg = 0; leg < kLegs; ++leg) {
        ASSERT_GE(out.leg_lengths[leg], g.actuators[leg].min_length - 1e-12);
        ASSERT_LE(out.leg_lengths[leg], g.actuators[leg].max_length + 1e-12);
      }
    }
  };
  run(10, true);
  EXPECT_EQ(s.state(), MotionState::kStarting);
  run(400, true);  // the 3 s start ramp, then cueing
  EXPECT_EQ(s.state(), MotionState::kCueing);
  run(60, false);  // 0.6 s without input: stale, washing out, not yet parking
  EXPECT_TRUE(s.input_stale());
  EXPECT_EQ(s.counters().watchdog_trips, 1u);
  EXPECT_EQ(s.state(), MotionState::kCueing);
  run(500, false);  // past park_after (5 s): parking
  EXPECT_EQ(s.state(), MotionState::kParking);
  run(400, false);
  EXPECT_EQ(s.state(), MotionState::kParked);
  run(5, true);  // input resumes: start again
  EXPECT_EQ(s.state(), MotionState::kStarting);
  EXPECT_FALSE(s.input_stale());
}

TEST(MotionServer, PausedFlagParksAndOperatorCommandsAreObeyed) {
  MotionServer s = server("generic-hexapod");
  int k = 0;
  const auto run = [&](int ticks, bool paused) { turn_left_for(s, k, ticks, paused); };
  run(400, false);
  ASSERT_EQ(s.state(), MotionState::kCueing);
  run(51, true);  // a pause held past pause_after (0.5 s)
  EXPECT_EQ(s.state(), MotionState::kParking);
  run(400, true);
  EXPECT_EQ(s.state(), MotionState::kParked);  // stays parked while paused
  run(400, false);
  EXPECT_EQ(s.state(), MotionState::kCueing);
  s.request_park();  // the operator parks: stays parked with input flowing
  run(800, false);
  EXPECT_EQ(s.state(), MotionState::kParked);
  s.request_resume();
  run(400, false);
  EXPECT_EQ(s.state(), MotionState::kCueing);
  s.emergency_stop();
  run(1, false);
  EXPECT_EQ(s.state(), MotionState::kEmergencyStop);
  run(300, false);
  EXPECT_EQ(s.state(), MotionState::kStopped);  // braked to rest, and holds
  s.request_resume();
  run(1, false);
  EXPECT_EQ(s.state(), MotionState::kParking);
}

TEST(MotionServer, ReceiveAndTickDoNotAllocate) {
  MotionServer s = server("dim-hexapod", "mpc");
  std::array<std::uint8_t, 50> junk{};
  for (int k = 0; k < 50; ++k) {
    s.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
    (void)s.tick(0.01 * k);
  }
  const long before = test_support::allocations();
  for (int k = 50; k < 500; ++k) {
    s.receive(junk);
    s.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
    (void)s.tick(0.01 * k);
  }
  EXPECT_EQ(test_support::allocations(), before);
}

TEST(MotionServer, RejectsInvalidSettings) {
  ServerSettings bad;
  bad.format = "carrier-pigeon";
  EXPECT_THROW(MotionServer(default_configuration(), "washout",
                            resolve_platform_description("generic-mid"), bad),
               std::invalid_argument);
  bad = ServerSettings{};
  bad.park_after = 0.1;  // before the input timeout
  EXPECT_THROW(MotionServer(default_configuration(), "washout",
                            resolve_platform_description("generic-mid"), bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace mpcue

namespace mpcue {
namespace {

TEST(MotionServer, SoakTenMinutesOfRealTelemetryWithLossBurstsAndGarbage) {
  // Ten simulated minutes at 100 Hz (60 000 ticks) of the recorded TORCS lap (data/), looped, sent
  // as native packets through the MPC on a hexapod, with packet loss, bursts (several packets in
  // one period: averaged by the anti-alias filter), reordering, garbage and gaps that trip the
  // watchdog. Every output must be finite with its legs inside their strokes, and while cueing its
  // pose inside the box.
  const std::vector<VehicleSample> lap = repository_lap();
  ASSERT_FALSE(lap.empty()) << "the repository's TORCS lap (data/) is missing";
  ASSERT_GT(lap.size(), 1000u);
  const PlatformDescription platform = resolve_platform_description("generic-hexapod");
  MotionServer s(default_configuration(), "mpc", platform, ServerSettings{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uint32_t sequence = 0;
  std::size_t at = 0;
  int gap = 0;
  std::uint64_t cueing_ticks = 0;
  const int ticks = 60000;
  for (int k = 0; k < ticks; ++k) {
    if (gap == 0 && u(rng) < 1.0 / 6000.0) gap = 50 + static_cast<int>(u(rng) * 800);  // 0.5-8.5 s
    const int burst = u(rng) < 0.02 ? 4 : 1;
    for (int b = 0; b < burst; ++b) {
      VehicleSample v = lap[at];
      at = (at + 1) % lap.size();
      v.t = 0.01 * k;
      const auto bytes = input_packet(++sequence, v);
      if (gap > 0 || u(rng) < 0.05) continue;  // lost
      s.receive(bytes);
      if (u(rng) < 0.01) s.receive(input_packet(sequence - 3, v));  // reordered: late
    }
    if (u(rng) < 0.05) {
      std::array<std::uint8_t, 144> junk{};
      for (auto& c : junk) c = static_cast<std::uint8_t>(byte(rng));
      s.receive(
          std::span<const std::uint8_t>(junk.data(), 1 + static_cast<std::size_t>(u(rng) * 143)));
    }
    if (gap > 0) --gap;
    const native::OutputPacket& out = s.tick(0.01 * k);
    // The box holds while cueing with the legs unaltered: the park pose lies below it, and
    // the pose of legs the envelope altered answers to the legs' limits, not the box's.
    if (out.state == MotionState::kCueing) {
      ++cueing_ticks;
      if (!(out.status & native::kEnvelopeLimited)) {
        ASSERT_TRUE(contains(platform.limits, out.pose, 1e-6)) << "tick " << k;
      }
    }
    for (int leg = 0; leg < kLegs; ++leg) {
      ASSERT_TRUE(std::isfinite(out.leg_lengths[leg]));
      ASSERT_GE(out.leg_lengths[leg], platform.hexapod->actuators[leg].min_length - 1e-12);
      ASSERT_LE(out.leg_lengths[leg], platform.hexapod->actuators[leg].max_length + 1e-12);
    }
  }
  const ServerCounters& c = s.counters();
  std::printf(
      "soak: %d ticks, %llu cueing, %llu watchdog trips, %llu packets ok, %llu rejected, "
      "%llu late\n",
      ticks, static_cast<unsigned long long>(cueing_ticks),
      static_cast<unsigned long long>(c.watchdog_trips),
      static_cast<unsigned long long>(c.decode.accepted()),
      static_cast<unsigned long long>(c.decode.rejected()),
      static_cast<unsigned long long>(c.stale_sequence));
  EXPECT_EQ(c.ticks, static_cast<std::uint64_t>(ticks));
  EXPECT_GT(cueing_ticks, static_cast<std::uint64_t>(ticks) / 2);  // it resumes after the gaps
  EXPECT_GE(c.watchdog_trips, 3u);
  EXPECT_GT(c.decode.rejected(), 1000u);
  EXPECT_GT(c.stale_sequence, 100u);
}

}  // namespace
}  // namespace mpcue

namespace mpcue {
namespace {

// `serve --output-rate`: nine packets between every two control ticks of the TORCS lap, on a
// Cartesian platform and on a hexapod through the MPC. Every packet stays inside the limits
// (the legs inside their strokes; the pose inside the box where the tick's was), an unclamped
// packet is the tick's command carried forward at constant acceleration (the closed form), and
// the motion is smoother for it: the step from the last packet before a tick to the tick is a
// fraction of the step between ticks that a controller holding each command would see.
TEST(MotionServer, ExtrapolatedPacketsBetweenTicksStayInsideTheLimitsAndSmoothTheSteps) {
  const std::vector<VehicleSample> lap = repository_lap();
  ASSERT_FALSE(lap.empty()) << "the repository's TORCS lap (data/) is missing";
  for (const std::string platform_name : {"generic-mid", "generic-hexapod"}) {
    SCOPED_TRACE(platform_name);
    const PlatformDescription platform = resolve_platform_description(platform_name);
    MotionServer s(default_configuration(), "mpc", platform, ServerSettings{});
    const double T = s.sample_time();
    const int per_tick = 10;
    double held_step = 0.0, extrapolated_step = 0.0;  // sway, m, largest over the lap
    int closed_form_checks = 0;
    long allocations = 0;
    native::OutputPacket previous_tick, last_between;
    for (std::size_t k = 0; k < 3000; ++k) {
      s.receive(input_packet(static_cast<std::uint32_t>(k + 1), lap[k]));
      const native::OutputPacket tick = on_the_wire(s.tick(T * static_cast<double>(k)));
      if (k > 0 && tick.state == MotionState::kCueing &&
          previous_tick.state == MotionState::kCueing) {
        const double at_tick = tick.pose[Axis::kSway].position;
        held_step =
            std::max(held_step, std::abs(at_tick - previous_tick.pose[Axis::kSway].position));
        extrapolated_step = std::max(extrapolated_step,
                                     std::abs(at_tick - last_between.pose[Axis::kSway].position));
      }
      const long before = test_support::allocations();
      for (int j = 1; j < per_tick; ++j) {
        const double tau = T * j / per_tick;
        const native::OutputPacket p =
            on_the_wire(s.extrapolate(T * static_cast<double>(k) + tau, tau));
        ASSERT_EQ(p.sequence, tick.sequence + static_cast<std::uint32_t>(j));
        ASSERT_TRUE(p.status & native::kExtrapolated);
        ASSERT_EQ(p.state, tick.state);
        // A hexapod's pose is that of its legs: inside the box while cueing unless the envelope
        // altered them (docs/platform.md, "What every output guarantees").
        const bool unaltered = !(p.status & native::kEnvelopeLimited);
        const bool box = !platform.hexapod || (tick.state == MotionState::kCueing && unaltered);
        if (box) {
          ASSERT_TRUE(contains(platform.limits, p.pose, 1e-9)) << "tick " << k << " + " << j;
        }
        if (platform.hexapod) {
          for (std::size_t leg = 0; leg < kLegs; ++leg) {
            ASSERT_GE(p.leg_lengths[leg], platform.hexapod->actuators[leg].min_length - 1e-12);
            ASSERT_LE(p.leg_lengths[leg], platform.hexapod->actuators[leg].max_length + 1e-12);
          }
        }
        // The closed form where neither a limit nor a halt intervenes.
        const AxisState& a = tick.pose[Axis::kSway];
        const AxisLimits& l = platform.limits[Axis::kSway];
        const double expected = a.position + a.velocity * tau + 0.5 * a.acceleration * tau * tau;
        // A hexapod's pose is instead the forward kinematics of its carried-forward legs (each
        // halting at its own rest): tests/server/test_served_pose.cpp.
        if (!platform.hexapod && a.velocity * a.acceleration >= 0.0 && expected > l.min_position &&
            expected < l.max_position) {
          ASSERT_NEAR(p.pose[Axis::kSway].position, expected, 1e-12);
          ++closed_form_checks;
        }
        last_between = p;
      }
      allocations += test_support::allocations() - before;
      previous_tick = tick;
    }
    std::printf("%s: largest sway step at a tick %.3g mm held, %.3g mm extrapolated\n",
                platform_name.c_str(), 1e3 * held_step, 1e3 * extrapolated_step);
    EXPECT_EQ(allocations, 0);
    if (!platform.hexapod) {
      EXPECT_GT(closed_form_checks, 1000);
    }
    ASSERT_GT(held_step, 1e-4);
    EXPECT_LT(extrapolated_step, 0.3 * held_step)
        << "held " << held_step << " m, extrapolated " << extrapolated_step << " m";
  }
}

}  // namespace
}  // namespace mpcue

namespace mpcue {
namespace {

// Issue 9, item 4: one paused packet (a menu flicker) must not park a rig. Every output of a
// stream with one paused packet equals that of the same stream without it: the chain saw the
// flicker's motion as cueing. A pause held just under --pause-after (0.5 s) is still a flicker;
// one held longer parks a hexapod.
TEST(MotionServer, APausedFlickerLeavesTheCueingAsItWasAndAHeldPauseParks) {
  for (const std::string name : {"generic-hexapod", "generic-mid"}) {
    SCOPED_TRACE(name);
    MotionServer steady = server(name), flicker = server(name);
    const ServerSettings settings;
    const int flicker_at = 450, short_pause_at = 600;
    const int short_pause = static_cast<int>(std::lround(settings.pause_after / 0.01)) - 1;
    for (int k = 0; k < 800; ++k) {
      const VehicleSample v = turning_left(0.01 * k, 3.0 * std::sin(0.02 * k));
      VehicleSample w = v;
      w.paused = k == flicker_at || (k >= short_pause_at && k < short_pause_at + short_pause);
      steady.receive(input_packet(static_cast<std::uint32_t>(k + 1), v));
      flicker.receive(input_packet(static_cast<std::uint32_t>(k + 1), w));
      const native::OutputPacket a = on_the_wire(steady.tick(0.01 * k));
      const native::OutputPacket b = on_the_wire(flicker.tick(0.01 * k));
      ASSERT_EQ(a.state, b.state) << "tick " << k;
      ASSERT_EQ(a.status, b.status) << "tick " << k;
      for (std::size_t i = 0; i < a.pose.axes.size(); ++i)
        ASSERT_EQ(a.pose.axes[i].position, b.pose.axes[i].position) << "tick " << k;
      for (int leg = 0; leg < kLegs; ++leg)
        ASSERT_EQ(a.leg_lengths[leg], b.leg_lengths[leg]) << "tick " << k;
    }
    EXPECT_EQ(flicker.state(), MotionState::kCueing);
  }
  // A pause that lasts: parked after pause_after, not before.
  MotionServer s = server("generic-hexapod");
  int k = 0;
  const auto run = [&](int ticks, bool paused) { turn_left_for(s, k, ticks, paused); };
  run(400, false);
  ASSERT_EQ(s.state(), MotionState::kCueing);
  run(49, true);  // 0.49 s
  EXPECT_EQ(s.state(), MotionState::kCueing);
  run(2, true);  // 0.51 s
  EXPECT_EQ(s.state(), MotionState::kParking);
}

TEST(MotionServer, PauseAfterIsConfigurableAndZeroParksAtOnce) {
  ServerSettings settings;
  settings.pause_after = 0.0;
  MotionServer s(default_configuration(), "washout", resolve_platform_description("dim-hexapod"),
                 settings);
  int k = 0;
  for (; k < 400; ++k) {
    s.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
    (void)s.tick(0.01 * k);
  }
  ASSERT_EQ(s.state(), MotionState::kCueing);
  VehicleSample v = turning_left(0.01 * k);
  v.paused = true;
  s.receive(input_packet(static_cast<std::uint32_t>(k + 1), v));
  EXPECT_TRUE(s.tick(0.01 * k).status & native::kInputPaused);
  EXPECT_EQ(s.state(), MotionState::kParking);
  for (const double bad : {-0.1, std::nan(""), 6.0}) {  // negative, not a number, beyond park_after
    settings.pause_after = bad;
    EXPECT_THROW(MotionServer(default_configuration(), "washout",
                              resolve_platform_description("generic-mid"), settings),
                 std::invalid_argument)
        << bad;
  }
}

// Issue 9, item 7: a simulator that restarts counts from 1 again. Far behind the old sequence
// it is followed at once; a little behind (a quick restart) once the watchdog has tripped.
TEST(MotionServer, ARestartedSimulatorIsFollowedAgain) {
  MotionServer s = server("generic-mid");
  int k = 0;
  const auto stream = [&](std::uint32_t first, int ticks) {
    for (int i = 0; i < ticks; ++i, ++k) {
      s.receive(input_packet(first + static_cast<std::uint32_t>(i), turning_left(0.01 * k)));
      (void)s.tick(0.01 * k);
    }
  };
  const auto silence = [&](int ticks) {
    for (int i = 0; i < ticks; ++i, ++k) (void)s.tick(0.01 * k);
  };
  stream(1, 3000);  // 30 s: sequence 3000
  ASSERT_FALSE(s.input_stale());
  stream(1, 10);  // restarted at once from 1: 2999 behind
  EXPECT_EQ(s.counters().stale_sequence, 0u);
  EXPECT_EQ(s.counters().sequence_resyncs, 1u);
  EXPECT_FALSE(s.input_stale());
  stream(11, 300);  // it goes on from there
  EXPECT_EQ(s.counters().stale_sequence, 0u);
  // Stopped for 2 s (the watchdog trips), restarted from 1, only 310 behind: taken at once.
  silence(200);
  ASSERT_TRUE(s.input_stale());
  stream(1, 2);
  EXPECT_EQ(s.counters().stale_sequence, 0u);
  EXPECT_EQ(s.counters().sequence_resyncs, 2u);
  EXPECT_FALSE(s.input_stale());
  stream(3, 300);
  // Restarted without a gap, 300 behind: dropped as late until the watchdog trips, then
  // followed; fresh again within the input timeout and a tick.
  const std::uint64_t dropped_before = s.counters().stale_sequence;
  const int timeout_ticks = static_cast<int>(std::lround(ServerSettings{}.input_timeout / 0.01));
  int fresh_after = -1;
  for (int i = 0; i < 3 * timeout_ticks && fresh_after < 0; ++i, ++k) {
    s.receive(input_packet(static_cast<std::uint32_t>(1 + i), turning_left(0.01 * k)));
    (void)s.tick(0.01 * k);
    if (i > 0 && !s.input_stale() && s.counters().sequence_resyncs == 3u) fresh_after = i;
  }
  EXPECT_GE(fresh_after, 0) << "still deaf after " << 3 * timeout_ticks << " ticks";
  EXPECT_LE(fresh_after, timeout_ticks + 2);
  EXPECT_GT(s.counters().stale_sequence, dropped_before);
}

TEST(MotionServer, TrackPreviewFromLivePositionsCuesAsTheOfflineChain) {
  // Native version 2 packets carry the position: in the server the lap memory closes its lap and
  // previews from lap 2, and every tick's command is the one the same chain computes offline on
  // the same samples (one packet per tick: the intake passes each unchanged).
  RunConfiguration config = default_configuration();
  config.mpc.prediction = ReferencePrediction::kTrack;
  const PlatformDescription platform = resolve_platform_description("generic-mid");
  MotionServer s(config, "mpc", platform, ServerSettings{});
  MotionCueingChain offline(
      config.input_limits, config.preprocessing,
      make_algorithm("mpc", config.washout, config.mpc, platform.limits, config.sample_time),
      platform.limits, config.sample_time);
  const double T = config.sample_time;
  const int ticks =
      static_cast<int>(2.5 * test_support::kOvalLapLength / (test_support::kOvalSpeed * T));
  double worst = 0.0;
  int compared = 0;
  for (int k = 0; k < ticks; ++k) {
    const VehicleSample v =
        test_support::oval_circuit_sample(test_support::kOvalSpeed * T * k, T * k, true);
    std::array<std::uint8_t, native::kInputPacketSizeV2> bytes{};
    native::encode_input({static_cast<std::uint32_t>(k + 1), v}, bytes);
    s.receive(bytes);
    (void)s.tick(T * k);
    const ChainTick& expected = offline.tick(v);
    const ChainTick* served = s.last_chain_tick();
    ASSERT_NE(served, nullptr) << k;
    for (int a = 0; a < kAxes; ++a)
      worst = std::max(
          worst, std::abs(served->command.axes[a].position - expected.command.axes[a].position));
    ++compared;
  }
  EXPECT_EQ(compared, ticks);
  EXPECT_LT(worst, 1e-12);
  ASSERT_NE(s.chain().track_preview(), nullptr);
  EXPECT_TRUE(s.chain().track_preview()->has_lap());
  EXPECT_EQ(s.chain().track_preview()->state(), TrackPreviewState::kPreviewing);
  EXPECT_NEAR(s.chain().track_preview()->lap_length(), test_support::kOvalLapLength, 1.0);
}

// A pause parks a hexapod and the chain starts again from neutral, but the lap memory describes
// the track: after the pause the lap still previews (before, the park dropped it and the next
// lap was a first lap again).
TEST(MotionServer, AParkedHexapodKeepsTheLapMemory) {
  RunConfiguration config = default_configuration();
  config.mpc.prediction = ReferencePrediction::kTrack;
  MotionServer s(config, "mpc", resolve_platform_description("generic-hexapod"), ServerSettings{});
  const double T = config.sample_time;
  std::uint32_t sequence = 0;
  double t = 0.0, along = 0.0;
  const auto send = [&](bool paused) {
    VehicleSample v = test_support::oval_circuit_sample(along, t, true);
    v.paused = paused;
    std::array<std::uint8_t, native::kInputPacketSizeV2> bytes{};
    native::encode_input({++sequence, v}, bytes);
    s.receive(bytes);
    (void)s.tick(t);
    t += T;
  };
  // 1.3 laps: the first lap closes.
  while (along < 1.3 * test_support::kOvalLapLength) {
    send(false);
    along += test_support::kOvalSpeed * T;
  }
  ASSERT_EQ(s.state(), MotionState::kCueing);
  const TrackPreview* memory = s.chain().track_preview();
  ASSERT_NE(memory, nullptr);
  ASSERT_TRUE(memory->has_lap());
  // Paused where it is until parked, and 1 s more.
  for (int k = 0; k < 3000 && s.state() != MotionState::kParked; ++k) send(true);
  ASSERT_EQ(s.state(), MotionState::kParked);
  for (int k = 0; k < 100; ++k) send(true);
  EXPECT_TRUE(memory->has_lap());
  // Going on: the platform starts and the memory previews again.
  for (int k = 0; k < 500; ++k) {
    send(false);
    along += test_support::kOvalSpeed * T;
  }
  EXPECT_EQ(s.state(), MotionState::kCueing);
  EXPECT_TRUE(memory->has_lap());
  EXPECT_EQ(memory->state(), TrackPreviewState::kPreviewing);
  EXPECT_NEAR(memory->lap_length(), test_support::kOvalLapLength, 1.0);
  EXPECT_EQ(memory->memories_dropped(), 0u);
}

TEST(SequenceFilter, DropsLatePacketsAndFollowsARestart) {
  SequenceFilter f(1000);
  using V = SequenceFilter::Verdict;
  EXPECT_EQ(f.admit(5000), V::kAccept);  // the first
  EXPECT_EQ(f.admit(5000), V::kStale);   // duplicate
  EXPECT_EQ(f.admit(4000), V::kStale);   // 1000 behind: late
  EXPECT_EQ(f.admit(5001), V::kAccept);
  EXPECT_EQ(f.admit(7000), V::kAccept);  // a loss: forward jumps are newer
  EXPECT_EQ(f.admit(5999), V::kResync);  // 1001 behind: a restart
  EXPECT_EQ(f.admit(6000), V::kAccept);
  EXPECT_EQ(f.admit(5990), V::kStale);
  f.expect_restart();
  EXPECT_EQ(f.admit(5990), V::kResync);  // anything after the watchdog
  EXPECT_EQ(f.admit(5990), V::kStale);   // and only the next one
  f.expect_restart();
  EXPECT_EQ(f.admit(5991), V::kAccept);  // newer anyway: not a resync
  EXPECT_EQ(f.admit(5990), V::kStale);   // the watchdog's arming was used up
  // The 32-bit wrap is order, not a restart.
  SequenceFilter w(1000);
  EXPECT_EQ(w.admit(0xFFFFFFFEu), V::kAccept);
  EXPECT_EQ(w.admit(0xFFFFFFFFu), V::kAccept);
  EXPECT_EQ(w.admit(0u), V::kAccept);
  EXPECT_EQ(w.admit(0xFFFFFFFFu), V::kStale);
  EXPECT_EQ(w.admit(0xFFFFF000u), V::kResync);  // 4097 behind across the wrap
}

TEST(PauseDebounce, APauseCountsOnlyOnceItHasLastedPauseAfter) {
  PauseDebounce d(0.5, 0.01);
  for (int i = 1; i < 50; ++i) EXPECT_FALSE(d.update(true)) << i;  // 0.49 s
  EXPECT_TRUE(d.update(true));                                     // 0.50 s
  EXPECT_TRUE(d.update(true));
  EXPECT_FALSE(d.update(false));  // over at once
  EXPECT_FALSE(d.update(true));   // and counted again from the start
  PauseDebounce at_once(0.0, 0.01);
  EXPECT_TRUE(at_once.update(true));
  EXPECT_FALSE(at_once.update(false));
  // The sum of many periods does not miss the threshold by rounding (0.1 s at 1 kHz).
  PauseDebounce fine(0.1, 0.001);
  int ticks = 1;
  while (!fine.update(true) && ticks < 1000) ++ticks;
  EXPECT_EQ(ticks, 100);
}

}  // namespace
}  // namespace mpcue
