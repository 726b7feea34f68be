// The loop's histogram quantiles against the exact order statistics of the same samples (sorted
// copies), which is the independent truth here: every quantile must lie within one bin width.
#include "mpcue/server/loop_statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

double nearest_rank(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto k = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(q * v.size())));
  return v[k - 1];
}

TEST(Histogram, QuantilesAreWithinOneBinOfTheExactOrderStatistics) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> period(std::log(0.01), 0.3);
  const double width = 10e-6;
  Histogram h(width, 25000);
  std::vector<double> samples;
  for (int i = 0; i < 20000; ++i) {
    const double x = period(rng);
    samples.push_back(x);
    h.add(x);
  }
  EXPECT_EQ(h.count(), samples.size());
  for (const double q : {0.0, 0.01, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double exact = nearest_rank(samples, q);
    EXPECT_GE(h.quantile(q), exact - 1e-15) << q;
    EXPECT_LE(h.quantile(q), exact + width) << q;
  }
  EXPECT_DOUBLE_EQ(h.max(), *std::max_element(samples.begin(), samples.end()));
  EXPECT_DOUBLE_EQ(h.quantile(1.0), h.max());
}

TEST(Histogram, OutliersBeyondTheRangeKeepTheirExactMaximum) {
  Histogram h(1e-3, 10);  // 0 .. 10 ms
  for (int i = 0; i < 98; ++i) h.add(1.5e-3);
  h.add(2.0);  // a 2 s stall
  h.add(0.5);
  EXPECT_DOUBLE_EQ(h.max(), 2.0);
  EXPECT_DOUBLE_EQ(h.quantile(0.5), 2e-3);     // the upper edge of the 1-2 ms bin
  EXPECT_GE(h.quantile(0.995), 1e-2 - 1e-15);  // in the overflow bin: at least the range's end
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 2.0);
}

TEST(Histogram, IgnoresNanClampsNegativesAndClears) {
  Histogram h(1.0, 4);
  h.add(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile(0.5), 0.0);
  h.add(-3.0);
  EXPECT_EQ(h.count(), 1u);
  EXPECT_EQ(h.max(), 0.0);
  h.add(2.5);
  h.clear();
  EXPECT_EQ(h.count(), 0u);
  h.add(0.5);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 0.5);
  EXPECT_DOUBLE_EQ(h.quantile(0.0), 0.5);  // capped at the maximum, not the bin's edge
  EXPECT_THROW(Histogram(0.0, 3), std::invalid_argument);
  EXPECT_THROW(Histogram(1.0, 0), std::invalid_argument);
}

TEST(LoopStatistics, SummarisesRateJitterAndMissesWithoutAllocating) {
  LoopStatistics stats(0.01);
  std::mt19937 rng(5);
  std::normal_distribution<double> jitter(0.0, 2e-4);
  std::vector<double> periods, computes;
  const long before = test_support::allocations();
  stats.record(-1.0, 80e-6, false);  // the first tick has no period
  for (int i = 1; i < 1000; ++i) {
    const double period = i == 500 ? 0.03 : 0.01 + jitter(rng);  // one 30 ms stall
    const double compute = 50e-6 + 1e-6 * (i % 100);
    stats.record(period, compute, i == 500);
  }
  EXPECT_EQ(test_support::allocations(), before);
  // The same figures from sorted copies.
  rng.seed(5);
  jitter.reset();
  computes.push_back(80e-6);
  for (int i = 1; i < 1000; ++i) {
    periods.push_back(i == 500 ? 0.03 : 0.01 + jitter(rng));
    computes.push_back(50e-6 + 1e-6 * (i % 100));
  }
  const LoopSummary s = stats.summary(10.0);
  EXPECT_EQ(s.ticks, 1000u);
  EXPECT_DOUBLE_EQ(s.rate, 100.0);
  EXPECT_EQ(s.deadline_misses, 1u);
  EXPECT_DOUBLE_EQ(s.deadline_miss_rate(), 1e-3);
  EXPECT_NEAR(s.period_p50, nearest_rank(periods, 0.5), 10e-6);
  EXPECT_NEAR(s.period_p99, nearest_rank(periods, 0.99), 10e-6);
  EXPECT_DOUBLE_EQ(s.period_max, 0.03);
  EXPECT_NEAR(s.compute_median, nearest_rank(computes, 0.5), 1e-6);
  EXPECT_NEAR(s.compute_p99, nearest_rank(computes, 0.99), 1e-6);
  EXPECT_DOUBLE_EQ(s.compute_max, *std::max_element(computes.begin(), computes.end()));
  stats.clear();
  EXPECT_EQ(stats.summary(1.0).ticks, 0u);
  EXPECT_EQ(stats.summary(1.0).period_max, 0.0);
}

}  // namespace
}  // namespace mpcue
