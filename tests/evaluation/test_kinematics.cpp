// Head kinematics of platform and vehicle: physical sign tests (docs/design.md §2), magnitudes, and
// the Euler-rate map checked against a numerical derivative of the rotation matrix.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "mpcue/evaluation/kinematics.hpp"

namespace mpcue {
namespace {

constexpr double g = 9.81;

PlatformCommand static_tilt(double roll, double pitch, double yaw = 0.0) {
  PlatformCommand c;
  c[Axis::kRoll].position = roll;
  c[Axis::kPitch].position = pitch;
  c[Axis::kYaw].position = yaw;
  return c;
}

TEST(Kinematics, RotationIsZyx) {
  const double roll = 0.3, pitch = -0.2, yaw = 1.1;
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_LT((rotation_from_euler(roll, pitch, yaw) - expected).norm(), 1e-15);
}

TEST(Kinematics, EulerRateMapMatchesDerivativeOfRotation) {
  // omega_body^ = R^T dR/dt, with dR/dt by central differences along an arbitrary trajectory.
  const auto angles = [](double t) {
    return Eigen::Vector3d(0.4 * std::sin(1.3 * t), -0.3 * std::cos(0.7 * t),
                           2.0 * std::sin(0.5 * t));
  };
  const auto rates = [](double t) {
    return Eigen::Vector3d(0.4 * 1.3 * std::cos(1.3 * t), 0.3 * 0.7 * std::sin(0.7 * t),
                           2.0 * 0.5 * std::cos(0.5 * t));
  };
  const auto rot = [&](double t) {
    const Eigen::Vector3d a = angles(t);
    return rotation_from_euler(a.x(), a.y(), a.z());
  };
  const double h = 1e-6;
  for (const double t : {0.0, 0.4, 1.7, 3.2}) {
    const Eigen::Matrix3d w_hat = rot(t).transpose() * (rot(t + h) - rot(t - h)) / (2.0 * h);
    const Eigen::Vector3d w_numeric(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
    const Eigen::Vector3d a = angles(t);
    PlatformCommand c = static_tilt(a.x(), a.y(), a.z());
    c[Axis::kRoll].velocity = rates(t).x();
    c[Axis::kPitch].velocity = rates(t).y();
    c[Axis::kYaw].velocity = rates(t).z();
    EXPECT_LT((platform_motion_at_head(c).angular_velocity - w_numeric).norm(), 1e-8) << t;
    EXPECT_LT((euler_rates_to_body_rates(a.x(), a.y()) * rates(t) - w_numeric).norm(), 1e-8) << t;
  }
}

TEST(Kinematics, PlatformAtRestFeelsNothing) {
  const HeadMotion m = platform_motion_at_head(PlatformCommand{});
  EXPECT_EQ(m.specific_force.norm(), 0.0);
  EXPECT_EQ(m.angular_velocity.norm(), 0.0);
}

TEST(Kinematics, NoseUpTiltCuesForwardAcceleration) {
  // docs/design.md §2: pitch < 0 is nose up; gravity presses the driver into the seat back: f_x >
  // 0.
  const double pitch = -0.1;
  const HeadMotion m = platform_motion_at_head(static_tilt(0.0, pitch));
  EXPECT_GT(m.specific_force.x(), 0.0);
  EXPECT_NEAR(m.specific_force.x(), -g * std::sin(pitch), 1e-12);
  EXPECT_NEAR(m.specific_force.y(), 0.0, 1e-12);
  EXPECT_NEAR(m.specific_force.z(), g * std::cos(pitch) - g, 1e-12);
}

TEST(Kinematics, RightSideDownRollCuesLeftTurn) {
  // docs/design.md §2: roll > 0 lowers the right side; the driver is pressed to the right as in a
  // left turn: f_y > 0.
  const double roll = 0.12;
  const HeadMotion m = platform_motion_at_head(static_tilt(roll, 0.0));
  EXPECT_GT(m.specific_force.y(), 0.0);
  EXPECT_NEAR(m.specific_force.y(), g * std::sin(roll), 1e-12);
  EXPECT_NEAR(m.specific_force.x(), 0.0, 1e-12);
}

TEST(Kinematics, CombinedTiltMagnitudesAndYawInvariance) {
  const double roll = 0.2, pitch = -0.15;
  for (const double yaw : {0.0, 0.7, -2.0}) {
    const HeadMotion m = platform_motion_at_head(static_tilt(roll, pitch, yaw));
    EXPECT_NEAR(m.specific_force.x(), -g * std::sin(pitch), 1e-12) << yaw;
    EXPECT_NEAR(m.specific_force.y(), g * std::sin(roll) * std::cos(pitch), 1e-12) << yaw;
    EXPECT_NEAR(m.specific_force.z(), g * std::cos(roll) * std::cos(pitch) - g, 1e-12) << yaw;
  }
}

TEST(Kinematics, PlatformLinearAccelerationInWorldFrame) {
  PlatformCommand c;
  c[Axis::kSurge].acceleration = 1.5;
  c[Axis::kHeave].acceleration = 0.5;
  HeadMotion m = platform_motion_at_head(c);
  EXPECT_NEAR(m.specific_force.x(), 1.5, 1e-15);
  EXPECT_NEAR(m.specific_force.z(), 0.5, 1e-15);
  // Yawed 90 deg left, the world x acceleration is to the platform's right: f_y = -1.5.
  c[Axis::kYaw].position = std::numbers::pi / 2.0;
  m = platform_motion_at_head(c);
  EXPECT_NEAR(m.specific_force.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.specific_force.y(), -1.5, 1e-12);
}

TEST(Kinematics, PureYawRateIsBodyYawRate) {
  PlatformCommand c;
  c[Axis::kYaw].velocity = 0.3;
  const HeadMotion m = platform_motion_at_head(c);
  EXPECT_NEAR(m.angular_velocity.x(), 0.0, 1e-15);
  EXPECT_NEAR(m.angular_velocity.y(), 0.0, 1e-15);
  EXPECT_NEAR(m.angular_velocity.z(), 0.3, 1e-15);
  // Pitched, a yaw rate shows on the roll and yaw canals: p = -psi' sin(pitch).
  c[Axis::kPitch].position = -0.2;
  const HeadMotion pitched = platform_motion_at_head(c);
  EXPECT_NEAR(pitched.angular_velocity.x(), -0.3 * std::sin(-0.2), 1e-15);
  EXPECT_NEAR(pitched.angular_velocity.z(), 0.3 * std::cos(-0.2), 1e-15);
}

TEST(Kinematics, VehicleAtRestFeelsNothingAnywhere) {
  const HeadMotion m = vehicle_motion_at_head(VehicleSample{}, {0.5, -0.4, 0.8});
  EXPECT_EQ(m.specific_force.norm(), 0.0);
  EXPECT_EQ(m.angular_velocity.norm(), 0.0);
}

TEST(Kinematics, VehicleHeadAheadOfCgInAYawTurnFeelsCentripetalForce) {
  // Head 1 m ahead of the CG, yaw rate r: centripetal -r^2 * 1 m along x, towards the yaw axis.
  VehicleSample s;
  s.specific_force = {0.0, 3.0, g};
  s.angular_velocity = {0.0, 0.0, 0.5};
  const HeadMotion m = vehicle_motion_at_head(s, {1.0, 0.0, 0.0});
  EXPECT_NEAR(m.specific_force.x(), -0.25, 1e-15);
  EXPECT_NEAR(m.specific_force.y(), 3.0, 1e-15);
  EXPECT_NEAR(m.specific_force.z(), 0.0, 1e-15);
  EXPECT_EQ(m.angular_velocity, s.angular_velocity);
}

TEST(Kinematics, VehicleAngularAccelerationUsedOnlyWhenPresent) {
  // Yaw acceleration with the head 1 m ahead: tangential +alpha along y (to the left).
  VehicleSample s;
  s.angular_acceleration = {0.0, 0.0, 2.0};
  EXPECT_NEAR(vehicle_motion_at_head(s, {1.0, 0.0, 0.0}).specific_force.y(), 0.0, 1e-15);
  s.has_angular_acceleration = true;
  EXPECT_NEAR(vehicle_motion_at_head(s, {1.0, 0.0, 0.0}).specific_force.y(), 2.0, 1e-15);
  // Roll acceleration (right side going down) with the head 0.8 m above the roll axis: the head
  // is thrown to the right (-y), and the roll rate pulls it towards the axis (-z).
  VehicleSample r;
  r.angular_velocity = {0.5, 0.0, 0.0};
  r.angular_acceleration = {1.0, 0.0, 0.0};
  r.has_angular_acceleration = true;
  const HeadMotion m = vehicle_motion_at_head(r, {0.0, 0.0, 0.8});
  EXPECT_NEAR(m.specific_force.y(), -0.8, 1e-15);
  EXPECT_NEAR(m.specific_force.z(), -0.25 * 0.8, 1e-15);
}

}  // namespace
}  // namespace mpcue
