// The side-slip feature through the whole chain (validation, pre-processing, MPC, final limiter,
// actuator envelope) on inputs whose "side slip" no car makes: a lasting mismatch between f_y
// and v_x r must not turn into full yaw and sway (issue 9, item 1). Bounds are physical: a few
// degrees of yaw, far from the platform's travel; baseline mode (no side-slip terms) is the yard
// stick of what the classical path does with the same drive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "mpcue/platform/presets.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

double smooth_ramp(double t, double start, double length) {
  return std::clamp((t - start) / length, 0.0, 1.0);
}

// A straight at 20 m/s, then over 1 s into a steady left turn of 6 m/s^2 held for 20 s, with the
// yaw rate sent with the wrong sign (r = -a_y / v_x, what a wrong adapter sign gives): eq. 12
// then reads v_y' = a_y - v_x r = 12 m/s^2 for 20 s, while the reported v_y stays 0.
std::vector<VehicleSample> flipped_yaw_sign_turn() {
  std::vector<VehicleSample> s;
  for (int k = 0; k * kDt < 22.0; ++k) {
    VehicleSample v;
    v.t = k * kDt;
    const double x = smooth_ramp(v.t, 1.0, 1.0);
    v.specific_force = {0.0, 6.0 * x, kGravity};
    v.angular_velocity = {0.0, 0.0, -0.3 * x};
    v.velocity = {20.0, 0.0, 0.0};
    s.push_back(v);
  }
  return s;
}

RunResult run(const std::vector<VehicleSample>& samples, PreprocessingMode mode,
              const std::string& platform) {
  RunSettings settings;
  settings.algorithm = "mpc";
  settings.config.preprocessing = mode == PreprocessingMode::kSideSlip
                                      ? PreprocessingParameters::side_slip()
                                      : PreprocessingParameters::baseline();
  settings.platform = platform_preset(platform);
  const std::vector<std::string> hexapods = hexapod_preset_names();
  if (std::find(hexapods.begin(), hexapods.end(), platform) != hexapods.end())
    settings.hexapod = hexapod_preset(platform);
  return run_offline(make_drive("test", samples, kDt), settings);
}

double max_abs(const RunResult& r, Axis axis) {
  double m = 0.0;
  for (const TickRecord& t : r.ticks) m = std::max(m, std::abs(t.chain.command[axis].position));
  return m;
}

TEST(SideSlipPlausibility, FlippedYawSignSteadyTurnStaysWithinAFewDegreesOfYaw) {
  // Before the fix: 0.50 rad of yaw (limit 0.51), 0.30 m of sway and ~2000 ticks of actuator
  // envelope interventions; baseline mode: 0.05 rad. (With the guess weights, which wash the
  // platform's velocity out harder, 0.150 rad and 0.051 m late: the bounds are 0.16 and 0.06.)
  const std::vector<VehicleSample> drive = flipped_yaw_sign_turn();
  const RunResult slip = run(drive, PreprocessingMode::kSideSlip, "generic-hexapod");
  const RunResult base = run(drive, PreprocessingMode::kBaseline, "generic-hexapod");
  const double yaw_limit = platform_preset("generic-hexapod")[Axis::kYaw].max_position;
  EXPECT_LE(max_abs(slip, Axis::kYaw), 0.16) << "yaw limit " << yaw_limit;
  EXPECT_LE(max_abs(base, Axis::kYaw), 0.16);
  // The side-slip terms fade out: after the first seconds the platform is back near neutral
  // for the 18 s of mismatch that follow, like the baseline.
  double late_yaw = 0.0, late_sway = 0.0;
  for (const TickRecord& t : slip.ticks)
    if (t.input.t > 8.0) {
      late_yaw = std::max(late_yaw, std::abs(t.chain.command[Axis::kYaw].position));
      late_sway = std::max(late_sway, std::abs(t.chain.command[Axis::kSway].position));
    }
  EXPECT_LE(late_yaw, 0.05);
  EXPECT_LE(late_sway, 0.06);
  // The envelope acts only during the onset, not for the whole turn (20 s = 2000 ticks).
  EXPECT_LE(slip.actuator_hits.ticks, 500u);
  EXPECT_EQ(slip.limit_violations, 0u);
  EXPECT_EQ(slip.actuator_violations, 0u);
}

TEST(SideSlipPlausibility, LateralOnlyFiveGStepDoesNotTakeYawToItsLimit) {
  // f_y steps from 0 to 5 g at 20 m/s with no yaw rate: all of it reads as v_y' (eq. 12), a
  // side slip no car makes. Before the fix the yaw went to 0.34 rad (limit 0.35).
  std::vector<VehicleSample> drive;
  for (int k = 0; k * kDt < 15.0; ++k) {
    VehicleSample v;
    v.t = k * kDt;
    v.specific_force = {0.0, v.t >= 1.0 ? 5.0 * kGravity : 0.0, kGravity};
    v.velocity = {20.0, 0.0, 0.0};
    drive.push_back(v);
  }
  const RunResult r = run(drive, PreprocessingMode::kSideSlip, "generic-mid");
  const double yaw_limit = platform_preset("generic-mid")[Axis::kYaw].max_position;
  EXPECT_LE(max_abs(r, Axis::kYaw), 0.25 * yaw_limit);
  EXPECT_EQ(r.limit_violations, 0u);
}

TEST(SideSlipPlausibility, BankedStraightRoadSentWithoutAttitudeBarelyYaws) {
  // A straight on a 10 deg bank, no attitude in the samples: f_y = g sin(10 deg) = 1.7 m/s^2
  // is read as a lasting v_y' (flat ground assumed), while nothing yaws. Before the fix the
  // platform yawed 0.134 rad; baseline mode does not yaw at all.
  std::vector<VehicleSample> drive;
  const double bank = 10.0 * std::numbers::pi / 180.0;
  for (int k = 0; k * kDt < 20.0; ++k) {
    VehicleSample v;
    v.t = k * kDt;
    const double phi = bank * smooth_ramp(v.t, 1.0, 1.0);
    v.specific_force = {0.0, kGravity * std::sin(phi), kGravity * std::cos(phi)};
    v.velocity = {20.0, 0.0, 0.0};
    drive.push_back(v);
  }
  const RunResult r = run(drive, PreprocessingMode::kSideSlip, "generic-hexapod");
  EXPECT_LE(max_abs(r, Axis::kYaw), 0.08);
  // It does not stay yawed: the washout brings it back.
  EXPECT_LE(std::abs(r.ticks.back().chain.command[Axis::kYaw].position), 0.03);
}

}  // namespace
}  // namespace mpcue
