// The laps of a drive (evaluation/laps.hpp) on circuits whose laps are known by construction:
// the oval of the track-preview tests, driven at a constant speed, closes a lap at every
// multiple of its length.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "mpcue/evaluation/laps.hpp"
#include "support/oval_circuit.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

std::vector<VehicleSample> oval(double laps, bool with_position = true) {
  const double step = test_support::kOvalSpeed * kDt;
  const auto n = static_cast<int>(laps * test_support::kOvalLapLength / step);
  std::vector<VehicleSample> samples;
  for (int k = 0; k <= n; ++k)
    samples.push_back(test_support::oval_circuit_sample(step * k, kDt * k, with_position));
  return samples;
}

// The first tick at or past distance s (the oval starts at s = 0 heading +x, so a lap closes at
// the first tick whose position is past the start line x = 0 again).
std::size_t first_tick_past(double s) {
  return static_cast<std::size_t>(std::ceil(s / (test_support::kOvalSpeed * kDt)));
}

TEST(Laps, AnOvalClosesALapAtEveryMultipleOfItsLength) {
  const std::vector<VehicleSample> samples = oval(2.5);
  const std::vector<Lap> laps = split_laps(samples);
  ASSERT_EQ(laps.size(), 3U);
  const std::size_t second = first_tick_past(test_support::kOvalLapLength);
  const std::size_t third = first_tick_past(2.0 * test_support::kOvalLapLength);
  EXPECT_EQ(laps[0].first, 0U);
  EXPECT_EQ(laps[0].end, second);
  EXPECT_EQ(laps[1].first, second);
  EXPECT_EQ(laps[1].end, third);
  EXPECT_EQ(laps[2].first, third);
  EXPECT_EQ(laps[2].end, samples.size());
  EXPECT_TRUE(laps[0].closed);
  EXPECT_TRUE(laps[1].closed);
  EXPECT_FALSE(laps[2].closed);  // the drive ended half-way round
  // Each lap's length is the oval's (the chord of each 0.3 m step on the curves: well under
  // a millimetre short), the last half of it.
  EXPECT_NEAR(laps[0].length, test_support::kOvalLapLength, 0.5);
  EXPECT_NEAR(laps[1].length, test_support::kOvalLapLength, 0.5);
  EXPECT_NEAR(laps[2].length, 0.5 * test_support::kOvalLapLength, 0.5);
}

TEST(Laps, ALoopShorterThanTheLeastLapLengthClosesOnlyOnceThatIsDriven) {
  // A 50 m circle (314 m round) with laps of at least 400 m: the first return to the start
  // that counts is the second, at 628 m.
  const double radius = 50.0, speed = 20.0;
  std::vector<VehicleSample> samples;
  for (int k = 0; k <= 5000; ++k) {
    const double a = speed * kDt * k / radius;
    VehicleSample v;
    v.t = kDt * k;
    v.position = {radius * std::sin(a), radius - radius * std::cos(a), 0.0};
    v.has_position = true;
    samples.push_back(v);
  }
  const std::vector<Lap> laps = split_laps(samples);
  const double round = 2.0 * std::numbers::pi * radius;
  ASSERT_EQ(laps.size(), 2U);  // 1000 m driven: closes at 628 m; 942 m is under 400 m later
  EXPECT_EQ(laps[1].first, static_cast<std::size_t>(std::ceil(2.0 * round / (speed * kDt))));
  // With a least lap length under one round every return closes a lap.
  const std::vector<Lap> short_laps = split_laps(samples, {25.0, 300.0});
  EXPECT_EQ(short_laps.size(), 4U);  // closes at 314, 628 and 942 m
}

TEST(Laps, SamplesWithoutPositionAreOneLapAndAGapInPositionsIsBridged) {
  const std::vector<Lap> none = split_laps(oval(2.5, false));
  ASSERT_EQ(none.size(), 1U);
  EXPECT_FALSE(none[0].closed);
  EXPECT_EQ(none[0].end, oval(2.5, false).size());
  EXPECT_TRUE(split_laps(std::vector<VehicleSample>{}).size() == 1U);
  // 10 s without a position in the first lap (the far straight and curve): the lap closes where
  // it did, on the distance the positions it has do add up to (the gap's chord counts).
  std::vector<VehicleSample> gap = oval(1.5);
  for (std::size_t k = 1000; k < 2000; ++k) gap[k].has_position = false;
  const std::vector<Lap> laps = split_laps(gap);
  ASSERT_EQ(laps.size(), 2U);
  EXPECT_EQ(laps[1].first, first_tick_past(test_support::kOvalLapLength));
  // Non-finite positions flagged as present (a log's empty cells, as read) are no positions.
  std::vector<VehicleSample> holes = oval(1.5);
  for (std::size_t k = 1000; k < 1100; ++k) holes[k].position.x() = std::nan("");
  holes[1200].position.y() = INFINITY;
  const std::vector<Lap> bridged = split_laps(holes);
  ASSERT_EQ(bridged.size(), 2U);
  EXPECT_EQ(bridged[1].first, first_tick_past(test_support::kOvalLapLength));
}

TEST(Laps, DrivingTheCircuitBackwardsClosesWhereItStarted) {
  // Reversed in time: the same oval clockwise; the start heading is the reversed one, so laps
  // still close at every multiple of the length.
  std::vector<VehicleSample> samples = oval(2.2);
  std::vector<VehicleSample> reversed(samples.rbegin(), samples.rend());
  const std::vector<Lap> laps = split_laps(reversed);
  ASSERT_EQ(laps.size(), 3U);
  EXPECT_TRUE(laps[0].closed);
  EXPECT_TRUE(laps[1].closed);
  EXPECT_NEAR(static_cast<double>(laps[1].first),
              static_cast<double>(first_tick_past(test_support::kOvalLapLength)), 1.0);
}

TEST(Laps, SettingsThatAreNotPositiveAndFiniteAreRefused) {
  const std::vector<VehicleSample> samples = oval(0.1);
  for (const LapSplitSettings& s :
       {LapSplitSettings{0.0, 400.0}, LapSplitSettings{25.0, -1.0},
        LapSplitSettings{std::nan(""), 400.0}, LapSplitSettings{25.0, INFINITY}})
    EXPECT_THROW((void)split_laps(samples, s), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
