// A run's metrics from its series (evaluation/run_metrics.hpp), on synthetic series whose answers
// are known by construction: window lengths counted by hand, exact linear relations (correlation
// +-1), square waves (shares and RMSE in closed form).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "mpcue/evaluation/run_metrics.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

TEST(Spread, MedianPercentileAndMaximumOfAShuffledSeries) {
  // 1..101 in a scrambled order: sorted index round(q * 100) holds q * 100 + 1.
  std::vector<double> v(101);
  std::iota(v.begin(), v.end(), 1.0);
  std::reverse(v.begin(), v.end());
  std::rotate(v.begin(), v.begin() + 37, v.end());
  const Spread s = spread(v);
  EXPECT_EQ(s.median, 51.0);
  EXPECT_EQ(s.p99, 100.0);
  EXPECT_EQ(s.max, 101.0);
  const Spread one = spread({7.5});
  EXPECT_EQ(one.median, 7.5);
  EXPECT_EQ(one.p99, 7.5);
  EXPECT_EQ(one.max, 7.5);
  const Spread none = spread({});
  EXPECT_EQ(none.median, 0.0);
  EXPECT_EQ(none.p99, 0.0);
  EXPECT_EQ(none.max, 0.0);
}

// Side-slip signals with v_y' above 2.5 m/s^2 on [first, last] (weight `weight`), small elsewhere.
void oversteer(std::vector<SideSlipSignals>& s, int first, int last, double level, double weight) {
  for (int i = first; i <= last; ++i) {
    s[static_cast<std::size_t>(i)].direct_lateral_acceleration = level + 0.001 * i;
    s[static_cast<std::size_t>(i)].weight = weight;
  }
}

std::vector<SideSlipSignals> quiet_drive(int n) {
  std::vector<SideSlipSignals> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    SideSlipSignals& x = s[static_cast<std::size_t>(i)];
    x.direct_lateral_acceleration = 0.5 * std::sin(0.05 * i);
    x.side_slip_rate = 0.1 * std::cos(0.03 * i) + 0.02 * std::sin(0.11 * i);
    x.weight = 1.0;
  }
  return s;
}

TEST(OversteerMetrics, WindowsAreWidenedByAFifthOfASecondAndClippedAtTheEnds) {
  std::vector<SideSlipSignals> s = quiet_drive(1000);
  oversteer(s, 0, 4, 3.0, 1.0);       // window 0..24 (clipped at the start): 25 ticks
  oversteer(s, 200, 299, 3.0, 1.0);   // 180..319: 140 ticks
  oversteer(s, 600, 649, 3.0, 0.3);   // the side-slip feature faded out: no window
  oversteer(s, 800, 809, -4.0, 1.0);  // 780..829: 50 ticks (|v_y'| counts)
  oversteer(s, 995, 999, 3.0, 1.0);   // 975..999 (clipped at the end): 25 ticks
  // The platform follows v_y' exactly (up to gain and offset) and yaws against beta'.
  std::vector<HeadMotion> platform(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    platform[i].specific_force.y() = 2.0 * s[i].direct_lateral_acceleration + 0.5;
    platform[i].angular_velocity.z() = 3.0 * s[i].side_slip_rate;
  }
  const OversteerMetrics m = oversteer_metrics(s, platform, 2.5, kDt);
  EXPECT_EQ(m.threshold, 2.5);
  EXPECT_EQ(m.events, 4);
  EXPECT_NEAR(m.window_s, (25 + 140 + 50 + 25) * kDt, 1e-12);
  EXPECT_NEAR(m.platform_fy_vs_direct_lateral_correlation, 1.0, 1e-12);
  // Compared with -beta' (eq. 14 subtracts beta' from the yaw rate): +beta' gives -1.
  EXPECT_NEAR(m.platform_yaw_rate_vs_side_slip_rate_correlation, -1.0, 1e-12);
}

TEST(OversteerMetrics, WithoutOversteerOrWithAConstantSignalTheCorrelationsAreUndefined) {
  std::vector<SideSlipSignals> s = quiet_drive(500);
  std::vector<HeadMotion> platform(s.size());
  OversteerMetrics m = oversteer_metrics(s, platform, 2.5, kDt);
  EXPECT_EQ(m.events, 0);
  EXPECT_EQ(m.window_s, 0.0);
  EXPECT_TRUE(std::isnan(m.platform_fy_vs_direct_lateral_correlation));
  EXPECT_TRUE(std::isnan(m.platform_yaw_rate_vs_side_slip_rate_correlation));
  // A window, but the platform does not move in it: constant, so no correlation either.
  oversteer(s, 100, 150, 3.0, 1.0);
  m = oversteer_metrics(s, platform, 2.5, kDt);
  EXPECT_EQ(m.events, 1);
  EXPECT_TRUE(std::isnan(m.platform_fy_vs_direct_lateral_correlation));
  EXPECT_TRUE(std::isnan(m.platform_yaw_rate_vs_side_slip_rate_correlation));
  EXPECT_THROW((void)oversteer_metrics(s, std::vector<HeadMotion>(3), 2.5, kDt),
               std::invalid_argument);
}

struct Series {
  std::vector<PerceivedMotion> vehicle, reference, platform;
  std::vector<HeadMotion> platform_at_head;
  std::vector<PlatformCommand> poses;
  std::vector<SideSlipSignals> side_slip;
  std::vector<LegStates> legs;

  explicit Series(std::size_t n)
      : vehicle(n),
        reference(n),
        platform(n),
        platform_at_head(n),
        poses(n),
        side_slip(n),
        legs(n) {}

  [[nodiscard]] RunSeries view(bool hexapod) const {
    RunSeries s;
    s.perceived_vehicle = vehicle;
    s.perceived_reference = reference;
    s.perceived_platform = platform;
    s.platform_at_head = platform_at_head;
    s.platform = poses;
    s.side_slip = side_slip;
    s.hexapod = hexapod;
    if (hexapod) s.legs = legs;
    return s;
  }
};

PlatformLimits symmetric_limits(double range) {
  PlatformLimits l;
  for (AxisLimits& a : l.axes) {
    a.min_position = -range;
    a.max_position = range;
    a.max_velocity = 1.0;
    a.max_acceleration = 1.0;
  }
  return l;
}

TEST(EvaluateSeries, FalseCuesAreJudgedAgainstTheReferenceTheRestAgainstTheVehicle) {
  const std::size_t n = 400;
  Series x(n);
  // f_y: the reference asks for +1 throughout, the platform gives +1 then -1 (half the run a
  // clear reversal), the vehicle is felt as nothing (below any threshold).
  for (std::size_t i = 0; i < n; ++i) {
    x.reference[i].specific_force.y() = 1.0;
    x.platform[i].specific_force.y() = i < n / 2 ? 1.0 : -1.0;
  }
  const RunMetrics m = evaluate_series(x.view(false), symmetric_limits(0.4), MetricsSettings{});
  const ChannelMetrics& fy = m.channels[1];
  EXPECT_NEAR(fy.false_cue_share, 0.5, 1e-12);     // vs the vehicle it would be 0
  EXPECT_NEAR(fy.spurious_cue_share, 1.0, 1e-12);  // always above threshold, the vehicle never
  EXPECT_NEAR(fy.rmse, 1.0, 1e-12);
  EXPECT_NEAR(fy.reference_rmse, std::sqrt(2.0), 1e-12);  // error 2 on half the samples
  EXPECT_EQ(fy.peak_error, 1.0);
  EXPECT_EQ(m.samples, n);
  // Nothing else moved.
  for (int c : {0, 2, 3, 4, 5}) EXPECT_EQ(m.channels[static_cast<std::size_t>(c)].rmse, 0.0);
  // The counters are the run's own, not the series'.
  EXPECT_EQ(m.limit_hits.ticks, 0u);
  EXPECT_EQ(m.limit_violations, 0u);
  EXPECT_FALSE(m.hexapod);
}

TEST(EvaluateSeries, WorkspaceUseAndLegRangesOfThePoses) {
  const std::size_t n = 50;
  Series x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(n - 1);  // 0..1
    x.poses[i][Axis::kSurge].position = 0.3 * u;                           // 0.75 of 0.4
    x.poses[i][Axis::kRoll].position = -0.1 * u;                           // 0.25 of -0.4
    for (int l = 0; l < kLegs; ++l) x.legs[i][l].length = 1.0 + 0.01 * l + 0.2 * u;
  }
  const RunMetrics m = evaluate_series(x.view(true), symmetric_limits(0.4), MetricsSettings{});
  EXPECT_NEAR(m.workspace_use[0], 0.75, 1e-12);
  EXPECT_NEAR(m.workspace_use[3], 0.25, 1e-12);
  EXPECT_EQ(m.workspace_use[1], 0.0);
  ASSERT_TRUE(m.hexapod);
  for (int l = 0; l < kLegs; ++l) {
    EXPECT_NEAR(m.leg_min[l], 1.0 + 0.01 * l, 1e-12);
    EXPECT_NEAR(m.leg_max[l], 1.2 + 0.01 * l, 1e-12);
  }
}

TEST(EvaluateSeries, SeriesOfDifferentLengthsAreRefused) {
  Series x(20);
  RunSeries s = x.view(true);
  s.platform = s.platform.first(19);
  EXPECT_THROW((void)evaluate_series(s, symmetric_limits(0.4), MetricsSettings{}),
               std::invalid_argument);
  s = x.view(true);
  s.legs = {};
  EXPECT_THROW((void)evaluate_series(s, symmetric_limits(0.4), MetricsSettings{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
