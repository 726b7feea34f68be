// Classical washout against closed forms and physical sign tests (docs/design.md §2, §3.5).
#include "mpcue/cueing/classical_washout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mpcue/types.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

CueingReference force(double fx, double fy, double fz = 0.0) {
  CueingReference r;
  r.specific_force = {fx, fy, fz};
  return r;
}

TEST(ClassicalWashout, TranslationStepResponseMatchesClosedForm) {
  // Unit step of specific force, zeta = 1: X(s) = 1/((s+w)^2 (s+w_b)), whose inverse Laplace
  // transform by partial fractions is A e^{-w_b t} - A e^{-w t} + C t e^{-w t},
  // A = 1/(w - w_b)^2, C = 1/(w_b - w). Metres per (m/s^2): checks units and the filter.
  WashoutParameters p;
  p.sway = {1.0, 2.5, 1.0, 0.4};
  p.tilt.longitudinal_gain = 0.0;
  ClassicalWashout washout(p, kDt);
  const double w = 2.5, wb = 0.4, A = 1.0 / ((w - wb) * (w - wb)), C = 1.0 / (wb - w);
  double max_err = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const PlatformCommand cmd = washout.step(force(0.0, 1.0));
    const double t = k * kDt;
    const double expected = A * std::exp(-wb * t) - A * std::exp(-w * t) + C * t * std::exp(-w * t);
    max_err = std::max(max_err, std::abs(cmd[Axis::kSway].position - expected));
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(ClassicalWashout, SustainedStepLeavesNoResidualOffset) {
  // The prototype bug: a high-pass discretised naively and integrated twice drifted 0.15 m in
  // 30 s after a unit step. Here position, velocity and acceleration all return to zero.
  WashoutParameters p;
  p.surge = p.sway = {1.0, 2.5, 1.0, 0.5};
  ClassicalWashout washout(p, kDt);
  PlatformCommand cmd;
  double peak = 0.0;
  for (int k = 0; k < 6000; ++k) {
    cmd = washout.step(force(1.0, 1.0, 1.0));
    peak = std::max(peak, std::abs(cmd[Axis::kSurge].position));
    if (k == 3000) {
      for (Axis a : {Axis::kSurge, Axis::kSway, Axis::kHeave})
        EXPECT_LT(std::abs(cmd[a].position), 2e-3);
    }
  }
  EXPECT_GT(peak, 0.05);  // it did move
  for (Axis a : {Axis::kSurge, Axis::kSway, Axis::kHeave}) {
    EXPECT_LT(std::abs(cmd[a].position), 1e-5);
    EXPECT_LT(std::abs(cmd[a].velocity), 1e-5);
  }
}

TEST(ClassicalWashout, SustainedForwardAccelerationIsCuedNoseUp) {
  // docs/design.md §2: f_x > 0 is cued by theta < 0 so gravity presses the driver into the seat
  // back; in steady state the gravity component -g sin(theta) equals the sustained specific force
  // times the tilt gain.
  const WashoutParameters p;
  ClassicalWashout washout(p, kDt);
  PlatformCommand cmd;
  for (int k = 0; k < 3000; ++k) cmd = washout.step(force(1.0, 0.0));
  EXPECT_LT(cmd[Axis::kPitch].position, 0.0);
  EXPECT_NEAR(-kGravity * std::sin(cmd[Axis::kPitch].position) + cmd[Axis::kSurge].acceleration,
              p.tilt.longitudinal_gain, 1e-3);
  EXPECT_NEAR(cmd[Axis::kRoll].position, 0.0, 1e-12);
}

TEST(ClassicalWashout, SustainedLeftTurnIsCuedRightSideDown) {
  // f_y > 0 (left turn, the driver pressed to the right) is cued by phi > 0: f_y = g sin(phi).
  // Full lateral tilt (the shipped tuning has half) to test its sign and size.
  WashoutParameters p;
  p.tilt.lateral_gain = 1.0;
  ClassicalWashout washout(p, kDt);
  PlatformCommand cmd;
  for (int k = 0; k < 3000; ++k) cmd = washout.step(force(0.0, 1.5));
  EXPECT_GT(cmd[Axis::kRoll].position, 0.0);
  EXPECT_NEAR(kGravity * std::sin(cmd[Axis::kRoll].position), 1.5, 1e-3);
}

TEST(ClassicalWashout, TiltRateAndAccelerationStayWithinLimits) {
  WashoutParameters p;
  p.tilt.lateral_gain = 1.0;
  ClassicalWashout washout(p, kDt);
  double max_rate = 0.0, max_acc = 0.0;
  for (int k = 0; k < 4000; ++k) {
    // Hard square wave of +-4 m/s^2: the low-pass demands much more than 3 deg/s.
    const double f = ((k / 500) % 2 == 0) ? 4.0 : -4.0;
    const PlatformCommand cmd = washout.step(force(f, -f));
    max_rate = std::max(
        {max_rate, std::abs(cmd[Axis::kPitch].velocity), std::abs(cmd[Axis::kRoll].velocity)});
    max_acc = std::max({max_acc, std::abs(cmd[Axis::kPitch].acceleration),
                        std::abs(cmd[Axis::kRoll].acceleration)});
  }
  EXPECT_LE(max_rate, p.tilt.max_rate * (1.0 + 1e-9));
  EXPECT_GT(max_rate, 0.9 * p.tilt.max_rate);  // the limit was reached, so the test means something
  EXPECT_LE(max_acc, p.tilt.max_acceleration * (1.0 + 1e-9));
}

TEST(ClassicalWashout, RollAndPitchRatesStayWithinTheTiltRateLimitForAnyReference) {
  // The whole roll and pitch motion (tilt plus rotational channel) keeps the tilt-rate limit the
  // MPC keeps (mpc.max_tilt_rate), with bounded angular acceleration and finite values, for
  // random, extreme and non-finite references and for aggressive gains.
  WashoutParameters aggressive;
  aggressive.tilt.lateral_gain = 1.0;
  aggressive.roll.gain = aggressive.pitch.gain = 5.0;
  aggressive.roll.omega_n = aggressive.pitch.omega_n = 0.2;
  WashoutParameters slow;
  slow.tilt.max_rate = 0.01;
  slow.tilt.max_acceleration = 0.05;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const WashoutParameters& p : {WashoutParameters{}, aggressive, slow}) {
    ClassicalWashout washout(p, kDt);
    double max_rate = 0.0;
    double prev_rate[2] = {0.0, 0.0};
    for (int k = 0; k < 20000; ++k) {
      CueingReference r;
      const int phase = (k / 2000) % 5;
      const double scale = phase == 0 ? 3.0 : phase == 1 ? 1e3 : phase == 2 ? 30.0 : 1.0;
      if (phase == 3) {  // hard square waves, alternating every 0.7 s
        const double s = ((k / 70) % 2 == 0) ? 1.0 : -1.0;
        r.specific_force = {8.0 * s, -8.0 * s, 0.0};
        r.angular_velocity = {2.0 * s, -2.0 * s, s};
      } else {
        r.specific_force = {scale * unit(rng), scale * unit(rng), scale * unit(rng)};
        r.angular_velocity = {scale * unit(rng), scale * unit(rng), scale * unit(rng)};
      }
      if (phase == 4 && k % 97 == 0) r.specific_force.x() = NAN;
      if (phase == 4 && k % 89 == 0) r.angular_velocity.x() = INFINITY;
      const PlatformCommand cmd = washout.step(r);
      int i = 0;
      for (Axis a : {Axis::kRoll, Axis::kPitch}) {
        const AxisState& s = cmd[a];
        ASSERT_TRUE(std::isfinite(s.position) && std::isfinite(s.velocity) &&
                    std::isfinite(s.acceleration));
        ASSERT_LE(std::abs(s.velocity), p.tilt.max_rate * (1.0 + 1e-9)) << "step " << k;
        ASSERT_LE(std::abs(s.acceleration), p.tilt.max_acceleration * (1.0 + 1e-9));
        ASSERT_LE(std::abs(s.velocity - prev_rate[i]),
                  p.tilt.max_acceleration * kDt * (1.0 + 1e-9));
        prev_rate[i++] = s.velocity;
        max_rate = std::max(max_rate, std::abs(s.velocity));
      }
    }
    EXPECT_GT(max_rate, 0.99 * p.tilt.max_rate);  // the limit was reached: the test means something
  }
}

TEST(ClassicalWashout, SustainedForwardAccelerationIsCuedNoseUpDespitePitchRateNoise) {
  // With the rotational channel active (a zero-mean pitch and roll rate on top) the rate-limited
  // sum still tilts nose up for a sustained f_x > 0, and the gravity component settles at f_x.
  WashoutParameters p;
  p.pitch.gain = p.roll.gain = 1.0;
  ClassicalWashout washout(p, kDt);
  PlatformCommand cmd;
  for (int k = 0; k < 4000; ++k) {
    CueingReference r = force(1.0, 0.0);
    if (k < 2000)
      r.angular_velocity = {0.05 * std::sin(3.0 * k * kDt), 0.1 * std::sin(2.0 * k * kDt), 0.0};
    cmd = washout.step(r);
    if (k > 600) {
      EXPECT_LT(cmd[Axis::kPitch].position, 0.0) << "step " << k;
    }
  }
  EXPECT_NEAR(-kGravity * std::sin(cmd[Axis::kPitch].position) + cmd[Axis::kSurge].acceleration,
              p.tilt.longitudinal_gain, 1e-3);
}

TEST(ClassicalWashout, YawRateOnsetIsReproducedAndWashedOut) {
  // A/Omega = s/((s^2 + 2 zeta w s + w^2)(tau s + 1)): the rate starts continuous (zero), the
  // onset is reproduced after the smoothing lag tau (high frequencies pass), and the angle
  // returns to zero (no pole at the origin).
  WashoutParameters p;
  p.yaw = {1.0, 1.0, 1.0, 0.02};
  ClassicalWashout washout(p, kDt);
  CueingReference ref;
  ref.angular_velocity = {0.0, 0.0, 0.2};
  const PlatformCommand first = washout.step(ref);
  EXPECT_NEAR(first[Axis::kYaw].velocity, 0.0, 1e-12);
  EXPECT_NEAR(first[Axis::kYaw].position, 0.0, 1e-12);
  double peak_rate = 0.0;
  PlatformCommand cmd;
  for (int k = 1; k < 6000; ++k) {
    cmd = washout.step(ref);
    if (k < 30) peak_rate = std::max(peak_rate, cmd[Axis::kYaw].velocity);
  }
  EXPECT_GT(peak_rate, 0.85 * 0.2);
  EXPECT_LE(peak_rate, 0.2);
  EXPECT_LT(std::abs(cmd[Axis::kYaw].position), 1e-6);
}

TEST(ClassicalWashout, OutputsAreConsistentKinematics) {
  // Velocity is the derivative of position and acceleration of velocity (checked by finite
  // differences on a smooth input): the platform gets a physically consistent command.
  ClassicalWashout washout(WashoutParameters{}, kDt);
  PlatformCommand prev = washout.step(force(0.0, 0.0));
  double worst = 0.0;
  for (int k = 1; k < 2000; ++k) {
    const double f = 2.0 * std::sin(0.8 * k * kDt);
    const PlatformCommand cmd = washout.step(force(f, 0.0));
    const double v_fd = (cmd[Axis::kSurge].position - prev[Axis::kSurge].position) / kDt;
    const double v_mid = 0.5 * (cmd[Axis::kSurge].velocity + prev[Axis::kSurge].velocity);
    worst = std::max(worst, std::abs(v_fd - v_mid));
    prev = cmd;
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(ClassicalWashout, PausedWashesOutAndNonFiniteIsIgnored) {
  ClassicalWashout washout(WashoutParameters{}, kDt);
  for (int k = 0; k < 200; ++k) (void)washout.step(force(3.0, 3.0));
  CueingReference paused = force(3.0, 3.0);
  paused.paused = true;
  PlatformCommand cmd;
  for (int k = 0; k < 6000; ++k) cmd = washout.step(paused);
  for (const AxisState& a : cmd.axes) EXPECT_LT(std::abs(a.position), 1e-4);
  cmd = washout.step(force(NAN, INFINITY));
  for (const AxisState& a : cmd.axes) {
    EXPECT_TRUE(std::isfinite(a.position));
    EXPECT_TRUE(std::isfinite(a.velocity));
    EXPECT_TRUE(std::isfinite(a.acceleration));
  }
}

TEST(ClassicalWashout, RejectsInvalidParameters) {
  WashoutParameters p;
  p.sway.omega_n = 0.0;
  EXPECT_THROW(ClassicalWashout(p, kDt), std::invalid_argument);
  EXPECT_THROW(ClassicalWashout(WashoutParameters{}, 0.0), std::invalid_argument);
}

TEST(ClassicalWashout, StepDoesNotAllocate) {
  // The tick is real-time code: the rate-limited roll and pitch trackers included, through the
  // limits (a large, fast-changing reference) and a pause.
  ClassicalWashout washout(WashoutParameters{}, kDt);
  (void)washout.step(force(1.0, 2.0));
  const long before = test_support::allocations();
  for (int k = 0; k < 500; ++k) {
    CueingReference r = force(20.0 * std::sin(0.3 * k), 20.0 * std::cos(0.2 * k));
    r.angular_velocity = {std::sin(0.5 * k), std::cos(0.4 * k), 0.5};
    r.paused = k > 400;
    (void)washout.step(r);
  }
  EXPECT_EQ(test_support::allocations(), before);
  std::vector<int> v(3);  // the counter counts
  EXPECT_GT(test_support::allocations(), before);
}

}  // namespace
}  // namespace mpcue
