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
  for (auto& t : tilt_) t = TiltTracker{};
}

void ClassicalWashout::TiltTracker::step(double target, const WashoutParameters::Tilt& limits,
                                         double dt) noexcept {
  // Rate demand that reaches the target without overshoot under the acceleration limit:
  // v = sign(e) * min(max_rate, sqrt(2 a_max |e|)), approached with |a| <= a_max.
  const double error = std::clamp(target, -limits.max_angle, limits.max_angle) - angle;
  const double braking = std::sqrt(2.0 * limits.max_acceleration * std::abs(error));
  const double wanted_rate =
      std::copysign(std::min({limits.max_rate, braking, std::abs(error) / dt}), error);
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
  const double fx_low = tilt_low_pass_[0].step(p.tilt.longitudinal_gain * ref.specific_force.x());
  const double fy_low = tilt_low_pass_[1].step(p.tilt.lateral_gain * ref.specific_force.y());
  const double pitch_target = -std::asin(std::clamp(fx_low / kGravity, -0.99, 0.99));
  tilt_[0].step(pitch_target, p.tilt, sample_time_);
  const double roll_target =
      std::asin(std::clamp(fy_low / (kGravity * std::cos(tilt_[0].angle)), -0.99, 0.99));
  tilt_[1].step(roll_target, p.tilt, sample_time_);

  for (int i = 0; i < 3; ++i) {
    const double omega = std::isfinite(ref.angular_velocity[i]) ? ref.angular_velocity[i] : 0.0;
    const auto& y = rotation_[i].step_outputs(omega);
    cmd.axes[static_cast<std::size_t>(3 + i)] = AxisState{y(0), y(1), y(2)};
  }
  AxisState& roll = cmd[Axis::kRoll];
  AxisState& pitch = cmd[Axis::kPitch];
  roll.position += tilt_[1].angle;
  roll.velocity += tilt_[1].rate;
  roll.acceleration += tilt_[1].acceleration;
  pitch.position += tilt_[0].angle;
  pitch.velocity += tilt_[0].rate;
  pitch.acceleration += tilt_[0].acceleration;
  return cmd;
}

}  // namespace mpcue
