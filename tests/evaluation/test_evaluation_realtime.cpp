// The head kinematics and the evaluation's perception run every tick: they must not allocate.

#include <gtest/gtest.h>

#include "support/allocation_counter.hpp"

#include <string>

#include "mpcue/evaluation/evaluation_perception.hpp"
#include "mpcue/evaluation/kinematics.hpp"

namespace mpcue {
namespace {

TEST(KinematicsRealtime, AllocationCounterSeesAllocations) {
  const long before = mpcue::test_support::allocations();
  std::string s(1000, 'x');
  EXPECT_EQ(s[999], 'x');
  EXPECT_GT(mpcue::test_support::allocations() - before, 0);
}

TEST(KinematicsRealtime, HeadMotionDoesNotAllocate) {
  PlatformCommand c;
  VehicleSample v;
  v.has_angular_acceleration = true;
  double sink = 0.0;
  const long before = mpcue::test_support::allocations();
  for (int k = 0; k < 1000; ++k) {
    const double u = std::sin(0.01 * k);
    c[Axis::kRoll].position = 0.1 * u;
    c[Axis::kPitch].velocity = u;
    c[Axis::kSurge].acceleration = u;
    v.angular_velocity = {u, 0.5 * u, -u};
    v.angular_acceleration = {0.2, u, 0.0};
    sink += platform_motion_at_head(c).specific_force.sum();
    sink += vehicle_motion_at_head(v, {0.3, 0.4, 0.8}).specific_force.sum();
  }
  EXPECT_EQ(mpcue::test_support::allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(KinematicsRealtime, EvaluationPerceptionDoesNotAllocate) {
  EvaluationPerception perception(VestibularParameters::reid_nahon(), {0.3, 0.4, 0.8}, 0.01);
  PlatformCommand c;
  VehicleSample v;
  CueingReference r;
  double sink = 0.0;
  const long before = mpcue::test_support::allocations();
  for (int k = 0; k < 1000; ++k) {
    const double u = std::sin(0.01 * k);
    c[Axis::kPitch].position = 0.05 * u;
    v.angular_velocity = {u, 0.5 * u, -u};
    r.specific_force = {u, -u, 0.1 * u};
    const PerceivedTick p = perception.step(v, r, c);
    sink += p.perceived_vehicle.specific_force.sum() +
            p.perceived_reference.angular_velocity.sum() +
            p.perceived_platform.specific_force.sum();
  }
  EXPECT_EQ(mpcue::test_support::allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace mpcue
