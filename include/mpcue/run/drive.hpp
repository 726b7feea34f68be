#pragma once
// A drive to cue offline: a built-in scenario or a recorded log, put on the control grid.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// The default of `[input] max_gap`, s.
inline constexpr double kDefaultMaxGap = 1.0;

struct Drive {
  std::string name;                    ///< scenario name or log file stem
  std::vector<VehicleSample> samples;  ///< uniform at the control period, t from 0
  std::size_t source_samples = 0;      ///< samples (log rows) given
  /// Samples left out before gridding: repeated time stamps (the last of a run of equal stamps
  /// is kept, e.g. TORCS's ~1 s of t = 0 while the car settles on the grid) and non-finite time
  /// stamps. dropped_samples is their sum.
  std::size_t repeated_time_samples = 0;
  std::size_t non_finite_time_samples = 0;
  std::size_t dropped_samples = 0;
  /// The source rate differed from the control rate: interpolated (a slower source) or
  /// anti-alias filtered and decimated (a faster one).
  bool resampled = false;
  bool decimated = false;  ///< resampled by AntiAliasDecimator
  /// Log columns with non-finite values (kept; the chain's input validation replaces them).
  std::vector<NonFiniteColumn> non_finite_columns;
};

/// Where a drive's samples came from, for error messages.
struct DriveSource {
  std::string_view file;                 ///< the log's path ("" for a scenario)
  std::span<const std::size_t> lines{};  ///< file line of each sample (may be empty)
};

/// Puts samples on a uniform grid of `sample_time`, starting at t = 0:
/// - a run of equal time stamps keeps its last sample; non-finite time stamps are dropped
///   (both counted);
/// - time going backwards, or a step longer than `max_gap` s, throws InputError naming the
///   line (or sample) and both times; so does a drive shorter than one control period;
/// - a source already at the control rate (every step within 1 %) is kept as it is; a faster
///   one (median step below 0.99 of the period) is filtered and decimated by
///   AntiAliasDecimator (periods without a sample are interpolated); a slower one is
///   interpolated linearly (flags: nearest earlier sample).
/// The grid has at most (samples) x (max_gap / sample_time) + 1 points.
[[nodiscard]] Drive make_drive(std::string name, const std::vector<VehicleSample>& samples,
                               double sample_time, double max_gap = kDefaultMaxGap,
                               const DriveSource& source = {});

/// A scenario by name, or a log file (mpcue schema or TORCS) by path. Throws std::invalid_argument
/// (unknown scenario) or InputError (bad file, time stamps, a required column mostly missing:
/// check_channel_coverage).
[[nodiscard]] Drive load_scenario_drive(const std::string& scenario, double sample_time);
[[nodiscard]] Drive load_log_drive(const std::string& path, double sample_time,
                                   double max_gap = kDefaultMaxGap);

}  // namespace mpcue
