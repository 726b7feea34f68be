#pragma once
// Timing statistics of a fixed-rate loop (`mpcue serve`): the distribution of the wake-up period
// and of the tick's compute time, and the deadline misses, over a window (the status line, once
// a second) or over the whole run (the summary at exit). Quantiles come from fixed-width
// histograms, so that recording is O(1), allocation-free and bounded in the loop, at any run
// length; each quantile is within one bin width of the exact order statistic.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mpcue {

/// Counts of a non-negative quantity in `bins` bins of `bin_width` from 0; values beyond the last
/// bin are counted in it (their exact maximum is kept). NaN is ignored, negatives count as 0.
class Histogram {
 public:
  /// Set-up (allocates): throws std::invalid_argument unless bin_width > 0 and bins >= 1.
  Histogram(double bin_width, std::size_t bins);

  void add(double value) noexcept;
  /// Empties it in O(bins touched since the last clear).
  void clear() noexcept;

  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] double max() const noexcept { return count_ ? max_ : 0.0; }
  /// Nearest-rank quantile, q in [0, 1]: the upper edge of the bin holding the ceil(q n)-th
  /// smallest value, capped at the exact maximum (so quantile(1) == max()); the maximum itself
  /// when that value is in the overflow (last) bin. 0 when empty.
  [[nodiscard]] double quantile(double q) const noexcept;

 private:
  double bin_width_;
  std::vector<std::uint32_t> counts_;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
  std::size_t lowest_ = 0, highest_ = 0;  // bins touched since the last clear
};

/// One window's (or the whole run's) loop figures; times in seconds.
struct LoopSummary {
  std::uint64_t ticks = 0;
  double rate = 0.0;  ///< ticks per second of the time covered, Hz
  double period_p50 = 0.0, period_p99 = 0.0, period_max = 0.0;
  double compute_median = 0.0, compute_p99 = 0.0, compute_max = 0.0;
  std::uint64_t deadline_misses = 0;
  [[nodiscard]] double deadline_miss_rate() const noexcept {
    return ticks ? static_cast<double>(deadline_misses) / static_cast<double>(ticks) : 0.0;
  }
};

/// Period (wake-up to wake-up) in 10 µs bins up to 20 periods (at least 0.25 s) and compute
/// time in 1 µs bins up to 50 ms.
class LoopStatistics {
 public:
  explicit LoopStatistics(double nominal_period);  ///< set-up: allocates
  /// One tick: the time since the previous wake-up (the first tick has none: pass a negative
  /// period and it is not counted), the tick's compute time, and whether it started late.
  void record(double period, double compute, bool deadline_missed) noexcept;
  void clear() noexcept;
  [[nodiscard]] LoopSummary summary(double elapsed) const noexcept;

 private:
  Histogram period_, compute_;
  std::uint64_t ticks_ = 0, misses_ = 0;
};

}  // namespace mpcue
