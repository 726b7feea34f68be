// Metrics on synthetic series whose answers are known by construction.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "mpcue/evaluation/metrics.hpp"

namespace mpcue {
namespace {

constexpr double kTs = 0.01;

std::vector<double> sampled(int n, const std::function<double(double)>& f) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = f(k * kTs);
  return v;
}

TEST(Rmse, KnownOffsetsAndSineDifference) {
  const std::vector<double> ref = sampled(1000, [](double t) { return std::sin(t); });
  const std::vector<double> up = sampled(1000, [](double t) { return std::sin(t) + 0.3; });
  EXPECT_NEAR(rmse(up, ref), 0.3, 1e-12);
  std::vector<double> alternating = ref;
  for (std::size_t i = 0; i < alternating.size(); ++i) alternating[i] += (i % 2 ? 0.2 : -0.2);
  EXPECT_NEAR(rmse(alternating, ref), 0.2, 1e-12);
  // A sine error of amplitude A over whole periods: A / sqrt(2). Period 1 s = 100 samples.
  const std::vector<double> a =
      sampled(1000, [](double t) { return 1.5 * std::sin(2 * std::numbers::pi * t); });
  const std::vector<double> zero(1000, 0.0);
  EXPECT_NEAR(rmse(a, zero), 1.5 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(rmse(std::vector<double>{}, std::vector<double>{}), 0.0);
}

TEST(Correlation, PhaseShiftedSinesCorrelateAsCosineOfThePhase) {
  const double w = 2.0 * std::numbers::pi;  // 1 Hz, 1000 samples = 10 whole periods
  const std::vector<double> ref = sampled(1000, [&](double t) { return std::sin(w * t); });
  for (const double phase : {0.0, 0.3, 1.0, std::numbers::pi / 2.0, 2.5}) {
    const std::vector<double> sig =
        sampled(1000, [&](double t) { return 0.7 * std::sin(w * t - phase) + 4.0; });
    EXPECT_NEAR(pearson_correlation(sig, ref), std::cos(phase), 1e-10) << phase;
  }
  std::vector<double> neg = ref;
  for (double& v : neg) v = -3.0 * v;
  EXPECT_NEAR(pearson_correlation(neg, ref), -1.0, 1e-12);
}

TEST(Correlation, ConstantSeriesGiveZeroNotNaN) {
  const std::vector<double> ref = sampled(500, [](double t) { return std::sin(t); });
  const std::vector<double> flat(500, 0.1);  // 0.1 is not exact in binary: mean has rounding
  const std::vector<double> zero(500, 0.0);
  EXPECT_EQ(pearson_correlation(flat, ref), 0.0);
  EXPECT_EQ(pearson_correlation(ref, zero), 0.0);
  EXPECT_EQ(pearson_correlation(flat, zero), 0.0);
  EXPECT_EQ(pearson_correlation(std::vector<double>{}, std::vector<double>{}), 0.0);
}

TEST(Delay, ShiftedCopyGivesTheShift) {
  // 0.5 Hz sine (period 2 s), searched within +-0.8 s so the answer is unambiguous.
  const double w = std::numbers::pi;
  const std::vector<double> ref = sampled(3000, [&](double t) { return std::sin(w * t); });
  for (const int shift : {0, 1, 25, -25, 60}) {
    const double d = shift * kTs;
    const std::vector<double> sig =
        sampled(3000, [&](double t) { return 2.0 * std::sin(w * (t - d)); });
    EXPECT_NEAR(delay_seconds(sig, ref, kTs, 0.8), d, 0.05 * kTs) << shift;
  }
}

TEST(Delay, FractionalShiftOfABroadbandSignal) {
  // A non-periodic multi-sine delayed by 0.1234 s (12.34 samples).
  const auto f = [](double t) {
    return std::sin(1.1 * t) + 0.5 * std::sin(3.7 * t + 1.0) + 0.3 * std::sin(0.37 * t);
  };
  const double d = 0.1234;
  const std::vector<double> ref = sampled(4000, f);
  const std::vector<double> sig = sampled(4000, [&](double t) { return f(t - d); });
  EXPECT_NEAR(delay_seconds(sig, ref, kTs, 1.0), d, 0.1 * kTs);
  // Swapping the roles flips the sign: the reference leads.
  EXPECT_NEAR(delay_seconds(ref, sig, kTs, 1.0), -d, 0.1 * kTs);
}

TEST(Delay, ConstantOrTinySeries) {
  const std::vector<double> flat(200, 1.0);
  const std::vector<double> ref = sampled(200, [](double t) { return std::sin(t); });
  EXPECT_EQ(delay_seconds(flat, ref, kTs, 0.5), 0.0);
  EXPECT_EQ(delay_seconds(std::vector<double>{1.0}, std::vector<double>{2.0}, kTs, 0.5), 0.0);
  EXPECT_THROW(delay_seconds(ref, ref, 0.0, 0.5), std::invalid_argument);
}

TEST(Delay, FoundOnlyInsideTheSearchedLagsAndWhenSomethingCorrelates) {
  // A 0.5 Hz sine delayed by 0.3 s: found inside +-0.8 s; searched only within +-0.1 s the best
  // lag is the bound, which is not a measurement. A constant series correlates with nothing.
  const double w = std::numbers::pi;
  const std::vector<double> ref = sampled(3000, [&](double t) { return std::sin(w * t); });
  const std::vector<double> sig = sampled(3000, [&](double t) { return std::sin(w * (t - 0.3)); });
  const DelayEstimate inside = delay_estimate(sig, ref, kTs, 0.8);
  EXPECT_TRUE(inside.found);
  EXPECT_NEAR(inside.seconds, 0.3, 0.05 * kTs);
  const DelayEstimate at_bound = delay_estimate(sig, ref, kTs, 0.1);
  EXPECT_FALSE(at_bound.found);
  EXPECT_NEAR(at_bound.seconds, 0.1, 1e-12);
  EXPECT_FALSE(delay_estimate(std::vector<double>(3000, 1.0), ref, kTs, 0.8).found);
  // channel_metrics carries the same findings, and a constant platform has no correlation.
  const ChannelMetrics m = channel_metrics(ref, ref, std::vector<double>(3000, 0.0), 0.1, kTs);
  EXPECT_FALSE(m.correlation_defined);
  EXPECT_FALSE(m.delay_found);
  const ChannelMetrics moving = channel_metrics(ref, ref, sig, 0.1, kTs, 0.8);
  EXPECT_TRUE(moving.correlation_defined && moving.delay_found);
  EXPECT_TRUE(moving.reference_correlation_defined && moving.reference_delay_found);
}

TEST(PeakError, FindsTheSpike) {
  std::vector<double> ref = sampled(300, [](double t) { return std::cos(t); });
  std::vector<double> sig = ref;
  sig[123] -= 2.5;
  sig[200] += 1.0;
  EXPECT_NEAR(peak_error(sig, ref), 2.5, 1e-15);
}

TEST(FalseCues, SignFlippedSegmentOfKnownLength) {
  const double threshold = 0.06;
  const std::vector<double> ref(1000, 1.0);
  std::vector<double> platform(1000, 0.5);
  for (int k = 300; k < 437; ++k)
    platform[static_cast<std::size_t>(k)] = -0.5;  // 137 samples wrong
  EXPECT_NEAR(false_cue_share(platform, ref, threshold), 0.137, 1e-15);
  EXPECT_EQ(spurious_cue_share(platform, ref, threshold), 0.0);
  // Opposite but imperceptible on the platform side: not a false cue.
  for (int k = 300; k < 437; ++k) platform[static_cast<std::size_t>(k)] = -0.05;
  EXPECT_EQ(false_cue_share(platform, ref, threshold), 0.0);
}

TEST(FalseCues, ImperceptibleReferenceMakesSpuriousNotFalseCues) {
  const double threshold = 0.06;
  std::vector<double> ref(500, 0.01);  // the car's motion is below threshold
  std::vector<double> platform(500, 0.0);
  for (int k = 0; k < 50; ++k) platform[static_cast<std::size_t>(k)] = -0.3;  // felt, opposite
  for (int k = 50; k < 75; ++k) platform[static_cast<std::size_t>(k)] = 0.3;  // felt, same sign
  EXPECT_EQ(false_cue_share(platform, ref, threshold), 0.0);
  EXPECT_NEAR(spurious_cue_share(platform, ref, threshold), 75.0 / 500.0, 1e-15);
}

TEST(ChannelMetrics, ScaledDelayedPlatform) {
  // Vehicle: 0.5 Hz sine. Reference: the same scaled by 0.5 (what the algorithm tracked).
  // Platform: the reference delayed by 0.1 s. 20 whole periods.
  const double w = std::numbers::pi, d = 0.1;
  const int n = 4000;
  const std::vector<double> vehicle = sampled(n, [&](double t) { return std::sin(w * t); });
  const std::vector<double> reference = sampled(n, [&](double t) { return 0.5 * std::sin(w * t); });
  const std::vector<double> platform =
      sampled(n, [&](double t) { return 0.5 * std::sin(w * (t - d)); });
  const ChannelMetrics m = channel_metrics(vehicle, reference, platform, 0.06, kTs, 0.8);
  EXPECT_NEAR(m.delay_s, d, 0.05 * kTs);
  EXPECT_NEAR(m.reference_delay_s, d, 0.05 * kTs);
  EXPECT_NEAR(m.correlation, std::cos(w * d), 1e-9);
  EXPECT_NEAR(m.reference_correlation, std::cos(w * d), 1e-9);
  // |0.5 e^{-j w d} - 1| / sqrt(2) and 0.5 |e^{-j w d} - 1| / sqrt(2).
  EXPECT_NEAR(m.rmse, std::abs(std::polar(0.5, -w * d) - 1.0) / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.reference_rmse, 0.5 * std::abs(std::polar(1.0, -w * d) - 1.0) / std::sqrt(2.0),
              1e-9);
  EXPECT_NEAR(m.peak_error, std::abs(std::polar(0.5, -w * d) - 1.0), 1e-4);
  // False cues: samples where both exceed 0.06 with opposite signs, just after each zero
  // crossing of the vehicle (the platform crosses 0.1 s later). Per half period (1 s), t in
  // (t0 + a, t0 + d - b) with sin(w a) = 0.06 and 0.5 sin(w b) = 0.06.
  const double a = std::asin(0.06) / w, b = std::asin(0.12) / w;
  // Sampling counts whole samples: within one sample per half period.
  EXPECT_NEAR(m.false_cue_share, (d - a - b) / 1.0, kTs / 1.0);
  EXPECT_GT(m.false_cue_share, 0.0);
}

TEST(Metrics, LengthMismatchThrows) {
  const std::vector<double> a(10, 1.0), b(11, 1.0);
  EXPECT_THROW(rmse(a, b), std::invalid_argument);
  EXPECT_THROW(pearson_correlation(a, b), std::invalid_argument);
  EXPECT_THROW(delay_seconds(a, b, kTs, 0.1), std::invalid_argument);
  EXPECT_THROW(peak_error(a, b), std::invalid_argument);
  EXPECT_THROW(false_cue_share(a, b, 0.1), std::invalid_argument);
  EXPECT_THROW(channel_metrics(a, a, b, 0.1, kTs), std::invalid_argument);
}

TEST(WorkspaceUse, MaxOverTheLimitOnEachSide) {
  const AxisLimits lim{
      .min_position = -0.2, .max_position = 0.25, .max_velocity = 1.0, .max_acceleration = 5.0};
  EXPECT_NEAR(workspace_use(std::vector<double>{0.1, -0.15, 0.2, 0.0}, lim), 0.8, 1e-15);
  EXPECT_NEAR(workspace_use(std::vector<double>{0.1, -0.19}, lim), 0.95, 1e-15);
  EXPECT_NEAR(workspace_use(std::vector<double>{0.3}, lim), 1.2, 1e-15);
  EXPECT_EQ(workspace_use(std::vector<double>{}, lim), 0.0);
  const AxisLimits one_sided{.min_position = 0.0, .max_position = 0.25};
  EXPECT_TRUE(std::isinf(workspace_use(std::vector<double>{-0.01}, one_sided)));
  EXPECT_TRUE(std::isinf(workspace_use(std::vector<double>{NAN}, lim)));

  PlatformLimits limits;
  for (auto& ax : limits.axes) ax = lim;
  limits[Axis::kYaw] = {.min_position = -0.4, .max_position = 0.4};
  std::vector<PlatformCommand> run(3);
  run[0][Axis::kSurge].position = 0.05;
  run[1][Axis::kSurge].position = -0.1;
  run[2][Axis::kYaw].position = 0.3;
  const std::array<double, kAxes> use = workspace_use(run, limits);
  EXPECT_NEAR(use[static_cast<int>(Axis::kSurge)], 0.5, 1e-15);
  EXPECT_NEAR(use[static_cast<int>(Axis::kYaw)], 0.75, 1e-15);
  EXPECT_EQ(use[static_cast<int>(Axis::kSway)], 0.0);
}

}  // namespace
}  // namespace mpcue
