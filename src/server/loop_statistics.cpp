#include "mpcue/server/loop_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpcue {

Histogram::Histogram(double bin_width, std::size_t bins) : bin_width_(bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width) || bins < 1)
    throw std::invalid_argument("Histogram: needs bin_width > 0 and at least one bin");
  counts_.assign(bins, 0);
  lowest_ = bins;
}

void Histogram::add(double value) noexcept {
  if (std::isnan(value)) return;
  value = std::max(value, 0.0);
  const double position = value / bin_width_;
  const std::size_t last = counts_.size() - 1;
  const std::size_t bin =
      position >= static_cast<double>(last) ? last : static_cast<std::size_t>(position);
  ++counts_[bin];
  lowest_ = std::min(lowest_, bin);
  highest_ = std::max(highest_, bin);
  max_ = count_ == 0 ? value : std::max(max_, value);
  ++count_;
}

void Histogram::clear() noexcept {
  if (count_ == 0) return;
  std::fill(counts_.begin() + static_cast<std::ptrdiff_t>(lowest_),
            counts_.begin() + static_cast<std::ptrdiff_t>(highest_) + 1, 0U);
  count_ = 0;
  max_ = 0.0;
  lowest_ = counts_.size();
  highest_ = 0;
}

double Histogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  q = std::clamp(std::isnan(q) ? 0.5 : q, 0.0, 1.0);
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = lowest_; b <= highest_; ++b) {
    seen += counts_[b];
    if (seen >= rank) {
      if (b + 1 == counts_.size()) return max_;  // the overflow bin: its edge says nothing
      return std::min(static_cast<double>(b + 1) * bin_width_, max_);
    }
  }
  return max_;
}

namespace {
constexpr double kPeriodBin = 10e-6, kComputeBin = 1e-6, kComputeRange = 50e-3;
}

LoopStatistics::LoopStatistics(double nominal_period)
    : period_(kPeriodBin,
              static_cast<std::size_t>(std::max(20.0 * nominal_period, 0.25) / kPeriodBin)),
      compute_(kComputeBin, static_cast<std::size_t>(kComputeRange / kComputeBin)) {}

void LoopStatistics::record(double period, double compute, bool deadline_missed) noexcept {
  if (period >= 0.0) period_.add(period);
  compute_.add(compute);
  ++ticks_;
  misses_ += deadline_missed ? 1 : 0;
}

void LoopStatistics::clear() noexcept {
  period_.clear();
  compute_.clear();
  ticks_ = misses_ = 0;
}

LoopSummary LoopStatistics::summary(double elapsed) const noexcept {
  LoopSummary s;
  s.ticks = ticks_;
  s.rate = elapsed > 0.0 ? static_cast<double>(ticks_) / elapsed : 0.0;
  s.period_p50 = period_.quantile(0.5);
  s.period_p99 = period_.quantile(0.99);
  s.period_max = period_.max();
  s.compute_median = compute_.quantile(0.5);
  s.compute_p99 = compute_.quantile(0.99);
  s.compute_max = compute_.max();
  s.deadline_misses = misses_;
  return s;
}

}  // namespace mpcue
