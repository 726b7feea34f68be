// The perceived unscaled vehicle mode (`vehicle`, docs/preprocessing.md) through the whole chain:
// the reference the MPC tracks is the vehicle's motion at the driver's head (physical truth of a
// steady turn), and the MPC keeps every command inside the limits on the paper's manoeuvre and on
// the TORCS lap, although nothing scales or high-passes the sustained force for it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

RunSettings mpc_in_vehicle_mode() {
  RunSettings settings;
  settings.algorithm = "mpc";
  settings.config.preprocessing = PreprocessingParameters::vehicle();
  settings.platform = platform_preset("generic-mid");
  return settings;
}

TEST(VehicleReference, IsTheVehicleAtTheHeadOnASteadyTurn) {
  // 25 m/s on a 100 m radius (6.25 m/s^2, 0.25 rad/s), entered over 2 s and held for 8 s.
  constexpr double kSpeed = 25.0, kRadius = 100.0;
  std::vector<VehicleSample> samples;
  for (int k = 0; k * kDt < 10.0; ++k) {
    VehicleSample s;
    s.t = k * kDt;
    const double x = std::min(s.t / 2.0, 1.0);
    s.velocity = {kSpeed, 0.0, 0.0};
    s.angular_velocity = {0.0, 0.0, x * kSpeed / kRadius};
    s.specific_force = {0.0, x * kSpeed * kSpeed / kRadius, kGravity};
    samples.push_back(s);
  }
  const RunResult r = run_offline(make_drive("turn", samples, kDt), mpc_in_vehicle_mode());
  ASSERT_FALSE(r.ticks.empty());
  int steady = 0;
  for (const TickRecord& t : r.ticks) {
    if (t.input.t < 2.5) continue;
    ++steady;
    // Physical truth: f_y = v^2 / R, r = v / R, nothing else (1 g removed from z).
    EXPECT_NEAR(t.chain.reference.specific_force.y(), kSpeed * kSpeed / kRadius, 1e-9);
    EXPECT_NEAR(t.chain.reference.angular_velocity.z(), kSpeed / kRadius, 1e-12);
    EXPECT_NEAR(t.chain.reference.specific_force.x(), 0.0, 1e-12);
    EXPECT_NEAR(t.chain.reference.specific_force.z(), 0.0, 1e-12);
    // And what the evaluation calls the unscaled vehicle at the head (default head offset 0).
    EXPECT_NEAR((t.chain.reference.specific_force - t.vehicle_at_head.specific_force).norm(), 0.0,
                1e-9);
    EXPECT_NEAR((t.chain.reference.angular_velocity - t.vehicle_at_head.angular_velocity).norm(),
                0.0, 1e-12);
  }
  EXPECT_GT(steady, 700);
  EXPECT_EQ(r.limit_violations, 0u);
}

void expect_inside_the_limits(const RunResult& r, const PlatformLimits& limits) {
  ASSERT_GT(r.ticks.size(), 1000u);
  EXPECT_EQ(r.limit_violations, 0u);
  EXPECT_EQ(r.non_finite_commands, 0u);
  std::size_t outside = 0;
  for (const TickRecord& t : r.ticks)
    if (!contains(limits, t.chain.command, 1e-9)) ++outside;
  EXPECT_EQ(outside, 0u);
}

TEST(VehicleReference, MpcStaysInsideTheLimitsOnTheDoubleS) {
  const RunSettings settings = mpc_in_vehicle_mode();
  const RunResult r = run_offline(load_scenario_drive("double-s", kDt), settings);
  expect_inside_the_limits(r, settings.platform);
}

TEST(VehicleReference, MpcStaysInsideTheLimitsOnTheTorcsLap) {
  const std::filesystem::path lap =
      std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  const RunSettings settings = mpc_in_vehicle_mode();
  const RunResult r = run_offline(load_log_drive(lap.string(), kDt), settings);
  expect_inside_the_limits(r, settings.platform);
}

}  // namespace
}  // namespace mpcue
