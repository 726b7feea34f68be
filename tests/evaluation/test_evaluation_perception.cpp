// The evaluation's perception (evaluation/evaluation_perception.hpp) against closed forms: an
// otolith feels a sustained specific force at its DC gain, a canal (Telban & Cardullo, no fast
// pole: a biproper transfer function with unit high-frequency gain) passes a rate step's first
// sample unchanged, a roll tilt is felt as g sin(roll) on y, and the head offset adds the
// centripetal -r^2 x of a yaw rate.

#include <gtest/gtest.h>

#include <cmath>

#include "mpcue/evaluation/evaluation_perception.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

TEST(EvaluationPerception, EachSignalThroughItsOwnVestibularSystem) {
  const VestibularParameters v = VestibularParameters::telban_cardullo();
  const double gain = v.otoliths[1].gain;  // the same on every axis
  ASSERT_EQ(v.canals[2].tau_s, 0.0);
  EvaluationPerception perception(v, Eigen::Vector3d::Zero(), kDt);

  VehicleSample car;
  car.specific_force = {0.5, 1.0, kGravity + 0.3};
  car.angular_velocity = {0.0, 0.0, 0.3};
  CueingReference reference;
  reference.specific_force = {0.2, -0.4, 0.1};
  reference.angular_velocity = {0.0, -0.05, 0.0};
  PlatformCommand tilted;
  const double roll = 0.05;
  tilted[Axis::kRoll].position = roll;

  PerceivedTick p = perception.step(car, reference, tilted);
  // First tick, all systems at rest: the canals' output is their input.
  EXPECT_NEAR(p.perceived_vehicle.angular_velocity.z(), 0.3, 1e-12);
  EXPECT_NEAR(p.perceived_reference.angular_velocity.y(), -0.05, 1e-12);
  EXPECT_NEAR(p.perceived_platform.angular_velocity.norm(), 0.0, 1e-15);  // a still tilt
  // 100 s later (otolith time constants <= 10 s): the DC gain.
  for (int k = 0; k < 10000; ++k) p = perception.step(car, reference, tilted);
  EXPECT_NEAR((p.vehicle_at_head.specific_force - Eigen::Vector3d(0.5, 1.0, 0.3)).norm(), 0.0,
              1e-12);
  EXPECT_NEAR((p.perceived_vehicle.specific_force - gain * Eigen::Vector3d(0.5, 1.0, 0.3)).norm(),
              0.0, 1e-6);
  EXPECT_NEAR((p.perceived_reference.specific_force - gain * reference.specific_force).norm(), 0.0,
              1e-6);
  const Eigen::Vector3d tilt(0.0, kGravity * std::sin(roll), kGravity * (std::cos(roll) - 1.0));
  EXPECT_NEAR((p.platform_at_head.specific_force - tilt).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p.perceived_platform.specific_force - gain * tilt).norm(), 0.0, 1e-6);
}

TEST(EvaluationPerception, TheVehicleIsFeltAtTheHead) {
  const Eigen::Vector3d head(0.8, 0.0, 0.0);  // 0.8 m ahead of the reference point
  EvaluationPerception perception(VestibularParameters::telban_cardullo(), head, kDt);
  VehicleSample car;
  const double r = 0.5;
  car.angular_velocity = {0.0, 0.0, r};
  const PerceivedTick p = perception.step(car, CueingReference{}, PlatformCommand{});
  EXPECT_NEAR(p.vehicle_at_head.specific_force.x(), -r * r * head.x(), 1e-12);
  EXPECT_NEAR(p.vehicle_at_head.specific_force.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.vehicle_at_head.angular_velocity.z(), r, 1e-15);
}

TEST(EvaluationPerception, InvalidSettingsAreRefusedAtSetUp) {
  EXPECT_THROW(
      EvaluationPerception(VestibularParameters::telban_cardullo(), Eigen::Vector3d::Zero(), 0.0),
      std::invalid_argument);
  VestibularParameters broken = VestibularParameters::telban_cardullo();
  broken.otoliths[0].gain = -1.0;
  EXPECT_THROW(EvaluationPerception(broken, Eigen::Vector3d::Zero(), kDt), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
