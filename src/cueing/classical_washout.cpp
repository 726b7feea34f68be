#include "mpcue/cueing/classical_washout.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mpcue/signals/filters.hpp"
#include "mpcue/types.hpp"

namespace mpcue {
namespace {

// A SISO transfer function with outputs y, y', ..., y^(m): C A^k and feed-through C A^(k-1) B.
// Exact as long as m does not exceed the relative degree (the k-th derivative then has no input
// derivative in it).
// C A^(k-1) B.
double markov_parameter(const ContinuousStateSpace& ss, const Eigen::MatrixXd& C, int k) {
  Eigen::MatrixXd v = ss.B;  // A^(k-1) B
  for (int i = 0; i < k - 1; ++i) v = ss.A * v;
  return (C * v)(0, 0);
}

ContinuousStateSpace with_derivatives(const TransferFunction& tf, int m) {
  ContinuousStateSpace ss = ContinuousStateSpace::from_transfer_function(tf);
  const Eigen::MatrixXd C = ss.C;
  ss.C = Eigen::MatrixXd::Zero(m + 1, ss.states());
  ss.D = Eigen::MatrixXd::Zero(m + 1, 1);
  Eigen::MatrixXd Ck = C;  // C A^k
  for (int k = 0; k <= m; ++k) {
    ss.C.row(k) = Ck;
    if (k >= 1) ss.D(k, 0) = (markov_parameter(ss, C, k));
    Ck = Ck * ss.A;
  }
  return ss;
}

void check_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("washout: ") + what + " must be positive");
}

}  // namespace

TransferFunction ClassicalWashout::translation_to_position(
    const WashoutParameters::Translation& t) {
  // gain * HP3(s) / s^2 = gain * s / ((s^2 + 2 zeta w s + w^2)(s + w_b))
  return TransferFunction{{t.gain, 0.0}, {1.0, 2.0 * t.zeta * t.omega_n, t.omega_n * t.omega_n}} *
         TransferFunction{{1.0}, {1.0, t.omega_b}};
}

TransferFunction ClassicalWashout::rotation_to_angle(const WashoutParameters::Rotation& r) {
  // gain * HP2(s) / s / (tau s + 1) = gain * s / ((s^2 + 2 zeta w s + w^2)(tau s + 1))
  return TransferFunction{{r.gain, 0.0}, {1.0, 2.0 * r.zeta * r.omega_n, r.omega_n * r.omega_n}} *
         TransferFunction{{1.0}, {r.smoothing_time, 1.0}};
}

ClassicalWashout::ClassicalWashout(const WashoutParameters& p, double sample_time)
    : parameters_(p), sample_time_(sample_time) {
  check_positive(sample_time, "sample time");
  const WashoutParameters::Translation* translations[3] = {&p.surge, &p.sway, &p.heave};
  for (int i = 0; i < 3; ++i) {
    check_positive(translations[i]->omega_n, "translational omega_n");
    check_positive(translations[i]->zeta, "translational zeta");
    check_positive(translations[i]->omega_b, "translational omega_b");
    translation_[i] =
        DiscreteLti(with_derivatives(translation_to_position(*translations[i]), 2), sample_time);
  }
  const WashoutParameters::Rotation* rotations[3] = {&p.roll, &p.pitch, &p.yaw};
  for (int i = 0; i < 3; ++i) {
    check_positive(rotations[i]->omega_n, "rotational omega_n");
    check_positive(rotations[i]->zeta, "rotational zeta");
    if (!(rotations[i]->smoothing_time > 0.0))
      throw std::invalid_argument("washout: rotational smoothing_time must be positive");
    // Relative degree 2: angle, rate and angular acceleration are all exact outputs.
    rotation_[i] = DiscreteLti(with_derivatives(rotation_to_angle(*rotations[i]), 2), sample_time);
  }
  check_positive(p.tilt.omega_n, "tilt omega_n");
  check_positive(p.tilt.zeta, "tilt zeta");
  check_positive(p.tilt.max_angle, "tilt max_angle");
  check_positive(p.tilt.max_rate, "tilt max_rate");
  check_positive(p.tilt.max_acceleration, "tilt max_acceleration");
  if (p.tilt.max_angle >= 1.5)
    throw std::invalid_argument("washout: tilt max_angle must be below 1.5 rad");
  for (auto& lp : tilt_low_pass_)
    lp = DiscreteLti(
        ContinuousStateSpace::from_transfer_function(low_pass(2, p.tilt.omega_n, p.tilt.zeta)),
        sample_time);
  reset();
}

void ClassicalWashout::reset() noexcept {
  for (auto& t : translation_) t.reset();
  for (auto& r : rotation_) r.reset();
  for (auto& lp : tilt_low_pass_) lp.reset();
  for (auto& t : tilt_) t = LimitedTracker{};
  for (auto& t : rate_limited_) t = LimitedTracker{};
}

void ClassicalWashout::LimitedTracker::step(double target, double target_rate, double max_angle,
                                            const WashoutParameters::Tilt& limits,
                                            double dt) noexcept {
  // Rate demand: the smaller (towards the target) of the rate that lands on the target within
  // this step (trapezoidal: angle + (rate + new_rate) dt / 2 = target) and the target's own rate
  // plus the braking rate sqrt(2 a_max |e|) that closes the error without overshoot; clamped to
  // max_rate. The rate then moves towards it by at most a_max dt, so it never jumps, and a rate
  // starting within max_rate stays within it (it moves between two values that are).
  if (!std::isfinite(target)) target = angle;
  if (!std::isfinite(target_rate)) target_rate = 0.0;
  const double error = std::clamp(target, -max_angle, max_angle) - angle;
  const double landing = 2.0 * error / dt - rate;
  const double braking =
      target_rate +
      std::copysign(std::sqrt(2.0 * limits.max_acceleration * std::abs(error)), error);
  const double wanted_rate =
      std::clamp(error >= 0.0 ? std::min(landing, braking) : std::max(landing, braking),
                 -limits.max_rate, limits.max_rate);
  const double new_rate = rate + std::clamp(wanted_rate - rate, -limits.max_acceleration * dt,
                                            limits.max_acceleration * dt);
  acceleration = (new_rate - rate) / dt;
  angle += 0.5 * (rate + new_rate) * dt;
  rate = new_rate;
}

PlatformCommand ClassicalWashout::step(const CueingReference& reference) noexcept {
  PlatformCommand cmd;
  const CueingReference zero{};
  const CueingReference& ref = reference.paused ? zero : reference;
  const WashoutParameters& p = parameters_;

  for (int i = 0; i < 3; ++i) {
    const auto& y = translation_[i].step_outputs(
        std::isfinite(ref.specific_force[i]) ? ref.specific_force[i] : 0.0);
    cmd.axes[static_cast<std::size_t>(i)] = AxisState{y(0), y(1), y(2)};
  }

  // Tilt coordination: the low-passed specific force, reproduced by the gravity component.
  const auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  const double fx_low =
      tilt_low_pass_[0].step(p.tilt.longitudinal_gain * finite_or_zero(ref.specific_force.x()));
  const double fy_low =
      tilt_low_pass_[1].step(p.tilt.lateral_gain * finite_or_zero(ref.specific_force.y()));
  const double pitch_target = -std::asin(std::clamp(fx_low / kGravity, -0.99, 0.99));
  tilt_[0].step(pitch_target, 0.0, p.tilt.max_angle, p.tilt, sample_time_);
  const double roll_target =
      std::asin(std::clamp(fy_low / (kGravity * std::cos(tilt_[0].angle)), -0.99, 0.99));
  tilt_[1].step(roll_target, 0.0, p.tilt.max_angle, p.tilt, sample_time_);

  for (int i = 0; i < 3; ++i) {
    const double omega = std::isfinite(ref.angular_velocity[i]) ? ref.angular_velocity[i] : 0.0;
    const auto& y = rotation_[i].step_outputs(omega);
    cmd.axes[static_cast<std::size_t>(3 + i)] = AxisState{y(0), y(1), y(2)};
  }
  // Roll and pitch: the tilt plus the rotational channel, held as a whole to the tilt-rate limit
  // (the rotational channel alone would add rate on top of a rate-limited tilt).
  constexpr double kNoAngleLimit = 1.5;  // rad; the platform limits are the final limiter's job
  const Axis axes[2] = {Axis::kRoll, Axis::kPitch};
  const LimitedTracker* tilts[2] = {&tilt_[1], &tilt_[0]};
  for (int i = 0; i < 2; ++i) {
    AxisState& a = cmd[axes[i]];
    LimitedTracker& out = rate_limited_[i];
    out.step(a.position + tilts[i]->angle, a.velocity + tilts[i]->rate, kNoAngleLimit, p.tilt,
             sample_time_);
    a = AxisState{out.angle, out.rate, out.acceleration};
  }
  return cmd;
}

}  // namespace mpcue
