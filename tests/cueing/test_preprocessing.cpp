// Pre-processing: the side-slip decomposition (eqs. 12-13) against an analytic trajectory, Table 1
// presets, eq. 14 identities, the low-speed fade and input validation.
#include "mpcue/cueing/preprocessing.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "mpcue/cueing/input_validation.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

// An analytic planar motion: v_x, v_y, r as functions of time with known derivatives.
struct AnalyticMotion {
  static double vx(double t) { return 20.0 + 2.0 * std::sin(0.7 * t); }
  static double vy(double t) { return 1.5 * std::sin(1.3 * t); }
  static double r(double t) { return 0.4 * std::cos(0.9 * t); }
  static double vx_dot(double t) { return 1.4 * std::cos(0.7 * t); }
  static double vy_dot(double t) { return 1.95 * std::cos(1.3 * t); }
  static VehicleSample sample(double t) {
    VehicleSample s;
    s.t = t;
    s.velocity = {vx(t), vy(t), 0.0};
    s.angular_velocity = {0.0, 0.0, r(t)};
    // Body-axis kinematic acceleration of planar motion (flat road, f = a + (0,0,g)).
    s.specific_force = {vx_dot(t) - vy(t) * r(t), vy_dot(t) + vx(t) * r(t), kGravity};
    return s;
  }
};

TEST(SideSlipDecomposition, MatchesAnalyticDerivatives) {
  for (double t = 0.0; t < 10.0; t += 0.37) {
    const SideSlipSignals s = side_slip_decomposition(AnalyticMotion::sample(t), 3.0, 6.0);
    EXPECT_NEAR(s.direct_lateral_acceleration, AnalyticMotion::vy_dot(t), 1e-12);  // eq. 12
    EXPECT_NEAR(s.centrifugal_acceleration, AnalyticMotion::vx(t) * AnalyticMotion::r(t), 1e-12);
    // beta' from a central difference of atan2(v_y, v_x): independent of the closed form.
    const double h = 1e-5;
    const double beta_dot = (std::atan2(AnalyticMotion::vy(t + h), AnalyticMotion::vx(t + h)) -
                             std::atan2(AnalyticMotion::vy(t - h), AnalyticMotion::vx(t - h))) /
                            (2 * h);
    EXPECT_NEAR(s.side_slip_rate, beta_dot, 1e-7);
    EXPECT_NEAR(s.course_rate, AnalyticMotion::r(t) + beta_dot, 1e-7);  // eq. 13
    EXPECT_NEAR(s.side_slip_angle, std::atan2(AnalyticMotion::vy(t), AnalyticMotion::vx(t)), 1e-12);
    EXPECT_DOUBLE_EQ(s.weight, 1.0);
  }
}

TEST(SideSlipDecomposition, UsesAttitudeToRemoveGravityOnABankedRoad) {
  // Parked on a 10 deg bank: the accelerometer reads g tilted, but nothing accelerates.
  VehicleSample s;
  s.has_attitude = true;
  s.attitude = {0.17453, 0.05, 1.0};
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.17453, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  s.specific_force = R.transpose() * Eigen::Vector3d(0, 0, kGravity);
  s.velocity = {10.0, 0.0, 0.0};
  const SideSlipSignals d = side_slip_decomposition(s, 3.0, 6.0);
  EXPECT_NEAR(d.direct_lateral_acceleration, 0.0, 1e-12);
  EXPECT_NEAR(d.side_slip_rate, 0.0, 1e-12);
}

TEST(SideSlipDecomposition, FadesSmoothlyAndNeverDividesByZeroAtStandstill) {
  VehicleSample s;
  s.specific_force = {0.0, 2.0, kGravity};
  const SideSlipSignals d = side_slip_decomposition(s, 3.0, 6.0);
  EXPECT_EQ(d.weight, 0.0);
  EXPECT_TRUE(std::isfinite(d.side_slip_rate));
  double last = 0.0;
  for (double v = 0.0; v < 8.0; v += 0.01) {
    s.velocity = {v, 0.0, 0.0};
    const double w = side_slip_decomposition(s, 3.0, 6.0).weight;
    EXPECT_GE(w, last);
    EXPECT_LE(w - last, 0.01);  // smooth: no jump
    last = w;
  }
  EXPECT_EQ(last, 1.0);
}

TEST(Preprocessing, Table1Presets) {
  // The paper's Table 1.
  const PreprocessingParameters b = PreprocessingParameters::baseline();
  EXPECT_EQ(b.mode, PreprocessingMode::kBaseline);
  EXPECT_EQ(b.lateral.gain, 0.5);
  EXPECT_EQ(b.lateral.high_pass_hz, 0.5);
  EXPECT_EQ(b.yaw_rate.gain, 1.0);
  EXPECT_EQ(b.yaw_rate.high_pass_hz, 0.5);
  const PreprocessingParameters s = PreprocessingParameters::side_slip();
  EXPECT_EQ(s.mode, PreprocessingMode::kSideSlip);
  EXPECT_EQ(s.k_direct_lateral, 0.5);
  EXPECT_EQ(s.centrifugal.gain, 0.5);
  EXPECT_EQ(s.centrifugal.high_pass_hz, 0.5);
  EXPECT_EQ(s.course_rate.gain, 1.0);
  EXPECT_EQ(s.course_rate.high_pass_hz, 0.5);
  EXPECT_EQ(s.k_side_slip_rate, 1.0);
  EXPECT_EQ(preprocessing_mode_from_string("side-slip"), PreprocessingMode::kSideSlip);
  EXPECT_THROW((void)preprocessing_mode_from_string("sideslip"), std::invalid_argument);
}

TEST(Preprocessing, UnitGainsWithoutFiltersReproduceTheVehicleExactly) {
  // Eq. 14 with all gains 1 and no high-pass: a_y^p = v_x r + v_y' = a_y (eq. 12) and
  // psi'^p = nu' - beta' = r (eq. 13).
  PreprocessingParameters p = PreprocessingParameters::side_slip();
  p.centrifugal = {1.0, 0.0, 0.0};
  p.course_rate = {1.0, 0.0, 0.0};
  p.k_direct_lateral = 1.0;
  p.k_side_slip_rate = 1.0;
  Preprocessor pre(p, kDt);
  for (int k = 0; k < 500; ++k) {
    const VehicleSample s = AnalyticMotion::sample(k * kDt);
    const CueingReference ref = pre.step(s);
    EXPECT_NEAR(ref.specific_force.y(), s.specific_force.y(), 1e-9);
    EXPECT_NEAR(ref.angular_velocity.z(), s.angular_velocity.z(), 1e-9);
  }
}

TEST(Preprocessing, BaselineHighPassesTheLateralAcceleration) {
  // k_ay HP(s) a_y with HP = s/(s + 2 pi 0.5): a step decays as k e^{-pi t}.
  Preprocessor pre(PreprocessingParameters::baseline(), kDt);
  VehicleSample s;
  s.velocity = {20.0, 0.0, 0.0};
  s.specific_force = {0.0, 4.0, kGravity};
  for (int k = 0; k < 300; ++k) {
    const CueingReference ref = pre.step(s);
    EXPECT_NEAR(ref.specific_force.y(), 0.5 * 4.0 * std::exp(-std::numbers::pi * k * kDt), 1e-9);
  }
}

TEST(Preprocessing, SideSlipPassesADirectLateralTransientButWashesASustainedOneOut) {
  // A pure v_y' (no yaw) of 1 m/s^2: at its onset k_vy v_y' passes unfiltered (eq. 14), but a
  // car's v_y is bounded, so a v_y' held for tens of seconds is no side slip and decays.
  Preprocessor pre(PreprocessingParameters::side_slip(), kDt);
  VehicleSample s;
  s.velocity = {20.0, 0.0, 0.0};
  s.specific_force = {0.0, 1.0, kGravity};
  CueingReference ref = pre.step(s);
  EXPECT_NEAR(ref.specific_force.y(), 0.5 * 1.0, 1e-12);
  for (int k = 1; k < 3000; ++k) ref = pre.step(s);
  EXPECT_LT(std::abs(ref.specific_force.y()), 0.01);
  EXPECT_LT(std::abs(ref.angular_velocity.z()), 0.005);
}

TEST(Preprocessing, ImpliedSideSlipAngleIsTheWashedIntegralOfTheSideSlipRate) {
  // A constant beta' = u integrated with the washout's leak: tau u (1 - e^(-t/tau)) at the
  // sample times (zero-order hold, exact), whatever the fade does to what is cued.
  const PreprocessingParameters p = PreprocessingParameters::side_slip();
  Preprocessor pre(p, kDt);
  VehicleSample s;
  s.velocity = {20.0, 0.0, 0.0};
  s.specific_force = {0.0, 1.2, kGravity};  // v_y' = 1.2, beta' = v_y' / v_x = 0.06 rad/s
  const double u = 1.2 / 20.0;
  const double tau = p.side_slip_washout_time;
  for (int k = 1; k <= 2000; ++k) {
    (void)pre.step(s);
    EXPECT_NEAR(pre.plausible_side_slip().implied_side_slip_angle,
                tau * u * (1.0 - std::exp(-k * kDt / tau)), 1e-9);
  }
}

TEST(Preprocessing, ImplausibleSideSlipFadesToTheClassicalPath) {
  // A steady left turn sent with the yaw rate's sign flipped: v_y' = a_y - v_x r = 12 m/s^2 for
  // good. Once the implied side-slip angle passes side_slip_fade_angle_high the side-slip terms
  // are off and the reference is exactly the baseline's (Table 1 uses the same gains and
  // high-passes for both paths).
  PreprocessingParameters p = PreprocessingParameters::side_slip();
  Preprocessor slip(p, kDt);
  Preprocessor base(PreprocessingParameters::baseline(), kDt);
  VehicleSample s;
  s.velocity = {20.0, 0.0, 0.0};
  s.specific_force = {0.0, 6.0, kGravity};
  s.angular_velocity = {0.0, 0.0, -0.3};
  bool faded = false;
  for (int k = 0; k < 2000; ++k) {
    const CueingReference rs = slip.step(s);
    const CueingReference rb = base.step(s);
    const PlausibleSideSlip& q = slip.plausible_side_slip();
    if (std::abs(q.implied_side_slip_angle) < p.side_slip_fade_angle_low) {
      EXPECT_EQ(q.weight, 1.0);
    }
    if (std::abs(q.implied_side_slip_angle) > p.side_slip_fade_angle_high) {
      faded = true;
      EXPECT_EQ(q.weight, 0.0);
      EXPECT_EQ(q.direct_lateral_acceleration, 0.0);
      EXPECT_EQ(q.side_slip_rate, 0.0);
    }
    // Bounded at every tick.
    EXPECT_LE(std::abs(q.direct_lateral_acceleration), p.max_direct_lateral_acceleration);
    EXPECT_LE(std::abs(q.side_slip_rate), p.max_side_slip_rate);
    if (k > 1000) {  // long after the fade: the classical path, within its filters' memory
      EXPECT_NEAR(rs.specific_force.y(), rb.specific_force.y(), 1e-6);
      EXPECT_NEAR(rs.angular_velocity.z(), rb.angular_velocity.z(), 1e-6);
    }
  }
  EXPECT_TRUE(faded);
}

TEST(Preprocessing, SideSlipTermsStayBoundedForAnyInput) {
  const PreprocessingParameters p = PreprocessingParameters::side_slip();
  Preprocessor pre(p, kDt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    VehicleSample s;
    s.specific_force = {10.0 * n(rng), 30.0 * n(rng), kGravity + 5.0 * n(rng)};
    s.angular_velocity = {0.3 * n(rng), 0.3 * n(rng), 2.0 * n(rng)};
    s.velocity = {30.0 * n(rng), 10.0 * n(rng), 0.0};
    const CueingReference ref = pre.step(s);
    const PlausibleSideSlip& q = pre.plausible_side_slip();
    ASSERT_LE(std::abs(q.direct_lateral_acceleration), p.max_direct_lateral_acceleration);
    ASSERT_LE(std::abs(q.side_slip_rate), p.max_side_slip_rate);
    ASSERT_TRUE(std::isfinite(ref.specific_force.y()) && std::isfinite(ref.angular_velocity.z()));
  }
}

TEST(Preprocessing, OversteerTransientGivesAYawCueIntoTheTurn) {
  // A left turn (r > 0) whose rear steps out for 0.5 s: v_y goes negative (the velocity points
  // right of the heading, beta' < 0) while the car yaws faster into the turn. Eq. 14's -k_beta
  // beta' adds yaw rate into the turn (positive) and k_vy v_y' a lateral cue to the right
  // (negative), against the baseline path fed with the same drive.
  Preprocessor slip(PreprocessingParameters::side_slip(), kDt);
  Preprocessor base(PreprocessingParameters::baseline(), kDt);
  const double vx = 20.0, r0 = 0.25;
  double max_yaw_gain = 0.0, min_lateral_gain = 0.0, max_beta_rate = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * kDt;
    // v_y = -1.5 sin^2(pi (t - 10) / 1) on [10, 10.5] then held: beta about -0.075 rad.
    const double phase = std::clamp((t - 10.0) / 1.0, 0.0, 0.5);
    const double vy = -1.5 * std::pow(std::sin(std::numbers::pi * phase), 2);
    const double vy_dot = t > 10.0 && t < 10.5
                              ? -1.5 * std::numbers::pi * std::sin(2 * std::numbers::pi * phase)
                              : 0.0;
    const double r = r0 + (t > 10.0 && t < 10.5 ? -vy_dot / vx : 0.0);  // the nose swings in
    VehicleSample s;
    s.velocity = {vx, vy, 0.0};
    s.angular_velocity = {0.0, 0.0, r};
    s.specific_force = {-vy * r, vy_dot + vx * r, kGravity};  // v_x' = 0
    const CueingReference rs = slip.step(s);
    const CueingReference rb = base.step(s);
    if (t > 10.0 && t < 10.5) {
      max_yaw_gain = std::max(max_yaw_gain, rs.angular_velocity.z() - rb.angular_velocity.z());
      min_lateral_gain = std::min(min_lateral_gain, rs.specific_force.y() - rb.specific_force.y());
      max_beta_rate = std::max(max_beta_rate, std::abs(slip.side_slip().side_slip_rate));
    }
  }
  EXPECT_GT(max_yaw_gain, 0.3 * max_beta_rate);
  EXPECT_LT(min_lateral_gain, -0.5);
  // A real oversteer is plausible: nothing faded.
  EXPECT_EQ(slip.plausible_side_slip().weight, 1.0);
}

TEST(Preprocessing, RefusesPlausibilitySettingsOutsideTheirRangesNamingTheKey) {
  const auto message = [](PreprocessingParameters p) {
    try {
      Preprocessor pre(p, kDt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PreprocessingParameters p = PreprocessingParameters::side_slip();
  p.side_slip_washout_time = 0.0;
  EXPECT_NE(message(p).find("side_slip_washout_time"), std::string::npos);
  p = PreprocessingParameters::side_slip();
  p.max_direct_lateral_acceleration = -1.0;
  EXPECT_NE(message(p).find("max_direct_lateral_acceleration"), std::string::npos);
  p = PreprocessingParameters::side_slip();
  p.max_side_slip_rate = NAN;
  EXPECT_NE(message(p).find("max_side_slip_rate"), std::string::npos);
  p = PreprocessingParameters::side_slip();
  p.side_slip_fade_angle_high = p.side_slip_fade_angle_low;
  EXPECT_NE(message(p).find("side_slip_fade_angle"), std::string::npos);
  EXPECT_EQ(message(PreprocessingParameters::side_slip()), "");
}

TEST(Preprocessing, PausedAndRestGiveZeroReference) {
  Preprocessor pre(PreprocessingParameters::side_slip(), kDt);
  VehicleSample rest;
  CueingReference ref = pre.step(rest);
  EXPECT_NEAR(ref.specific_force.norm(), 0.0, 1e-12);  // the 1 g is removed from z
  VehicleSample paused = AnalyticMotion::sample(1.0);
  paused.paused = true;
  ref = pre.step(paused);
  EXPECT_TRUE(ref.paused);
  EXPECT_NEAR(ref.specific_force.norm(), 0.0, 1e-12);
}

TEST(InputValidation, ReplacesNonFiniteClampsAndSlewLimitsSpikes) {
  InputValidator v(InputLimits{}, kDt);
  VehicleSample s;
  s.specific_force = {1.0, 2.0, kGravity};
  (void)v.step(s);
  VehicleSample bad = s;
  bad.specific_force.y() = NAN;
  bad.angular_velocity.z() = INFINITY;
  VehicleSample out = v.step(bad);
  EXPECT_EQ(out.specific_force.y(), 2.0);
  EXPECT_EQ(out.angular_velocity.z(), 0.0);
  EXPECT_EQ(v.counters().non_finite_values, 2u);
  VehicleSample spike = s;
  spike.specific_force.y() = 60.0;  // a kerb strike
  out = v.step(spike);
  EXPECT_LE(out.specific_force.y(), 2.0 + 2000.0 * kDt + 1e-12);
  EXPECT_GE(v.counters().clamped_values, 1u);
  EXPECT_GE(v.counters().slew_limited_values, 1u);
  // A fast but real transient (ABS pulsing at 12 Hz, +-5 m/s^2) passes unchanged.
  InputValidator v2(InputLimits{}, kDt);
  for (int k = 0; k < 200; ++k) {
    VehicleSample abs = s;
    abs.specific_force.x() = -8.0 + 5.0 * std::sin(2 * std::numbers::pi * 12.0 * k * kDt);
    EXPECT_DOUBLE_EQ(v2.step(abs).specific_force.x(), abs.specific_force.x());
  }
}

// The perceived unscaled vehicle mode: the reference is the vehicle's own motion (physical truth
// of a steady turn: f_y = v^2 / R, r = v / R, f_z = g), no gain, no filter.
TEST(Preprocessing, VehicleModeReferenceIsTheUnscaledVehicleOnASteadyTurn) {
  constexpr double kSpeed = 20.0, kRadius = 50.0;         // m/s, m: 8 m/s^2, 0.4 rad/s
  constexpr double kForceNoise = 0.2, kRateNoise = 0.01;  // sensor noise, m/s^2 and rad/s
  std::mt19937 rng(11);
  std::normal_distribution<double> force_noise(0.0, kForceNoise), rate_noise(0.0, kRateNoise);
  Preprocessor vehicle(PreprocessingParameters::vehicle(), kDt);
  Preprocessor paper(PreprocessingParameters::side_slip(), kDt);      // Table 1, eq. 14
  const Eigen::Vector3d f_true(0.0, kSpeed * kSpeed / kRadius, 0.0);  // 1 g removed from z
  const Eigen::Vector3d w_true(0.0, 0.0, kSpeed / kRadius);
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
  double f_square_error = 0.0, paper_fy = 0.0;
  int n = 0;
  for (int k = 0; k < 1000; ++k) {  // 10 s in the turn
    VehicleSample s;
    s.t = k * kDt;
    s.velocity = {kSpeed, 0.0, 0.0};
    s.specific_force =
        f_true + Eigen::Vector3d(force_noise(rng), force_noise(rng), kGravity + force_noise(rng));
    s.angular_velocity =
        w_true + Eigen::Vector3d(rate_noise(rng), rate_noise(rng), rate_noise(rng));
    const CueingReference ref = vehicle.step(s);
    const CueingReference table1 = paper.step(s);
    if (s.t < 5.0) continue;  // the last 5 s: the Table 1 high-pass has long decayed
    f_mean += ref.specific_force;
    w_mean += ref.angular_velocity;
    f_square_error += (ref.specific_force - f_true).squaredNorm();
    paper_fy += table1.specific_force.y();
    ++n;
  }
  f_mean /= n;
  w_mean /= n;
  // Means within 4 standard errors of the noise; the error is the noise, no more.
  const double f_se = 4.0 * kForceNoise / std::sqrt(n), w_se = 4.0 * kRateNoise / std::sqrt(n);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f_mean[i], f_true[i], f_se) << "axis " << i;
    EXPECT_NEAR(w_mean[i], w_true[i], w_se) << "axis " << i;
  }
  EXPECT_LT(std::sqrt(f_square_error / (3.0 * n)), 1.1 * kForceNoise);
  // The paper's preset throws the sustained force away: its 0.5 Hz high-pass leaves nothing.
  EXPECT_LT(std::abs(paper_fy / n), 0.1);
  EXPECT_EQ(vehicle.plausible_side_slip().direct_lateral_acceleration, 0.0);
}

TEST(Preprocessing, VehicleModeIgnoresTheChannelGainsAndFilters) {
  // Sustained braking of 6 m/s^2 on a straight: reproduced whole, whatever the shaping keys say
  // (the defaults halve f_x and low-pass it; Table 1's roll and pitch rates are halved too).
  PreprocessingParameters p = PreprocessingParameters::vehicle();
  p.longitudinal = {0.25, 0.5, 2.0};
  p.roll_rate = {0.5, 0.5, 0.0};
  Preprocessor pre(p, kDt);
  VehicleSample s;
  s.velocity = {30.0, 0.0, 0.0};
  s.specific_force = {-6.0, 0.0, kGravity};
  s.angular_velocity = {0.05, -0.02, 0.0};
  CueingReference ref;
  for (int k = 0; k < 300; ++k) ref = pre.step(s);
  EXPECT_DOUBLE_EQ(ref.specific_force.x(), -6.0);
  EXPECT_DOUBLE_EQ(ref.specific_force.z(), 0.0);
  EXPECT_DOUBLE_EQ(ref.angular_velocity.x(), 0.05);
  EXPECT_DOUBLE_EQ(ref.angular_velocity.y(), -0.02);
  // Its prediction is the vehicle's motion held (the MPC decides what it can follow).
  std::array<CueingReference, 20> future{};
  pre.predict(future, 0.3);
  for (const CueingReference& f : future) {
    EXPECT_DOUBLE_EQ(f.specific_force.x(), -6.0);
    EXPECT_DOUBLE_EQ(f.angular_velocity.x(), 0.05);
  }
}

TEST(Preprocessing, VehicleModeIsNamedVehicle) {
  EXPECT_EQ(PreprocessingParameters::vehicle().mode, PreprocessingMode::kVehicle);
  EXPECT_EQ(preprocessing_mode_from_string("vehicle"), PreprocessingMode::kVehicle);
  EXPECT_EQ(to_string(PreprocessingMode::kVehicle), "vehicle");
  EXPECT_EQ(to_string(PreprocessingMode::kBaseline), "baseline");
  EXPECT_EQ(to_string(PreprocessingMode::kSideSlip), "side-slip");
  EXPECT_THROW((void)preprocessing_mode_from_string("unscaled"), std::invalid_argument);
}
}  // namespace
}  // namespace mpcue
