#include "mpcue/cueing/preprocessing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mpcue/signals/attitude.hpp"

namespace mpcue {

std::string_view to_string(PreprocessingMode mode) noexcept {
  switch (mode) {
    case PreprocessingMode::kBaseline:
      return "baseline";
    case PreprocessingMode::kSideSlip:
      return "side-slip";
    case PreprocessingMode::kVehicle:
      return "vehicle";
  }
  return "side-slip";
}

PreprocessingMode preprocessing_mode_from_string(std::string_view name) {
  if (name == "baseline") return PreprocessingMode::kBaseline;
  if (name == "side-slip") return PreprocessingMode::kSideSlip;
  if (name == "vehicle") return PreprocessingMode::kVehicle;
  throw std::invalid_argument("unknown pre-processing '" + std::string(name) +
                              "' (known: baseline, side-slip, vehicle)");
}

PreprocessingParameters PreprocessingParameters::baseline() {
  PreprocessingParameters p;
  p.mode = PreprocessingMode::kBaseline;
  return p;
}

PreprocessingParameters PreprocessingParameters::side_slip() {
  PreprocessingParameters p;
  p.mode = PreprocessingMode::kSideSlip;
  return p;
}

PreprocessingParameters PreprocessingParameters::vehicle() {
  PreprocessingParameters p;
  p.mode = PreprocessingMode::kVehicle;
  return p;
}

SideSlipSignals side_slip_decomposition(const VehicleSample& s, double fade_speed_low,
                                        double fade_speed_high) noexcept {
  // Kinematic acceleration in body axes: a = f + g_body, g_body = R^T (0, 0, -g).
  Eigen::Vector3d a = s.specific_force;
  if (s.has_attitude) {
    a -= gravity_reaction_in_body(s.attitude.x(), s.attitude.y());
  } else {
    a.z() -= kGravity;  // flat ground
  }
  const double vx = s.velocity.x();
  const double vy = s.velocity.y();
  const double r = s.angular_velocity.z();

  SideSlipSignals out;
  out.centrifugal_acceleration = vx * r;
  out.direct_lateral_acceleration = a.y() - vx * r;  // eq. 12
  const double vx_dot = a.x() + vy * r;
  const double speed2 = vx * vx + vy * vy;
  const double speed = std::sqrt(speed2);

  // Smoothstep fade: beta is undefined at standstill, so the decomposition hands over to the
  // classical path below the band, never dividing by a vanishing speed.
  const double span = std::max(fade_speed_high - fade_speed_low, 1e-9);
  const double x = std::clamp((speed - fade_speed_low) / span, 0.0, 1.0);
  out.weight = x * x * (3.0 - 2.0 * x);
  if (speed > 1e-3) {
    out.side_slip_angle = std::atan2(vy, vx);
    out.side_slip_rate = (vx * out.direct_lateral_acceleration - vy * vx_dot) / speed2;
  }
  out.course_rate = r + out.side_slip_rate;  // eq. 13
  return out;
}

ShapedChannel::ShapedChannel(const ChannelShaping& shaping, double sample_time)
    : gain_(shaping.gain),
      has_high_pass_(shaping.high_pass_hz > 0.0),
      has_low_pass_(shaping.low_pass_hz > 0.0) {
  if (!std::isfinite(shaping.gain)) throw std::invalid_argument("channel gain must be finite");
  if (shaping.high_pass_hz < 0.0 || shaping.low_pass_hz < 0.0)
    throw std::invalid_argument("filter cut-offs must be >= 0 Hz (0 = off)");
  if (has_low_pass_ && shaping.low_pass_hz >= 0.5 / sample_time)
    throw std::invalid_argument("low-pass cut-off must be below the Nyquist frequency");
  if (has_high_pass_)
    high_pass_ = LinearFilter(high_pass(1, hz_to_rad_s(shaping.high_pass_hz)), sample_time);
  if (has_low_pass_)
    low_pass_ = LinearFilter(low_pass(1, hz_to_rad_s(shaping.low_pass_hz)), sample_time);
}

double ShapedChannel::step(double u) noexcept {
  double y = gain_ * u;
  if (has_high_pass_) y = high_pass_.step(y);
  if (has_low_pass_) y = low_pass_.step(y);
  return y;
}

void ShapedChannel::reset() noexcept {
  high_pass_.reset();
  low_pass_.reset();
}

Preprocessor::Preprocessor(const PreprocessingParameters& p, double sample_time)
    : parameters_(p),
      sample_time_(sample_time),
      channels_{
          ShapedChannel(p.longitudinal, sample_time), ShapedChannel(p.lateral, sample_time),
          ShapedChannel(p.vertical, sample_time),     ShapedChannel(p.roll_rate, sample_time),
          ShapedChannel(p.pitch_rate, sample_time),   ShapedChannel(p.yaw_rate, sample_time),
          ShapedChannel(p.centrifugal, sample_time),  ShapedChannel(p.course_rate, sample_time)},
      initial_channels_(channels_) {
  if (!(p.fade_speed_low >= 0.0 && p.fade_speed_high > p.fade_speed_low))
    throw std::invalid_argument(
        "preprocessing.fade_speed_low and fade_speed_high must satisfy 0 <= low < high m/s");
  // Valid ranges of the plausibility settings (docs/preprocessing.md). A washout much shorter
  // than a side-slip transient would cue nothing; much longer, a lasting mismatch for seconds.
  using P = PreprocessingParameters;
  if (!(p.side_slip_washout_time >= P::kSideSlipWashoutTimeMin &&
        p.side_slip_washout_time <= P::kSideSlipWashoutTimeMax))
    throw std::invalid_argument("preprocessing.side_slip_washout_time must be in [0.05, 10] s");
  if (!(p.max_direct_lateral_acceleration > 0.0 &&
        p.max_direct_lateral_acceleration <= P::kMaxDirectLateralAccelerationLimit))
    throw std::invalid_argument(
        "preprocessing.max_direct_lateral_acceleration must be in (0, 50] m/s^2");
  if (!(p.max_side_slip_rate > 0.0 && p.max_side_slip_rate <= P::kMaxSideSlipRateLimit))
    throw std::invalid_argument("preprocessing.max_side_slip_rate must be in (0, 10] rad/s");
  if (!(p.side_slip_fade_angle_low > 0.0 &&
        p.side_slip_fade_angle_high > p.side_slip_fade_angle_low &&
        p.side_slip_fade_angle_high <= P::kSideSlipFadeAngleLimit))
    throw std::invalid_argument(
        "preprocessing.side_slip_fade_angle_low and side_slip_fade_angle_high must satisfy "
        "0 < low < high <= 1.5 rad");
  washout_decay_ = std::exp(-sample_time / p.side_slip_washout_time);
}

void Preprocessor::reset() noexcept {
  channels_ = initial_channels_;
  side_slip_ = {};
  plausible_ = {};
  implied_lateral_velocity_ = 0.0;
  implied_side_slip_angle_ = 0.0;
  last_inputs_ = {};
}

void Preprocessor::update_plausible_side_slip() noexcept {
  const PreprocessingParameters& p = parameters_;
  const double w = side_slip_.weight;  // low-speed fade first: beta' is meaningless at standstill
  const double vy_dot = w * side_slip_.direct_lateral_acceleration;
  const double beta_dot = w * side_slip_.side_slip_rate;
  // First-order washout tau s / (tau s + 1), exact (ZOH): the output is the derivative of the
  // leaky integral (the implied v_y, beta), so a sustained v_y' decays with tau while a
  // transient passes; the leaky integral of beta' is the side-slip angle the signals imply.
  const double tau = p.side_slip_washout_time;
  const double washed_vy_dot = vy_dot - implied_lateral_velocity_ / tau;
  const double washed_beta_dot = beta_dot - implied_side_slip_angle_ / tau;
  const double gain = tau * (1.0 - washout_decay_);
  implied_lateral_velocity_ = washout_decay_ * implied_lateral_velocity_ + gain * vy_dot;
  implied_side_slip_angle_ = washout_decay_ * implied_side_slip_angle_ + gain * beta_dot;
  // A car's |beta| stays small except in a spin: beyond the band the "side slip" is a mismatch
  // of the inputs (or a spin no platform can show), and the classical path takes over.
  const double span = p.side_slip_fade_angle_high - p.side_slip_fade_angle_low;
  const double x = std::clamp(
      (std::abs(implied_side_slip_angle_) - p.side_slip_fade_angle_low) / span, 0.0, 1.0);
  plausible_.weight = 1.0 - x * x * (3.0 - 2.0 * x);
  plausible_.implied_side_slip_angle = implied_side_slip_angle_;
  plausible_.direct_lateral_acceleration =
      plausible_.weight * std::clamp(washed_vy_dot, -p.max_direct_lateral_acceleration,
                                     p.max_direct_lateral_acceleration);
  plausible_.side_slip_rate =
      plausible_.weight * std::clamp(washed_beta_dot, -p.max_side_slip_rate, p.max_side_slip_rate);
}

Preprocessor::ChannelInputs Preprocessor::channel_inputs(const VehicleSample& in) const noexcept {
  ChannelInputs c;
  c.longitudinal = in.specific_force.x();
  c.vertical = in.specific_force.z() - kGravity;
  c.roll_rate = in.angular_velocity.x();
  c.pitch_rate = in.angular_velocity.y();
  const double a_y = in.specific_force.y();
  const double r = in.angular_velocity.z();
  if (parameters_.mode != PreprocessingMode::kSideSlip) {
    c.lateral = a_y;
    c.yaw = r;
  } else {
    // Eq. 14 with the plausible side-slip parts v_y'* and beta'*: what is not plausible side slip
    // (low speed, a lasting mismatch, an implied |beta| no car reaches) stays in the centrifugal
    // and course-rate channels, so at v_y'* = beta'* = 0 they carry the whole a_y and r (the
    // classical path).
    const double vy_dot = plausible_.direct_lateral_acceleration;
    const double beta_dot = plausible_.side_slip_rate;
    c.lateral = a_y - vy_dot;  // eq. 12: v_x r plus what is not cued as v_y'
    c.yaw = r + beta_dot;      // eq. 13: nu' = r + beta'
    c.direct_lateral = parameters_.k_direct_lateral * vy_dot;
    c.side_slip_rate = parameters_.k_side_slip_rate * beta_dot;
  }
  return c;
}

CueingReference Preprocessor::apply(Channels& ch, const ChannelInputs& c,
                                    double transient_scale) const noexcept {
  CueingReference ref;
  if (parameters_.mode == PreprocessingMode::kVehicle) {
    // The unscaled vehicle: what the driver would feel in the car is what is asked for.
    ref.specific_force = {c.longitudinal, c.lateral, c.vertical};
    ref.angular_velocity = {c.roll_rate, c.pitch_rate, c.yaw};
    return ref;
  }
  ref.specific_force.x() = ch.longitudinal.step(c.longitudinal);
  ref.specific_force.z() = ch.vertical.step(c.vertical);
  ref.angular_velocity.x() = ch.roll_rate.step(c.roll_rate);
  ref.angular_velocity.y() = ch.pitch_rate.step(c.pitch_rate);
  if (parameters_.mode == PreprocessingMode::kBaseline) {
    ref.specific_force.y() = ch.lateral.step(c.lateral);
    ref.angular_velocity.z() = ch.yaw_rate.step(c.yaw);
  } else {
    ref.specific_force.y() = ch.centrifugal.step(c.lateral) + transient_scale * c.direct_lateral;
    ref.angular_velocity.z() = ch.course_rate.step(c.yaw) - transient_scale * c.side_slip_rate;
  }
  return ref;
}

CueingReference Preprocessor::step(const VehicleSample& s) noexcept {
  // A paused simulator asks for no motion: the filters see zero and wash out.
  const VehicleSample zero{};
  const VehicleSample& in = s.paused ? zero : s;
  side_slip_ = side_slip_decomposition(in, parameters_.fade_speed_low, parameters_.fade_speed_high);
  if (parameters_.mode == PreprocessingMode::kSideSlip) update_plausible_side_slip();
  last_inputs_ = channel_inputs(in);
  CueingReference ref = apply(channels_, last_inputs_, 1.0);
  ref.t = s.t;
  ref.paused = s.paused;
  return ref;
}

void Preprocessor::predict(std::span<CueingReference> future,
                           double transient_time) const noexcept {
  // The vehicle's state persists (the centrifugal part and the course rate are held, so their
  // high-passed references decay as the filters dictate), while the side-slip transients (v_y',
  // beta') decay with `transient_time`: the prediction of the reference from the vehicle's own
  // state. Filter copies: fixed-capacity storage, no allocation.
  Channels ch = channels_;
  const double decay = transient_time > 0.0 ? std::exp(-sample_time_ / transient_time) : 0.0;
  double scale = 1.0;
  for (CueingReference& r : future) {
    scale *= decay;
    r = apply(ch, last_inputs_, scale);
  }
}

}  // namespace mpcue
