// The platform output stage (platform_output.hpp): the tail offline runs and serve share. Its
// guarantee over random, spiky, huge and non-finite command streams checked against the actuator
// limits and the legs' own kinematics; an offline-started stage equal, bit for bit, to the
// actuator envelope used alone (the tail offline runs assembled before); the Cartesian pass-
// through; and the one intervention counter the final limiter and the envelope share.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "mpcue/platform/actuator_envelope.hpp"
#include "mpcue/platform/intervention_counter.hpp"
#include "mpcue/platform/platform_output.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

constexpr double kT = 0.01;

// Commands of several kinds by turns: smooth-ish random poses around the box, spikes, huge
// values and (if `non_finite`) NaN and infinities. Not clipped to anything.
class Commands {
 public:
  Commands(const PlatformLimits& box, unsigned seed, bool non_finite)
      : box_(box), rng_(seed), non_finite_(non_finite) {}

  PlatformCommand next() {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> kind(0, non_finite_ ? 9 : 7);
    if (k_++ % 50 == 0) mode_ = kind(rng_);
    PlatformCommand c;
    for (int i = 0; i < kAxes; ++i) {
      const AxisLimits& l = box_.axes[i];
      const double half = 0.5 * (l.max_position - l.min_position);
      AxisState& s = c.axes[i];
      switch (mode_) {
        case 0:
        case 1:
        case 2:  // inside and around the box, rates up to the limits and beyond
          s = {1.3 * half * u(rng_), 1.5 * l.max_velocity * u(rng_),
               1.5 * l.max_acceleration * u(rng_)};
          break;
        case 3:
        case 4:  // held at an end of the box (legs at or past their strokes)
          s = {(i % 2 ? l.max_position : l.min_position) * 1.2, 0.0, 0.0};
          break;
        case 5:  // spikes
          s = {100.0 * u(rng_), 1e3 * u(rng_), 1e4 * u(rng_)};
          break;
        case 6:  // huge
          s = {1e300 * u(rng_), -1e300, 1e300};
          break;
        case 7:  // neutral at rest
          s = {};
          break;
        case 8:
          s = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
          break;
        default:
          s = {0.0, std::numeric_limits<double>::infinity(), 0.0};
          break;
      }
    }
    return c;
  }

 private:
  PlatformLimits box_;
  std::mt19937 rng_;
  bool non_finite_;
  int mode_ = 0;
  long k_ = 0;
};

bool finite(const ActuatorCommand& a) {
  for (const LegState& l : a.legs)
    if (!(std::isfinite(l.length) && std::isfinite(l.velocity) && std::isfinite(l.acceleration)))
      return false;
  for (const AxisState& s : a.pose.axes)
    if (!(std::isfinite(s.position) && std::isfinite(s.velocity) && std::isfinite(s.acceleration)))
      return false;
  return true;
}

// Every leg inside the geometry's limits (read from the geometry, not the envelope), and the
// pose the one the legs give: the inverse kinematics of the pose are the legs' lengths.
void expect_safe(const HexapodGeometry& g, const ActuatorCommand& a, bool pose_found, long tick) {
  ASSERT_TRUE(finite(a)) << tick;
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& l = g.actuators[i];
    ASSERT_GE(a.legs[i].length, l.min_length) << tick;
    ASSERT_LE(a.legs[i].length, l.max_length) << tick;
    ASSERT_LE(std::abs(a.legs[i].velocity), l.max_velocity) << tick;
    ASSERT_LE(std::abs(a.legs[i].acceleration), l.max_acceleration) << tick;
  }
  if (!pose_found) return;
  const LegVector lengths = HexapodKinematics(g).leg_lengths(pose_of(a.pose));
  for (int i = 0; i < kLegs; ++i) ASSERT_NEAR(lengths[i], a.legs[i].length, 1e-9) << tick;
}

TEST(PlatformOutput, EveryOutputIsFiniteInsideTheLegLimitsAndThePoseOfTheLegs) {
  for (const std::string& name : hexapod_preset_names()) {
    SCOPED_TRACE(name);
    const HexapodGeometry g = hexapod_preset(name);
    const PlatformLimits box = platform_preset(name);
    for (const PlatformStart start : {PlatformStart::kCueing, PlatformStart::kParked}) {
      PlatformOutput out(box, g, kT, start);
      Commands commands(box, 7u + static_cast<unsigned>(start), true);
      std::uint64_t fk_failures = 0;
      for (long k = 0; k < 20000; ++k) {
        // A live rig: started, parked now and then, stopped once.
        if (start == PlatformStart::kParked) {
          if (out.state() == MotionState::kParked) out.request_start();
          if (k % 3000 == 2999) out.request_park();
          if (k == 15000) out.emergency_stop();
          if (out.state() == MotionState::kStopped) out.request_park();
        }
        const PlatformCommand c = commands.next();
        const ActuatorCommand& a = out.tick(out.accepts_command() ? &c : nullptr);
        const bool found = out.interventions().forward_kinematics_failures == fk_failures;
        fk_failures = out.interventions().forward_kinematics_failures;
        expect_safe(g, a, found, k);
      }
    }
  }
}

TEST(PlatformOutput, StartedForAnOfflineRunItIsTheActuatorEnvelopeAlone) {
  // What run_offline assembled by hand before: the envelope, from neutral, every tick.
  for (const std::string& name : hexapod_preset_names()) {
    SCOPED_TRACE(name);
    const HexapodGeometry g = hexapod_preset(name);
    const PlatformLimits box = platform_preset(name);
    PlatformOutput out(box, g, kT, PlatformStart::kCueing);
    ActuatorEnvelope alone(g, kT);
    EXPECT_EQ(out.state(), MotionState::kCueing);
    Commands commands(box, 3u, false);  // the chain's command is always finite
    for (long k = 0; k < 20000; ++k) {
      ASSERT_TRUE(out.accepts_command());
      const PlatformCommand c = commands.next();
      const ActuatorCommand& a = out.tick(&c, true);
      const ActuatorCommand& b = alone.limit(c);
      for (int i = 0; i < kLegs; ++i) {
        ASSERT_EQ(a.legs[i].length, b.legs[i].length) << k;
        ASSERT_EQ(a.legs[i].velocity, b.legs[i].velocity) << k;
        ASSERT_EQ(a.legs[i].acceleration, b.legs[i].acceleration) << k;
      }
      for (int i = 0; i < kAxes; ++i) {
        ASSERT_EQ(a.pose.axes[i].position, b.pose.axes[i].position) << k;
        ASSERT_EQ(a.pose.axes[i].velocity, b.pose.axes[i].velocity) << k;
        ASSERT_EQ(a.pose.axes[i].acceleration, b.pose.axes[i].acceleration) << k;
      }
      ASSERT_EQ(a.limited, b.limited) << k;
    }
    EXPECT_GT(alone.hits().ticks, 0u);  // the streams do make the envelope act
    EXPECT_EQ(out.interventions().ticks, alone.hits().ticks);
    EXPECT_EQ(out.interventions().episodes, alone.hits().episodes);
    EXPECT_EQ(out.interventions().leg_ticks, alone.hits().leg_ticks);
    EXPECT_EQ(out.interventions().leg_episodes, alone.hits().leg_episodes);
    EXPECT_EQ(out.interventions().forward_kinematics_failures,
              alone.hits().forward_kinematics_failures);
  }
}

TEST(PlatformOutput, ALiveHexapodStartsParkedAndTakesNoCommandUntilStarted) {
  const HexapodGeometry g = hexapod_preset("generic-hexapod");
  PlatformOutput out(platform_preset("generic-hexapod"), g, kT);
  EXPECT_EQ(out.state(), MotionState::kParked);
  EXPECT_FALSE(out.accepts_command());
  const LegVector park = HexapodKinematics(g).park_lengths();
  for (int i = 0; i < kLegs; ++i) EXPECT_DOUBLE_EQ(out.command().legs[i].length, park[i]);
  out.request_start();
  int ticks = 0;
  while (!out.accepts_command() && ticks < 1000) {
    (void)out.tick(nullptr);
    ++ticks;
  }
  // The 3 s start ramp, then cueing at neutral, at rest.
  EXPECT_NEAR(ticks * kT, SupervisorConfig{}.start_duration, 2 * kT);
  EXPECT_EQ(out.state(), MotionState::kCueing);
  for (const AxisState& s : out.command().pose.axes) EXPECT_NEAR(s.position, 0.0, 1e-9);
}

TEST(PlatformOutput, ACartesianPlatformPassesTheFinalCommandThrough) {
  const PlatformLimits box = platform_preset("generic-mid");
  PlatformOutput out(box, std::nullopt, kT);
  EXPECT_FALSE(out.has_hexapod());
  EXPECT_EQ(out.envelope(), nullptr);
  EXPECT_EQ(out.state(), MotionState::kCueing);
  Commands commands(box, 5u, false);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(out.accepts_command());
    const PlatformCommand c = commands.next();
    const bool limited = k % 3 == 0;
    const ActuatorCommand& a = out.tick(&c, limited);
    for (int i = 0; i < kAxes; ++i) {
      ASSERT_EQ(a.pose.axes[i].position, c.axes[i].position);
      ASSERT_EQ(a.pose.axes[i].velocity, c.axes[i].velocity);
      ASSERT_EQ(a.pose.axes[i].acceleration, c.axes[i].acceleration);
    }
    ASSERT_EQ(a.limited, limited);
    for (const LegState& l : a.legs) ASSERT_EQ(l.length, 0.0);  // no legs
  }
  EXPECT_EQ(out.interventions().ticks, 0u);
}

TEST(PlatformOutput, InvalidSettingsAreRejected) {
  const PlatformLimits box = platform_preset("generic-hexapod");
  const HexapodGeometry g = hexapod_preset("generic-hexapod");
  EXPECT_THROW(PlatformOutput(box, g, 0.0), std::invalid_argument);
  EXPECT_THROW(PlatformOutput(box, std::nullopt, std::nan("")), std::invalid_argument);
  EXPECT_THROW(PlatformOutput(PlatformLimits{}, std::nullopt, kT), std::invalid_argument);
  SupervisorConfig bad;
  bad.start_duration = -1.0;
  EXPECT_THROW(PlatformOutput(box, g, kT, PlatformStart::kParked, bad), std::invalid_argument);
}

TEST(InterventionCounter, CountsTicksAndEpisodesPerChannelAndOverall) {
  std::array<std::uint64_t, 2> ticks{}, episodes{};
  std::uint64_t any_ticks = 0, any_episodes = 0;
  const InterventionCounts<2> counts{ticks, episodes, any_ticks, any_episodes};
  InterventionCounter<2> counter;
  // Channel 0: hit, hit, -, hit; channel 1: -, hit, hit, -. Any: four ticks in one run.
  counter.count({true, false}, counts);
  counter.count({true, true}, counts);
  counter.count({false, true}, counts);
  counter.count({true, false}, counts);
  EXPECT_EQ(ticks, (std::array<std::uint64_t, 2>{3, 2}));
  EXPECT_EQ(episodes, (std::array<std::uint64_t, 2>{2, 1}));
  EXPECT_EQ(any_ticks, 4u);
  EXPECT_EQ(any_episodes, 1u);
  EXPECT_TRUE(counter.altered(0));
  EXPECT_FALSE(counter.altered(1));
  counter.count({false, false}, counts);
  EXPECT_FALSE(counter.altered());
  counter.count({false, true}, counts);
  EXPECT_EQ(any_episodes, 2u);
  EXPECT_EQ(episodes[1], 2u);
  counter.reset();
  counter.count({false, true}, counts);  // after a reset a hit starts an episode
  EXPECT_EQ(episodes[1], 3u);
}

}  // namespace
}  // namespace mpcue
