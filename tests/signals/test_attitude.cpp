// The attitude module (signals/attitude.hpp) against closed forms written here: elementary
// rotations multiplied by hand, 90-degree turns of the axes, small angles, orthonormality, the
// Euler-rate map against a finite difference of R and against its inverse, gravity's reaction.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include <Eigen/LU>  // determinant()

#include "mpcue/signals/attitude.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {
namespace {

constexpr double kQuarter = std::numbers::pi / 2.0;

Eigen::Matrix3d rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

// Attitudes away from gimbal lock (|pitch| < 90 deg), some large.
const std::array<Eigen::Vector3d, 6> kAttitudes = {
    Eigen::Vector3d(0.0, 0.0, 0.0),   Eigen::Vector3d(0.3, -0.2, 1.1),
    Eigen::Vector3d(-1.2, 0.7, -2.9), Eigen::Vector3d(2.5, -1.4, 0.4),
    Eigen::Vector3d(0.01, 0.02, 3.1), Eigen::Vector3d(-3.0, 1.5, -0.6)};

TEST(Attitude, RotationIsRzRyRx) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d expected = rz(e.z()) * ry(e.y()) * rx(e.x());
    EXPECT_LT((rotation_from_euler(e.x(), e.y(), e.z()) - expected).norm(), 1e-15) << e;
    EXPECT_LT((tilt_rotation(e.x(), e.y()) - ry(e.y()) * rx(e.x())).norm(), 1e-15) << e;
  }
}

TEST(Attitude, RotationIsOrthonormalWithDeterminantOne) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d r = rotation_from_euler(e.x(), e.y(), e.z());
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-15) << e;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15) << e;
  }
}

TEST(Attitude, QuarterTurnsMoveTheAxesAsIso8855Says) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  // Yaw 90 deg (turning left): the body's x points along world y.
  EXPECT_LT((rotation_from_euler(0, 0, kQuarter) * x - y).norm(), 1e-15);
  // Pitch 90 deg (nose down): x points down.
  EXPECT_LT((rotation_from_euler(0, kQuarter, 0) * x + z).norm(), 1e-15);
  // Roll 90 deg (right side down): the left axis y points up.
  EXPECT_LT((rotation_from_euler(kQuarter, 0, 0) * y - z).norm(), 1e-15);
  // Roll then yaw, 90 deg each: y goes up (roll), and up stays up (yaw about z).
  EXPECT_LT((rotation_from_euler(kQuarter, 0, kQuarter) * y - z).norm(), 1e-15);
}

TEST(Attitude, SmallAnglesGiveIdentityPlusSkew) {
  const Eigen::Vector3d e(1e-4, -2e-4, 3e-4);
  const Eigen::Matrix3d linear = Eigen::Matrix3d::Identity() + skew(e);
  EXPECT_LT((rotation_from_euler(e.x(), e.y(), e.z()) - linear).norm(),
            e.squaredNorm());  // O(angle^2)
  EXPECT_LT((euler_rates_to_body_rates(e.x(), e.y()) - Eigen::Matrix3d::Identity()).norm(), 1e-3);
}

TEST(Attitude, RateMapGivesTheBodyAngularVelocityOfR) {
  // omega_body from R^T R' (R' by a central difference along a smooth attitude path).
  const auto angles = [](double t) {
    return Eigen::Vector3d(0.4 * std::sin(1.3 * t), -0.3 * std::cos(0.7 * t), 2.0 * t);
  };
  const auto rates = [](double t) {
    return Eigen::Vector3d(0.52 * std::cos(1.3 * t), 0.21 * std::sin(0.7 * t), 2.0);
  };
  const auto r = [](const Eigen::Vector3d& a) { return rotation_from_euler(a.x(), a.y(), a.z()); };
  const double h = 1e-6;
  for (double t : {0.0, 0.4, 1.7, 3.2}) {
    const Eigen::Matrix3d w_hat =
        r(angles(t)).transpose() * (r(angles(t + h)) - r(angles(t - h))) / (2 * h);
    const Eigen::Vector3d w_numeric(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
    const Eigen::Vector3d a = angles(t);
    EXPECT_LT((euler_rates_to_body_rates(a.x(), a.y()) * rates(t) - w_numeric).norm(), 1e-8) << t;

    // E' against a central difference of E along the same path.
    const Eigen::Matrix3d e_dot_numeric =
        (euler_rates_to_body_rates(angles(t + h).x(), angles(t + h).y()) -
         euler_rates_to_body_rates(angles(t - h).x(), angles(t - h).y())) /
        (2 * h);
    const Eigen::Vector3d d = rates(t);
    EXPECT_LT((euler_rate_map_derivative(a.x(), a.y(), d.x(), d.y()) - e_dot_numeric).norm(), 1e-8)
        << t;
  }
}

TEST(Attitude, InverseRateMapUndoesTheRateMap) {
  for (const auto& e : kAttitudes) {
    const Eigen::Matrix3d product =
        body_rates_to_euler_rates(e.x(), e.y()) * euler_rates_to_body_rates(e.x(), e.y());
    EXPECT_LT((product - Eigen::Matrix3d::Identity()).norm(), 1e-13) << e;
  }
  // Level: body rates and Euler rates coincide.
  EXPECT_EQ(body_rates_to_euler_rates(0.0, 0.0), Eigen::Matrix3d::Identity());
}

TEST(Attitude, GravityReactionIsRTransposeTimesUp) {
  for (const auto& e : kAttitudes) {
    const Eigen::Vector3d expected =
        (rz(e.z()) * ry(e.y()) * rx(e.x())).transpose() * Eigen::Vector3d(0, 0, kGravity);
    EXPECT_LT((gravity_reaction_in_body(e.x(), e.y()) - expected).norm(), 1e-14) << e;
  }
  EXPECT_EQ(gravity_reaction_in_body(0.0, 0.0), Eigen::Vector3d(0.0, 0.0, kGravity));
  // Nose up: the seat back pushes forward; right side down: the seat pushes towards +y.
  EXPECT_NEAR(gravity_reaction_in_body(0.0, -0.1).x(), kGravity * std::sin(0.1), 1e-15);
  EXPECT_NEAR(gravity_reaction_in_body(kQuarter, 0.0).y(), kGravity, 1e-15);
  EXPECT_NEAR(gravity_reaction_in_body(kQuarter, 0.0).z(), 0.0, 1e-15);
}

TEST(Units, AngleAndFrequencyConversions) {
  EXPECT_EQ(deg_to_rad(180.0), std::numbers::pi);
  EXPECT_EQ(rad_to_deg(std::numbers::pi), 180.0);
  EXPECT_NEAR(deg_to_rad(90.0), kQuarter, 1e-16);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(37.5)), 37.5, 1e-13);
  EXPECT_EQ(hz_to_rad_s(1.0), 2.0 * std::numbers::pi);
  static_assert(deg_to_rad(0.0) == 0.0 && noexcept(rotation_from_euler(0, 0, 0)));
}

}  // namespace
}  // namespace mpcue
