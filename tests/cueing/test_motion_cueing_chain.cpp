// Safety as a property of the whole chain: for any input stream (random, spiky, NaN, lost
// samples, garbage), every command is finite and within the platform limits.
#include "mpcue/cueing/motion_cueing_chain.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

MotionCueingChain make_chain(PreprocessingMode mode, const PlatformLimits& limits) {
  PreprocessingParameters p = mode == PreprocessingMode::kBaseline
                                  ? PreprocessingParameters::baseline()
                                  : PreprocessingParameters::side_slip();
  return MotionCueingChain(
      InputLimits{}, p, std::make_unique<ClassicalWashout>(WashoutParameters{}, kDt), limits, kDt);
}

void expect_safe(const PlatformLimits& limits, const ChainTick& tick, int k) {
  ASSERT_TRUE(contains(limits, tick.command, 1e-9)) << "tick " << k;
  EXPECT_TRUE(std::isfinite(tick.reference.specific_force.sum())) << "tick " << k;
  EXPECT_TRUE(std::isfinite(tick.reference.angular_velocity.sum())) << "tick " << k;
}

double garbage(std::mt19937_64& rng) {
  // Any bit pattern: NaNs, infinities, denormals, 1e308.
  return std::bit_cast<double>(rng());
}

TEST(MotionCueingChainSafety, RandomSpikyAndNonFiniteStreamsStayInsideTheLimits) {
  for (const std::string& preset : platform_preset_names()) {
    const PlatformLimits limits = platform_preset(preset);
    for (PreprocessingMode mode : {PreprocessingMode::kBaseline, PreprocessingMode::kSideSlip}) {
      MotionCueingChain chain = make_chain(mode, limits);
      std::mt19937_64 rng(42);
      std::normal_distribution<double> normal(0.0, 1.0);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      VehicleSample s;
      for (int k = 0; k < 20000; ++k) {
        const double kind = uniform(rng);
        s.t = k * kDt;
        if (kind < 0.6) {  // a wild but finite drive: up to 6 g, fast yaw, side slip
          s.specific_force = {8.0 * normal(rng), 15.0 * normal(rng), kGravity + 5.0 * normal(rng)};
          s.angular_velocity = {0.5 * normal(rng), 0.5 * normal(rng), 1.5 * normal(rng)};
          s.velocity = {30.0 + 20.0 * normal(rng), 5.0 * normal(rng), 0.0};
        } else if (kind < 0.7) {  // kerb strike spikes
          s.specific_force.y() = (uniform(rng) < 0.5 ? -1.0 : 1.0) * (60.0 + 1e6 * uniform(rng));
        } else if (kind < 0.8) {  // non-finite values
          s.specific_force.x() = NAN;
          s.angular_velocity.z() = INFINITY;
          s.velocity.x() = -INFINITY;
        } else if (kind < 0.9) {  // garbage bytes in every field
          for (int i = 0; i < 3; ++i) {
            s.specific_force[i] = garbage(rng);
            s.angular_velocity[i] = garbage(rng);
            s.velocity[i] = garbage(rng);
            s.attitude[i] = garbage(rng);
            s.angular_acceleration[i] = garbage(rng);
          }
          s.has_attitude = uniform(rng) < 0.5;
          s.t = garbage(rng);
        } else {
          // a lost packet: the simulator repeats the last sample (nothing changes)
        }
        s.paused = uniform(rng) < 0.01;
        expect_safe(limits, chain.tick(s), k);
        if (testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST(MotionCueingChainSafety, SustainedExtremeCorneringNeverLeavesTheLimits) {
  // 4.5 g for a minute with the side-slip feature and a sliding car: the washout alone would
  // be asked for far more than the workspace; the chain still stays inside.
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain = make_chain(PreprocessingMode::kSideSlip, limits);
  VehicleSample s;
  for (int k = 0; k < 6000; ++k) {
    s.t = k * kDt;
    const double sign = (k / 300) % 2 == 0 ? 1.0 : -1.0;
    s.specific_force = {-10.0 * sign, 44.0 * sign, kGravity};
    s.angular_velocity = {0.0, 0.0, 1.0 * sign};
    s.velocity = {40.0, 6.0 * sign, 0.0};
    expect_safe(limits, chain.tick(s), k);
  }
}

TEST(MotionCueingChain, AtRestTheCommandIsNeutral) {
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain = make_chain(PreprocessingMode::kSideSlip, limits);
  VehicleSample rest;
  ChainTick tick;
  for (int k = 0; k < 100; ++k) tick = chain.tick(rest);
  for (const AxisState& a : tick.command.axes) EXPECT_EQ(a.position, 0.0);
  EXPECT_EQ(chain.limit_hits().ticks, 0u);
}

}  // namespace
}  // namespace mpcue
