// A run against the achievable bound (docs/bound.md): the MPC, live and with the true future,
// measured the same way as the bound (its platform motion in the bound's linear model), never
// beats the bound, and the bound beats doing nothing, for both targets, on double-s.
#include <gtest/gtest.h>

#include <cmath>

#include "mpcue/config/configuration.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/run/drive.hpp"
#include "mpcue/run/run_bound.hpp"
#include "support/oval_circuit.hpp"

namespace mpcue {
namespace {

constexpr const char* kNames[] = {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"};

RunResult mpc_run(const Drive& drive, ReferencePrediction prediction) {
  RunSettings settings;
  settings.algorithm = "mpc";
  settings.config = default_configuration();
  settings.config.mpc.prediction = prediction;
  settings.platform = platform_preset("generic-mid");
  return run_offline(drive, settings);
}

TEST(RunBound, TheMpcNeverBeatsTheBoundAndTheBoundBeatsNothingOnDoubleS) {
  const Drive drive = load_scenario_drive("double-s", default_configuration().sample_time);
  const RunResult live = mpc_run(drive, ReferencePrediction::kDecay);
  const RunBound live_bound = run_bound(live);
  const RunBound oracle = run_bound(mpc_run(drive, ReferencePrediction::kOracle), live_bound.bound);
  for (int t = 0; t < kBoundTargets; ++t) {
    const char* target = t == 0 ? "tracking" : "fidelity";
    for (int c = 0; c < kBoundChannels; ++c) {
      const auto ti = static_cast<std::size_t>(t), ci = static_cast<std::size_t>(c);
      for (const RunBound* r : {&live_bound, &oracle}) {
        const ChannelGap& g = r->gaps[ti][ci];
        EXPECT_GE(g.run_rmse, g.bound_rmse * (1.0 - 1e-6) - 1e-9)
            << target << " " << kNames[c] << (r == &oracle ? " oracle" : " live");
        EXPECT_LE(g.bound_rmse, g.nothing_rmse * (1.0 + 1e-9)) << target << " " << kNames[c];
        if (std::isfinite(g.gap_closed)) {
          EXPECT_LE(g.gap_closed, 1.0 + 1e-6);
        }
      }
    }
    // The channels double-s excites: a real gap, which the MPC partly closes on tracking.
    for (int c : {0, 1, 5}) {
      const ChannelGap& g =
          live_bound.gaps[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)];
      EXPECT_LT(g.bound_rmse, 0.95 * g.nothing_rmse) << target << " " << kNames[c];
      if (t == 0) {
        EXPECT_GT(g.gap_closed, 0.0) << kNames[c];
      }
    }
  }
  // The targets are the run's own perceived reference and vehicle.
  const auto targets = bound_targets(live);
  ASSERT_EQ(targets[0][1].size(), live.ticks.size());
  EXPECT_DOUBLE_EQ(targets[0][1][500], live.ticks[500].perceived_reference.specific_force.y());
  EXPECT_DOUBLE_EQ(targets[1][5][500], live.ticks[500].perceived_vehicle.angular_velocity.z());
}

// 2.2 laps of the oval (tests/support/oval_circuit.hpp), from the middle of its straight (the
// chain starts at rest there: no start-up transient for lap 2 to preview); its laps close at
// multiples of its length.
Drive oval_drive(double laps = 2.2) {
  const double dt = default_configuration().sample_time, step = test_support::kOvalSpeed * dt;
  std::vector<VehicleSample> samples;
  for (int k = 0; step * k <= laps * test_support::kOvalLapLength; ++k)
    samples.push_back(test_support::oval_circuit_sample(100.0 + step * k, dt * k, true));
  return make_drive("oval", samples, dt);
}

double squares(const ChannelGap& g, double ChannelGap::*rmse, std::size_t n) {
  return g.*rmse * g.*rmse * static_cast<double>(n);
}

TEST(RunBound, PerLapTheGapsPartitionTheDriveAndTheMemoryClosesMoreFromLapTwo) {
  const Drive drive = oval_drive();
  const RunResult track = mpc_run(drive, ReferencePrediction::kTrack);
  const RunBound b = run_bound(track);
  ASSERT_EQ(b.laps.size(), 3U);
  ASSERT_TRUE(b.from_second_lap.has_value());
  const double lap_ticks = test_support::kOvalLapLength / (test_support::kOvalSpeed * 0.01);
  EXPECT_NEAR(static_cast<double>(b.laps[1].span.first), lap_ticks, 1.0);
  EXPECT_EQ(b.from_second_lap->span.first, b.laps[1].span.first);
  EXPECT_EQ(b.from_second_lap->span.end, track.ticks.size());
  EXPECT_EQ(b.laps.back().span.end, track.ticks.size());
  // The laps partition the drive: their squared errors add up to the whole drive's, for doing
  // nothing, the bound and the run (each computed from its own series).
  for (int t = 0; t < kBoundTargets; ++t)
    for (int c = 0; c < kBoundChannels; ++c) {
      const auto ti = static_cast<std::size_t>(t), ci = static_cast<std::size_t>(c);
      for (double ChannelGap::*rmse :
           {&ChannelGap::nothing_rmse, &ChannelGap::bound_rmse, &ChannelGap::run_rmse}) {
        double sum = 0.0;
        for (const PartGaps& lap : b.laps)
          sum += squares(lap.gaps[ti][ci], rmse, lap.span.end - lap.span.first);
        const double whole = squares(b.gaps[ti][ci], rmse, track.ticks.size());
        EXPECT_NEAR(sum, whole, 1e-9 * whole + 1e-15) << kNames[c];
      }
      EXPECT_TRUE(std::isnan(b.laps[0].gaps[ti][ci].joint_rmse));
    }
  // Doing nothing over a lap is the target's RMS over it, computed here from the ticks.
  double sum = 0.0;
  for (std::size_t k = b.laps[1].span.first; k < b.laps[1].span.end; ++k)
    sum += std::pow(track.ticks[k].perceived_reference.specific_force.y(), 2);
  EXPECT_NEAR(b.laps[1].gaps[0][1].nothing_rmse,
              std::sqrt(sum / static_cast<double>(b.laps[1].span.end - b.laps[1].span.first)),
              1e-12);
  // The memory previews from lap 2 on: there it closes more of the gap on the cornering
  // channels than the decay guess does on the same laps, and on f_y more than on its own first
  // lap. (Yaw's decay guess closes 0.85 of lap 1 already: less room than the laps differ by.)
  // The lap-end bug this caught: the memory's first metres kept lap 1's start, and from lap 2
  // it closed 0.73 of yaw's gap against the decay guess's 0.80.
  const RunBound decay = run_bound(mpc_run(drive, ReferencePrediction::kDecay), b.bound);
  ASSERT_EQ(decay.laps.size(), 3U);
  EXPECT_GT(b.laps[1].gaps[0][1].gap_closed, b.laps[0].gaps[0][1].gap_closed + 0.2);
  for (int c : {1, 5}) {
    const auto ci = static_cast<std::size_t>(c);
    EXPECT_GT(b.from_second_lap->gaps[0][ci].gap_closed,
              decay.from_second_lap->gaps[0][ci].gap_closed + 0.05)
        << kNames[c];
  }
}

TEST(RunBound, ALapAndALittleHasLapsButNoFigureFromLapTwo) {
  // 1.1 laps: 78 m after the first lap closes, under the least lap length (400 m).
  const RunBound b = run_bound(mpc_run(oval_drive(1.1), ReferencePrediction::kTrack));
  ASSERT_EQ(b.laps.size(), 2U);
  EXPECT_TRUE(b.laps[0].span.closed);
  EXPECT_FALSE(b.laps[1].span.closed);
  EXPECT_NEAR(b.laps[1].span.length, 0.1 * test_support::kOvalLapLength, 1.0);
  EXPECT_FALSE(b.from_second_lap.has_value());
}

TEST(RunBound, ADriveWithoutPositionsHasNoLaps) {
  const Drive drive = load_scenario_drive("double-s", default_configuration().sample_time);
  const RunBound b = run_bound(mpc_run(drive, ReferencePrediction::kDecay));
  EXPECT_TRUE(b.laps.empty());
  EXPECT_FALSE(b.from_second_lap.has_value());
}

}  // namespace
}  // namespace mpcue
