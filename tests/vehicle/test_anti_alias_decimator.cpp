// The anti-alias decimator (issue 9, item 5): the identity at one sample per period; against
// the closed form of its triangular FIR, sinc^2, for a vibration above the control Nyquist
// frequency and for an in-band cue; linear phase (a ramp is delayed by n - 1 raw samples);
// non-finite values left out; angles across the wrap; no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "mpcue/vehicle/anti_alias_decimator.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

constexpr double kPi = std::numbers::pi;

// |H| of the 2n-1 tap triangle (two n-tap boxes) at f, for raw rate fs.
double triangle_gain(double f, double fs, int n) {
  const double box = std::sin(n * kPi * f / fs) / (n * std::sin(kPi * f / fs));
  return box * box;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Heave vibration f_z = g + amplitude sin(2 pi f t), sampled at fs, decimated by n; returns the
// control-rate f_z - g after the filter has settled (first second dropped).
std::vector<double> decimated_heave(double f, double amplitude, double fs, int n, double seconds) {
  AntiAliasDecimator decimator;
  std::vector<double> out;
  const auto periods = static_cast<int>(seconds * fs / n);
  for (int k = 0; k < periods; ++k) {
    for (int i = 0; i < n; ++i) {
      VehicleSample s;
      s.t = (k * n + i) / fs;
      s.specific_force.z() = kGravity + amplitude * std::sin(2 * kPi * f * s.t);
      decimator.add(s);
    }
    VehicleSample y;
    EXPECT_TRUE(decimator.take(y));
    if (k * n / fs >= 1.0) out.push_back(y.specific_force.z() - kGravity);
  }
  return out;
}

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

TEST(AntiAliasDecimator, OneSamplePerPeriodPassesBitForBit) {
  AntiAliasDecimator decimator;
  for (int k = 0; k < 50; ++k) {
    VehicleSample s;
    s.t = 0.01 * k;
    s.specific_force = {std::sin(k * 1.3), -0.0, k % 7 == 0 ? std::nan("") : 9.81 + 1e-17 * k};
    s.angular_velocity = {1.0 / (k + 1), std::cos(k * 0.7), 1e300};
    s.velocity = {20.0 + k, std::numeric_limits<double>::infinity(), 0.1};
    s.attitude = {0.0, 0.1, kPi - 1e-3 * k};
    s.has_attitude = true;
    s.paused = k % 5 == 0;
    decimator.add(s);
    VehicleSample y;
    ASSERT_TRUE(decimator.take(y));
    EXPECT_TRUE(same_bits(y.t, s.t));
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(same_bits(y.specific_force[c], s.specific_force[c])) << k << " " << c;
      EXPECT_TRUE(same_bits(y.angular_velocity[c], s.angular_velocity[c]));
      EXPECT_TRUE(same_bits(y.velocity[c], s.velocity[c]));
      EXPECT_TRUE(same_bits(y.attitude[c], s.attitude[c]));
    }
    EXPECT_EQ(y.paused, s.paused);
  }
}

TEST(AntiAliasDecimator, VibrationAboveTheControlNyquistDoesNotAlias) {
  // The case: 110 Hz, 3 m/s^2 logged at 1 kHz, cued at 100 Hz. Picking single samples
  // gives a 10 Hz buzz of 3 / sqrt(2) = 2.1 m/s^2 rms; the filter leaves 3 |H(110 Hz)| / sqrt(2).
  const std::vector<double> alias = decimated_heave(110.0, 3.0, 1000.0, 10, 5.0);
  const double expected = 3.0 * triangle_gain(110.0, 1000.0, 10) / std::sqrt(2.0);
  EXPECT_LT(rms(alias), 0.05);
  EXPECT_NEAR(rms(alias), expected, 0.05 * expected);
  // And at the worst place, the first sidelobe (150 Hz -> 50 Hz), still below 0.05 of the input.
  const std::vector<double> sidelobe = decimated_heave(152.0, 1.0, 1000.0, 10, 5.0);
  EXPECT_LT(rms(sidelobe) * std::sqrt(2.0), 0.05);
}

TEST(AntiAliasDecimator, InBandCuesPassWithinOnePercent) {
  for (const double f : {0.5, 1.0, 2.0, 5.0}) {
    const std::vector<double> y = decimated_heave(f, 1.0, 1000.0, 10, 5.0);
    const double gain = rms(y) * std::sqrt(2.0);
    EXPECT_NEAR(gain, triangle_gain(f, 1000.0, 10), 0.002) << f << " Hz";
    EXPECT_GT(gain, 0.99) << f << " Hz";
  }
}

TEST(AntiAliasDecimator, ARampIsDelayedByOneRawSampleLessThanAPeriod) {
  // Linear phase: a ramp comes out exact, n - 1 raw samples late (the triangle's centre).
  constexpr int n = 10;
  AntiAliasDecimator decimator;
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < n; ++i) {
      VehicleSample s;
      s.velocity.x() = 0.5 * (k * n + i);
      decimator.add(s);
    }
    VehicleSample y;
    ASSERT_TRUE(decimator.take(y));
    const int newest = k * n + n - 1;
    if (k > 0) {
      EXPECT_NEAR(y.velocity.x(), 0.5 * (newest - (n - 1)), 1e-9) << k;
    }
  }
}

TEST(AntiAliasDecimator, NonFiniteValuesAreLeftOutOfTheirChannelOnly) {
  AntiAliasDecimator decimator;
  for (int i = 0; i < 10; ++i) {
    VehicleSample s;
    s.specific_force = {2.0, i == 3 ? std::nan("") : -1.5, std::numeric_limits<double>::infinity()};
    decimator.add(s);
  }
  VehicleSample y;
  ASSERT_TRUE(decimator.take(y));
  EXPECT_DOUBLE_EQ(y.specific_force.x(), 2.0);
  EXPECT_DOUBLE_EQ(y.specific_force.y(), -1.5);
  EXPECT_TRUE(std::isnan(y.specific_force.z()));  // no finite value: for validation to replace
}

TEST(AntiAliasDecimator, AnglesAverageAcrossTheWrap) {
  AntiAliasDecimator decimator;
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 10; ++i) {
      VehicleSample s;
      s.has_attitude = true;
      s.attitude.z() = (i % 2 == 0 ? 1.0 : -1.0) * (kPi - 0.01);  // heading about +-pi
      decimator.add(s);
    }
    VehicleSample y;
    ASSERT_TRUE(decimator.take(y));
    EXPECT_NEAR(std::cos(y.attitude.z()), -1.0, 1e-3) << k;  // pointing at pi, not 0
  }
}

TEST(AntiAliasDecimator, AnEmptyPeriodStartsAfreshAndFlagsAreTheNewestSamples) {
  AntiAliasDecimator decimator;
  VehicleSample y;
  EXPECT_FALSE(decimator.take(y));
  for (int i = 0; i < 4; ++i) {
    VehicleSample s;
    s.t = i;
    s.paused = i == 3;
    s.angular_velocity.z() = 100.0;
    decimator.add(s);
  }
  EXPECT_EQ(decimator.pending(), 4u);
  ASSERT_TRUE(decimator.take(y));
  EXPECT_EQ(y.t, 3.0);
  EXPECT_TRUE(y.paused);
  EXPECT_FALSE(decimator.take(y));  // nothing arrived
  VehicleSample s;
  s.angular_velocity.z() = 1.0;
  decimator.add(s);
  decimator.add(s);
  ASSERT_TRUE(decimator.take(y));
  EXPECT_EQ(y.angular_velocity.z(), 1.0);  // nothing of the 100 rad/s before the gap
}

TEST(AntiAliasDecimator, AddAndTakeDoNotAllocate) {
  AntiAliasDecimator decimator;
  VehicleSample s, y;
  const long before = test_support::allocations();
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < 7; ++i) decimator.add(s);
    (void)decimator.take(y);
  }
  EXPECT_EQ(test_support::allocations(), before);
}

}  // namespace
}  // namespace mpcue
