// Hexapod kinematics against independent truth: closed forms of pure heave, finite differences
// of the leg lengths, the geometry's symmetries and the forward/inverse round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

PoseVector random_pose(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseVector q;
  for (int k = 0; k < 6; ++k) q[k] = scale * u(rng) * (k < 3 ? 0.15 : 10 * kDeg);
  return q;
}

class HexapodPresets : public ::testing::TestWithParam<std::string> {
 protected:
  HexapodKinematics hexapod{hexapod_preset(GetParam())};
};

TEST_P(HexapodPresets, NeutralLegsHaveTheNeutralLength) {
  const double expected = GetParam() == "dim-hexapod" ? 1.21 : 1.3;
  for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(hexapod.neutral_lengths()[i], expected, 1e-12) << i;
}

TEST_P(HexapodPresets, PureHeaveMatchesTheClosedForm) {
  // Every leg: horizontal offset d (unchanged by heave) and vertical extent H + z.
  const HexapodGeometry& g = hexapod.geometry();
  for (double z : {-0.2, -0.05, 0.0, 0.1, 0.2}) {
    PoseVector q = PoseVector::Zero();
    q[2] = z;
    const LegVector L = hexapod.leg_lengths(q);
    for (int i = 0; i < kLegs; ++i) {
      const Eigen::Vector3d d = g.platform_joints[i] - g.base_joints[i];
      const double h = g.neutral_height + z + d.z();
      EXPECT_NEAR(L[i], std::sqrt(d.head<2>().squaredNorm() + h * h), 1e-12);
    }
  }
}

TEST_P(HexapodPresets, SymmetricPosesGiveSymmetricLegs) {
  for (double a : {-0.1, 0.05, 0.15}) {
    PoseVector heave = PoseVector::Zero();
    heave[2] = a;
    const LegVector h = hexapod.leg_lengths(heave);
    for (int i = 1; i < kLegs; ++i) EXPECT_NEAR(h[i], h[0], 1e-12);
    // Pure yaw: the three-fold symmetry makes legs 1, 3, 5 and legs 2, 4, 6 equal; the mirror
    // about the x-z plane maps leg 1 at +yaw onto leg 2 at -yaw.
    PoseVector yaw = PoseVector::Zero(), minus = PoseVector::Zero();
    yaw[5] = 10 * a;
    minus[5] = -10 * a;
    const LegVector y = hexapod.leg_lengths(yaw), m = hexapod.leg_lengths(minus);
    EXPECT_NEAR(y[2], y[0], 1e-12);
    EXPECT_NEAR(y[4], y[0], 1e-12);
    EXPECT_NEAR(y[3], y[1], 1e-12);
    EXPECT_NEAR(y[5], y[1], 1e-12);
    EXPECT_NEAR(y[0], m[1], 1e-12);
    // Pure sway mirrors: +y on leg 1 is -y on leg 2 (legs 1 and 2 mirror about the x-z plane).
    PoseVector sway = PoseVector::Zero(), sway_minus = PoseVector::Zero();
    sway[1] = a;
    sway_minus[1] = -a;
    EXPECT_NEAR(hexapod.leg_lengths(sway)[0], hexapod.leg_lengths(sway_minus)[1], 1e-12);
  }
}

TEST_P(HexapodPresets, SignsOfSimpleMotions) {
  PoseVector up = PoseVector::Zero();
  up[2] = 0.05;
  const LegVector n = hexapod.neutral_lengths();
  for (int i = 0; i < kLegs; ++i) EXPECT_GT(hexapod.leg_lengths(up)[i], n[i]);
  // Positive roll (ISO 8855: about x forward) lifts the left side (y > 0): the leg whose
  // platform joint is furthest left lengthens, the one furthest right shortens.
  const HexapodGeometry& g = hexapod.geometry();
  int left = 0, right = 0;
  for (int i = 0; i < kLegs; ++i) {
    if (g.platform_joints[i].y() > g.platform_joints[left].y()) left = i;
    if (g.platform_joints[i].y() < g.platform_joints[right].y()) right = i;
  }
  PoseVector roll = PoseVector::Zero();
  roll[3] = 5 * kDeg;
  EXPECT_GT(hexapod.leg_lengths(roll)[left], n[left]);
  EXPECT_LT(hexapod.leg_lengths(roll)[right], n[right]);
}

TEST_P(HexapodPresets, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const PoseVector q = random_pose(rng, 1.0);
    const HexapodJacobian J = hexapod.jacobian(q);
    for (int k = 0; k < 6; ++k) {
      const double h = 1e-6;
      PoseVector p = q, m = q;
      p[k] += h;
      m[k] -= h;
      const LegVector fd = (hexapod.leg_lengths(p) - hexapod.leg_lengths(m)) / (2 * h);
      for (int i = 0; i < kLegs; ++i) EXPECT_NEAR(J(i, k), fd[i], 1e-8) << trial << " " << k;
    }
  }
}

TEST_P(HexapodPresets, LegRatesAndAccelerationsMatchFiniteDifferences) {
  // Along q(t) = q0 + v t + a t^2 / 2 the legs' first and second derivatives at t = 0.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const PoseVector q0 = random_pose(rng, 1.0);
    const PoseVector v = random_pose(rng, 3.0), a = random_pose(rng, 20.0);
    PlatformCommand c = command_at_rest(q0);
    for (int k = 0; k < 6; ++k) {
      c.axes[k].velocity = v[k];
      c.axes[k].acceleration = a[k];
    }
    const LegStates legs = hexapod.legs(c);
    const double h = 1e-4;
    const auto at = [&](double t) { return hexapod.leg_lengths(q0 + v * t + a * (t * t / 2)); };
    const LegVector dl = (at(h) - at(-h)) / (2 * h);
    const LegVector ddl = (at(h) - 2 * at(0) + at(-h)) / (h * h);
    const LegVector jv = hexapod.jacobian(q0) * v;
    for (int i = 0; i < kLegs; ++i) {
      EXPECT_NEAR(legs[i].length, at(0)[i], 1e-15);
      EXPECT_NEAR(legs[i].velocity, dl[i], 1e-7);
      EXPECT_NEAR(legs[i].velocity, jv[i], 1e-12);
      EXPECT_NEAR(legs[i].acceleration, ddl[i], 1e-4);
    }
  }
}

TEST_P(HexapodPresets, ForwardKinematicsInvertsInverseKinematics) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const PoseVector q = random_pose(rng, 1.0);
    const auto f = hexapod.forward(hexapod.leg_lengths(q), PoseVector::Zero());
    ASSERT_TRUE(f.converged) << trial;
    EXPECT_LT(f.iterations, 10);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(f.pose[k], q[k], 1e-9) << trial << " " << k;
  }
}

TEST_P(HexapodPresets, CommandFromLegsRecoversRatesAndAccelerations) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    PlatformCommand c = command_at_rest(random_pose(rng, 1.0));
    const PoseVector v = random_pose(rng, 2.0), a = random_pose(rng, 10.0);
    for (int k = 0; k < 6; ++k) {
      c.axes[k].velocity = v[k];
      c.axes[k].acceleration = a[k];
    }
    bool ok = false;
    const PlatformCommand back = hexapod.command(hexapod.legs(c), PoseVector::Zero(), &ok);
    ASSERT_TRUE(ok);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(back.axes[k].position, c.axes[k].position, 1e-9);
      EXPECT_NEAR(back.axes[k].velocity, c.axes[k].velocity, 1e-8);
      EXPECT_NEAR(back.axes[k].acceleration, c.axes[k].acceleration, 1e-7);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, HexapodPresets, ::testing::Values("generic-hexapod", "dim-hexapod"));

void expect_invalid(const HexapodGeometry& g, const std::string& fragment) {
  try {
    validate(g);
    FAIL() << "no exception, expected: " << fragment;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(HexapodValidation, ClearErrors) {
  HexapodGeometry g = generic_hexapod_geometry();
  {
    HexapodGeometry b = g;
    b.actuators[2].max_length = 1.25;  // neutral leg is 1.3 m
    expect_invalid(b, "neutral pose outside the stroke: leg 3");
  }
  {
    HexapodGeometry b = g;
    b.park[2] = -0.5;
    expect_invalid(b, "park pose outside the stroke");
  }
  {
    // All platform joints at one point: the platform can rotate about it freely.
    HexapodGeometry b = g;
    b.platform_joints.fill(Eigen::Vector3d::Zero());
    b.actuators.fill({0.5, 2.0, 1.0, 1.0, 1.0});
    expect_invalid(b, "platform joints all coincide");
  }
  {
    // Platform joints on one line: nothing resists a roll about it (was reported as a stroke
    // or singularity problem, which points the rig builder the wrong way).
    HexapodGeometry b = g;
    for (int i = 0; i < kLegs; ++i) b.platform_joints[i] = Eigen::Vector3d(0.1 * i - 0.25, 0, 0);
    b.actuators.fill({0.5, 2.0, 1.0, 1.0, 1.0});
    expect_invalid(b, "platform joints are collinear");
  }
  {
    HexapodGeometry b = g;
    b.base_joints[0].x() = NAN;
    expect_invalid(b, "leg 1: joint coordinates must be finite");
  }
  {
    HexapodGeometry b = g;
    b.actuators[4].min_length = 1.6;
    expect_invalid(b, "leg 5: stroke");
  }
  {
    HexapodGeometry b = g;
    b.actuators[0].max_jerk = 0.0;
    expect_invalid(b, "max_jerk");
  }
  {
    HexapodGeometry b = g;
    b.neutral_height = -1.0;
    expect_invalid(b, "neutral_height");
  }
  EXPECT_THROW((void)hexapod_preset("stewart"), std::invalid_argument);
  EXPECT_THROW((void)neutral_height_for_leg_length(g, 0, 0.1), std::invalid_argument);
}

TEST(HexapodPresetsList, NamesAndCartesianBoxes) {
  for (const std::string& n : hexapod_preset_names()) {
    EXPECT_EQ(hexapod_preset(n).name, n);
    EXPECT_EQ(platform_preset(n).name, n);
  }
}

}  // namespace
}  // namespace mpcue
