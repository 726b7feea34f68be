// Every transition of the start/park/stop state machine, and the quintic ramp's boundary
// conditions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "mpcue/platform/final_limiter.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/motion_supervisor.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/allocation_counter.hpp"
#include "support/hexapod_truth.hpp"

namespace mpcue {
namespace {

constexpr double kT = 0.01;
const PlatformCommand kNeutral{};  // the cueing chain at rest

void expect_legs_at(const ActuatorCommand& c, const LegVector& L, double tol) {
  for (int i = 0; i < kLegs; ++i) {
    EXPECT_NEAR(c.legs[i].length, L[i], tol) << i;
    EXPECT_EQ(c.legs[i].velocity, 0.0) << i;
  }
}

// Runs `ticks` ticks with `cueing` (may be null); returns the last output.
const ActuatorCommand& run(MotionSupervisor& s, int ticks, const PlatformCommand* cueing) {
  const ActuatorCommand* out = &s.envelope().command();
  for (int k = 0; k < ticks; ++k) out = &s.tick(cueing);
  return *out;
}

TEST(QuinticRamp, BoundaryConditions) {
  PlatformCommand from;
  from.axes[2] = {-0.2, 0.1, -0.5};
  PoseVector to = PoseVector::Zero();
  to[3] = 0.1;
  const QuinticRamp r(from, to, 2.0);
  const PlatformCommand a = r.at(0.0), b = r.at(2.0);
  EXPECT_NEAR(a.axes[2].position, -0.2, 1e-15);
  EXPECT_NEAR(a.axes[2].velocity, 0.1, 1e-15);
  EXPECT_NEAR(a.axes[2].acceleration, -0.5, 1e-15);
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_NEAR(b.axes[k].position, to[k], 1e-12);
    EXPECT_NEAR(b.axes[k].velocity, 0.0, 1e-12);
    EXPECT_NEAR(b.axes[k].acceleration, 0.0, 1e-12);
  }
  // Rest to rest: symmetric about the midpoint, peak speed 15 h / (8 D) (the quintic's).
  const QuinticRamp rest(PlatformCommand{}, to, 2.0);
  EXPECT_NEAR(rest.at(1.0).axes[3].position, 0.05, 1e-15);
  EXPECT_NEAR(rest.at(1.0).axes[3].velocity, 15.0 * 0.1 / 16.0, 1e-15);
  // Derivatives consistent with positions (central differences).
  const double h = 1e-5, t = 0.7;
  EXPECT_NEAR(r.at(t).axes[2].velocity,
              (r.at(t + h).axes[2].position - r.at(t - h).axes[2].position) / (2 * h), 1e-8);
  EXPECT_NEAR(r.at(t).axes[2].acceleration,
              (r.at(t + h).axes[2].velocity - r.at(t - h).axes[2].velocity) / (2 * h), 1e-8);
}

class Supervisor : public ::testing::TestWithParam<std::string> {
 protected:
  HexapodGeometry geometry = hexapod_preset(GetParam());
  MotionSupervisor supervisor{geometry, kT};
  LegVector park = supervisor.envelope().kinematics().park_lengths();
  LegVector neutral = supervisor.envelope().kinematics().neutral_lengths();
};

TEST_P(Supervisor, StartsParkedAndHolds) {
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  const PlatformCommand wild = command_at_rest(PoseVector::Constant(0.3));
  expect_legs_at(run(supervisor, 100, &wild), park, 0.0);  // cueing is ignored when parked
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  supervisor.request_park();
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
}

TEST_P(Supervisor, StartRampsSmoothlyToNeutralThenCues) {
  supervisor.request_start();
  EXPECT_EQ(supervisor.state(), MotionState::kStarting);
  supervisor.request_start();  // ignored: already starting
  double previous_heave = geometry.park[2], previous_velocity = 0.0;
  int ticks = 0;
  while (supervisor.state() == MotionState::kStarting && ticks < 1000) {
    const ActuatorCommand& out = supervisor.tick(nullptr);
    ++ticks;
    const double z = out.pose.axes[2].position, v = out.pose.axes[2].velocity;
    EXPECT_GE(z, previous_heave - 1e-12);  // monotonic rise from park
    EXPECT_LE(std::abs(v - previous_velocity), 0.01);
    previous_heave = z;
    previous_velocity = v;
  }
  EXPECT_EQ(supervisor.state(), MotionState::kCueing);
  EXPECT_NEAR(ticks * kT, 3.0, 1.5 * kT);
  expect_legs_at(supervisor.envelope().command(), neutral, 1e-12);
  EXPECT_EQ(supervisor.envelope().hits().ticks, 0u);
  // Cueing commands now reach the envelope (and pass, being small and smooth).
  PlatformCommand c;
  c.axes[0] = {0.0, 0.01, 0.0};
  c.axes[0].position = 0.0001;
  const ActuatorCommand& out = supervisor.tick(&c);
  EXPECT_EQ(out.pose.axes[0].position, 0.0001);
}

TEST_P(Supervisor, ParkOnRequestFromCueing) {
  supervisor.request_start();
  run(supervisor, 400, &kNeutral);
  ASSERT_EQ(supervisor.state(), MotionState::kCueing);
  PlatformCommand c;
  for (int k = 0; k < 100; ++k) {
    const double t = k * kT;
    c.axes[1] = {0.02 * std::sin(t), 0.02 * std::cos(t), -0.02 * std::sin(t)};
    (void)supervisor.tick(&c);
  }
  supervisor.request_park();
  EXPECT_EQ(supervisor.state(), MotionState::kParking);
  run(supervisor, 400, &c);
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  expect_legs_at(supervisor.envelope().command(), park, 1e-9);
}

TEST_P(Supervisor, ParkWhenTheInputStops) {
  supervisor.request_start();
  run(supervisor, 400, &kNeutral);
  PlatformCommand c;
  c.axes[0] = {0.0, 0.0, 0.0};
  run(supervisor, 10, &c);
  ASSERT_EQ(supervisor.state(), MotionState::kCueing);
  run(supervisor, 15, nullptr);  // 0.15 s < input_timeout: still cueing (holding)
  EXPECT_EQ(supervisor.state(), MotionState::kCueing);
  run(supervisor, 10, nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kParking);
  run(supervisor, 400, nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  expect_legs_at(supervisor.envelope().command(), park, 1e-9);
  // A non-finite command counts as no command.
  supervisor.request_start();
  run(supervisor, 400, &kNeutral);
  PlatformCommand bad;
  bad.axes[4].position = NAN;
  run(supervisor, 30, &bad);
  EXPECT_EQ(supervisor.state(), MotionState::kParking);
}

TEST_P(Supervisor, EmergencyStopBrakesThenParksOnRequest) {
  supervisor.request_start();
  run(supervisor, 400, &kNeutral);
  // Heave upwards at 0.3 m/s, then stop.
  PlatformCommand c;
  for (int k = 0; k < 30; ++k) {
    c.axes[2] = {0.3 * k * kT, 0.3, 0.0};
    (void)supervisor.tick(&c);
  }
  ASSERT_GT(std::abs(supervisor.envelope().command().legs[0].velocity), 0.05);
  supervisor.emergency_stop();
  EXPECT_EQ(supervisor.state(), MotionState::kEmergencyStop);
  int ticks = 0;
  while (supervisor.state() == MotionState::kEmergencyStop && ticks < 1000) {
    const ActuatorCommand& out = supervisor.tick(&c);  // cueing is ignored while stopping
    ++ticks;
    for (int i = 0; i < kLegs; ++i) ASSERT_LE(out.legs[i].length, geometry.actuators[i].max_length);
  }
  EXPECT_EQ(supervisor.state(), MotionState::kStopped);
  EXPECT_LT(ticks * kT, 0.2);  // 0.3 m/s at 10 m/s^2 and 400 m/s^3: well under 0.1 s
  EXPECT_TRUE(supervisor.envelope().at_rest());
  supervisor.request_start();  // ignored: not parked
  EXPECT_EQ(supervisor.state(), MotionState::kStopped);
  supervisor.emergency_stop();
  EXPECT_EQ(supervisor.state(), MotionState::kStopped);
  supervisor.request_park();
  EXPECT_EQ(supervisor.state(), MotionState::kParking);
  run(supervisor, 400, nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  expect_legs_at(supervisor.envelope().command(), park, 1e-9);
}

TEST_P(Supervisor, EmergencyStopWhileParkedOrStarting) {
  supervisor.emergency_stop();
  (void)supervisor.tick(nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kStopped);
  supervisor.request_park();
  run(supervisor, 400, nullptr);
  ASSERT_EQ(supervisor.state(), MotionState::kParked);
  supervisor.request_start();
  run(supervisor, 100, nullptr);
  supervisor.request_park();  // a start can be abandoned
  EXPECT_EQ(supervisor.state(), MotionState::kParking);
  run(supervisor, 400, nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
}

TEST_P(Supervisor, TicksDoNotAllocate) {
  const long before = test_support::allocations();
  supervisor.request_start();
  run(supervisor, 400, &kNeutral);
  PlatformCommand c;
  c.axes[2] = {0.5, 1.0, 0.0};  // far outside: the envelope intervenes
  run(supervisor, 100, &c);
  supervisor.emergency_stop();
  run(supervisor, 100, &c);
  supervisor.request_park();
  run(supervisor, 400, nullptr);
  EXPECT_EQ(supervisor.state(), MotionState::kParked);
  EXPECT_EQ(test_support::allocations(), before);
}

// Issue 9, item 12: the guarantee docs/platform.md ("What every output guarantees") states,
// checked on every output of hostile streams: the final limiter's output of steps between
// (and past) the box's corners (what an MPC makes of a 5 g step), random jumps, NaN bursts,
// with input losses (braking), parks, restarts and emergency stops. Always: every leg finite and
// inside its stroke, velocity and acceleration limits, and the pose the one those legs take
// (inverse kinematics of the pose, written in the test, gives the legs' lengths and rates).
// While cueing and not altered by the envelope: the pose is the limiter's command, bit for bit,
// so inside the Cartesian box with its velocity and acceleration limits. Altered (a leg braked
// or tracking): no Cartesian bound is promised, and the stream shows why.
TEST_P(Supervisor, EveryOutputKeepsTheDocumentedGuarantee) {
  const PlatformLimits box = platform_preset(GetParam());
  FinalLimiter limiter(box, kT);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sign(-1.0, 1.0);
  PlatformCommand target;
  int lost = 0;
  std::size_t cueing_unaltered = 0, altered_over_box = 0;
  double worst_length = 0.0, worst_rate = 0.0;
  supervisor.request_start();
  for (int k = 0; k < 40'000; ++k) {
    const double u = unit(rng);
    if (u < 0.01) {  // a step: mostly well inside the box, one in four to 1.5 times past a corner
      const bool extreme = unit(rng) < 0.25;
      for (int a = 0; a < kAxes; ++a) {
        const AxisLimits& l = box.axes[static_cast<std::size_t>(a)];
        const double s = sign(rng) * (extreme ? 1.5 : 0.3);
        target.axes[static_cast<std::size_t>(a)] = {
            s > 0 ? s * l.max_position : -s * l.min_position, 0.0, 0.0};
      }
    } else if (u < 0.012) {
      for (AxisState& a : target.axes) a = {std::nan(""), 0.0, 0.0};  // a NaN burst
    } else if (u < 0.013) {
      lost = static_cast<int>(5 + 50 * unit(rng));  // input lost: the legs brake
    } else if (u < 0.0133) {
      supervisor.emergency_stop();
    } else if (u < 0.0136) {
      supervisor.request_park();
    }
    if (supervisor.state() == MotionState::kStopped) supervisor.request_park();
    if (supervisor.state() == MotionState::kParked) supervisor.request_start();
    const PlatformCommand command = limiter.limit(target);
    const bool has_input = lost == 0;
    if (lost > 0) --lost;
    const bool cueing = supervisor.state() == MotionState::kCueing;  // the state it ticks in
    const ActuatorCommand& out = supervisor.tick(has_input ? &command : nullptr);
    for (int i = 0; i < kLegs; ++i) {
      const ActuatorLimits& a = geometry.actuators[i];
      const LegState& l = out.legs[i];
      ASSERT_TRUE(l.length >= a.min_length && l.length <= a.max_length) << k << " leg " << i;
      ASSERT_LE(std::abs(l.velocity), a.max_velocity) << k << " leg " << i;
      ASSERT_LE(std::abs(l.acceleration), a.max_acceleration) << k << " leg " << i;
    }
    ASSERT_TRUE(is_finite(out.pose)) << k;
    const PoseVector q = pose_of(out.pose);
    PoseVector dq;
    for (int a = 0; a < kAxes; ++a) dq[a] = out.pose.axes[static_cast<std::size_t>(a)].velocity;
    const LegVector L = test::leg_lengths_of(geometry, q), dL = test::leg_rates_of(geometry, q, dq);
    for (int i = 0; i < kLegs; ++i) {
      worst_length = std::max(worst_length, std::abs(L[i] - out.legs[i].length));
      worst_rate = std::max(worst_rate, std::abs(dL[i] - out.legs[i].velocity));
    }
    if (cueing && !out.limited && has_input && is_finite(command)) {
      ++cueing_unaltered;
      ASSERT_TRUE(contains(box, out.pose, 0.0)) << k;
      for (int a = 0; a < kAxes; ++a)
        ASSERT_EQ(out.pose.axes[static_cast<std::size_t>(a)].position,
                  command.axes[static_cast<std::size_t>(a)].position);
    }
    if (out.limited && !contains(box, out.pose, 1e-9)) ++altered_over_box;
  }
  EXPECT_LT(worst_length, 1e-6) << "m: the pose is not the one the legs take";
  EXPECT_LT(worst_rate, 1e-6) << "m/s: the pose's rates are not those of the legs";
  EXPECT_EQ(supervisor.envelope().hits().forward_kinematics_failures, 0u);
  EXPECT_GT(cueing_unaltered, 1000u);  // the Cartesian part of the guarantee was exercised
  // And the caveat is needed: braked or tracking legs do take the pose out of the box.
  EXPECT_GT(altered_over_box, 0u);
  std::printf("%s: %zu unaltered cueing outputs in the box; %zu altered outputs outside it\n",
              GetParam().c_str(), cueing_unaltered, altered_over_box);
}

INSTANTIATE_TEST_SUITE_P(Both, Supervisor, ::testing::Values("generic-hexapod", "dim-hexapod"));

TEST(SupervisorSettings, Rejected) {
  SupervisorConfig c;
  c.start_duration = 0.0;
  EXPECT_THROW(MotionSupervisor(dim_hexapod_geometry(), kT, c), std::invalid_argument);
  c = {};
  c.input_timeout = NAN;
  EXPECT_THROW(MotionSupervisor(dim_hexapod_geometry(), kT, c), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
