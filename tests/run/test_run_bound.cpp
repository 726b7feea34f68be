// A run against the achievable bound (docs/bound.md): the MPC, live and with the true future,
// measured the same way as the bound (its platform motion in the bound's linear model), never
// beats the bound, and the bound beats doing nothing, for both targets, on double-s.
#include <gtest/gtest.h>

#include <cmath>

#include "mpcue/config/configuration.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/run/drive.hpp"
#include "mpcue/run/run_bound.hpp"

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

}  // namespace
}  // namespace mpcue
