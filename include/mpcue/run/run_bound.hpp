#pragma once
// The achievable bound of a run's drive (evaluation/achievable_bound.hpp, docs/bound.md) and how
// much of the gap between doing nothing and the bound the run closed, each channel measured the
// same way: in the bound's linear model, with the platform motion the run recorded. The result
// types (RunBound, ChannelGap) are evaluation/achievable_bound.hpp's.

#include <span>

#include "mpcue/evaluation/achievable_bound.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {

/// The bound's settings for a run: its sample time, platform, the MPC's limit margin and tilt
/// rate, the evaluation's vestibular model.
[[nodiscard]] BoundSettings bound_settings(const RunSettings& settings);
/// The run's targets: perceived reference (tracking) and perceived vehicle (fidelity), per tick.
[[nodiscard]] std::array<PerceivedSeries, kBoundTargets> bound_targets(const RunResult& run);

/// The bound of the run's drive, platform and pre-processing (with the run's hexapod, if any);
/// with `trade_off_weights`, also the tilt trade-off at them (BoundSettings::trade_off_weights).
[[nodiscard]] AchievableBound drive_bound(const RunResult& run, const BoundProgress& progress = {},
                                          std::span<const double> trade_off_weights = {});
/// drive_bound() and the run measured against it.
[[nodiscard]] RunBound run_bound(const RunResult& run, const BoundProgress& progress = {});
/// Measures the run against a bound already computed for the same drive, platform and
/// pre-processing (throws std::invalid_argument if the lengths differ).
[[nodiscard]] RunBound run_bound(const RunResult& run, const AchievableBound& bound);

}  // namespace mpcue
