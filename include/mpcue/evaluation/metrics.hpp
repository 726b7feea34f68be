#pragma once
// Objective metrics of a cueing run (docs/design.md §4, docs/literature.md §6), on equal-length
// series sampled at a fixed sample time. Offline code: a length mismatch throws
// std::invalid_argument; empty series give 0 everywhere. Definitions: docs/perception.md,
// "Metrics".

#include <array>
#include <span>
#include <vector>

#include "mpcue/platform/limits.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// sqrt(mean((signal - reference)^2)).
double rmse(std::span<const double> signal, std::span<const double> reference);

/// Constant within rounding: its range within 1e-12 of its magnitude (or empty). A correlation
/// with such a series is undefined (mean-removed, it is rounding noise).
bool is_constant_series(std::span<const double> x);

/// Pearson correlation cov(a, b) / (sigma_a sigma_b); 0 when either series is constant
/// (is_constant_series), never NaN.
double pearson_correlation(std::span<const double> a, std::span<const double> b);

/// Lag, in seconds, that maximises the Pearson correlation of reference(t) with signal(t + lag)
/// over their overlap, searched over |lag| <= max_lag_s (and at most half the series, so the
/// overlap is never under half), refined to sub-sample precision by a parabola through the peak
/// and its neighbours. Positive when the signal lags the reference. 0 when nothing correlates
/// (both constant). Cost O(n * lags).
double delay_seconds(std::span<const double> signal, std::span<const double> reference,
                     double sample_time, double max_lag_s);

/// delay_seconds() and whether it is a measurement: found when something correlates and the peak
/// lies inside the searched lags (at the bound the true peak may lie beyond it).
struct DelayEstimate {
  double seconds = 0.0;
  bool found = false;
};
DelayEstimate delay_estimate(std::span<const double> signal, std::span<const double> reference,
                             double sample_time, double max_lag_s);

/// max |signal - reference|.
double peak_error(std::span<const double> signal, std::span<const double> reference);

/// Share of all samples that are false cues: the platform-perceived signal and the reference
/// (the vehicle-perceived signal) are both above the threshold in magnitude, with opposite signs:
/// the driver clearly feels a motion in the wrong direction. In [0, 1].
double false_cue_share(std::span<const double> platform, std::span<const double> reference,
                       double threshold);

/// Share of all samples that are spurious cues: the platform-perceived signal is above the
/// threshold while the reference is not (a motion felt that the car did not make). In [0, 1].
double spurious_cue_share(std::span<const double> platform, std::span<const double> reference,
                          double threshold);

/// Metrics of one perceived channel (e.g. perceived f_y). The platform is compared with the
/// vehicle (the unscaled ideal) and with the reference the cueing algorithm tracked (after
/// scaling and pre-processing).
struct ChannelMetrics {
  double rmse = 0.0;            ///< platform vs vehicle
  double correlation = 0.0;     ///< platform vs vehicle
  double delay_s = 0.0;         ///< platform relative to vehicle, > 0 when it lags
  double reference_rmse = 0.0;  ///< platform vs reference
  double reference_correlation = 0.0;
  double reference_delay_s = 0.0;
  double false_cue_share = 0.0;     ///< vs vehicle, see false_cue_share()
  double spurious_cue_share = 0.0;  ///< vs vehicle, see spurious_cue_share()
  double peak_error = 0.0;          ///< platform vs vehicle
  /// What the numbers above can say: a correlation with a constant series is undefined (its 0
  /// means nothing), and a delay at the search bound is not found (delay_estimate()).
  bool correlation_defined = false, reference_correlation_defined = false;
  bool delay_found = false, reference_delay_found = false;
};

/// All series perceived (through the same vestibular models) and of equal length.
ChannelMetrics channel_metrics(std::span<const double> vehicle, std::span<const double> reference,
                               std::span<const double> platform, double threshold,
                               double sample_time, double max_lag_s = 1.0);

/// Median, 99th percentile and maximum of a series (0 for an empty one); a quantile q is the
/// sorted value at index round(q (n - 1)).
struct Spread {
  double median = 0.0, p99 = 0.0, max = 0.0;
};
[[nodiscard]] Spread spread(std::vector<double> values);

/// Workspace use of one axis: max over the series of position / max_position for positive
/// positions and position / min_position for negative ones (so 1 = the limit on that side was
/// reached, > 1 = exceeded). An excursion towards a side whose limit is not beyond zero is
/// infinitely over it.
double workspace_use(std::span<const double> position, const AxisLimits& limits);

/// Per axis (x, y, z, roll, pitch, yaw), over a run of commands.
std::array<double, kAxes> workspace_use(std::span<const PlatformCommand> commands,
                                        const PlatformLimits& limits);

}  // namespace mpcue
