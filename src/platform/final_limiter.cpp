#include "mpcue/platform/final_limiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mpcue/platform/limits.hpp"

namespace mpcue {

AxisTracker::AxisTracker(double natural_frequency, double sample_time) noexcept : T_(sample_time) {
  // With e_p, e_v the errors of the desired state against the state propagated with the desired
  // acceleration, a = a_d + kp e_p + kd e_v gives the error map of characteristic polynomial
  // z^2 - (2 - kd T - 3 kp T^2 / 2) z + (1 - kd T - kp T^2 / 2). Matching (z - r)^2 yields the
  // gains below; for small omega T they tend to the continuous kp = omega^2, kd = 2 omega.
  const double r = std::exp(-natural_frequency * sample_time);
  kp_ = (1.0 - r) * (1.0 - r) / (sample_time * sample_time);
  kd_ = (1.0 - r * r - 0.5 * (1.0 - r) * (1.0 - r)) / sample_time;
}

double AxisTracker::acceleration(double p, double v, const AxisState& desired) const noexcept {
  const double ad = desired.acceleration;
  const double position_error = desired.position - (p + v * T_ + 0.5 * ad * T_ * T_);
  const double velocity_error = desired.velocity - (v + ad * T_);
  return ad + kp_ * position_error + kd_ * velocity_error;
}

AxisLimiter::AxisLimiter(const AxisLimits& limits, double sample_time,
                         const LimiterConfig& config) noexcept
    : envelope_(limits, sample_time),
      tracker_(config.tracking_frequency, sample_time),
      neutral_tracker_(config.neutral_frequency, sample_time) {}

bool AxisLimiter::step(const AxisState& desired) noexcept {
  const AxisLimits& l = envelope_.limits();
  const bool pass =
      std::abs(desired.acceleration) <= l.max_acceleration &&
      envelope_.viable(desired.position, desired.velocity) &&
      envelope_.reachable(state_.position, state_.velocity, desired.position, desired.velocity);
  if (pass) {
    state_ = desired;
    return false;
  }
  // Track the projection of the desired command onto the limits: bounded errors keep the
  // tracking acceleration finite for any finite input (1e300 included).
  const AxisState target{std::clamp(desired.position, l.min_position, l.max_position),
                         std::clamp(desired.velocity, -l.max_velocity, l.max_velocity),
                         std::clamp(desired.acceleration, -l.max_acceleration, l.max_acceleration)};
  intervene(tracker_, target);
  return true;
}

void AxisLimiter::step_to_neutral() noexcept { intervene(neutral_tracker_, AxisState{}); }

void AxisLimiter::intervene(const AxisTracker& tracker, const AxisState& target) noexcept {
  const AxisLimits& l = envelope_.limits();
  const double T = envelope_.sample_time();
  const double p = state_.position;
  const double v = state_.velocity;
  const Interval allowed = envelope_.acceleration_interval(p, v);
  const double a = allowed.clamp(tracker.acceleration(p, v, target));
  // Eq. (1). The clamps only absorb rounding at the boundary; the interval already keeps the
  // exact next state inside the limits.
  state_.position = std::clamp(p + v * T + 0.5 * a * T * T, l.min_position, l.max_position);
  state_.velocity = std::clamp(v + a * T, -l.max_velocity, l.max_velocity);
  state_.acceleration = a;
}

bool AxisLimiter::reset(const AxisState& start) noexcept {
  if (std::abs(start.acceleration) <= envelope_.limits().max_acceleration &&
      envelope_.viable(start.position, start.velocity)) {
    state_ = start;
    return true;
  }
  reset();
  return false;
}

FinalLimiter::FinalLimiter(const PlatformLimits& limits, double sample_time,
                           const LimiterConfig& config)
    : limits_(limits), sample_time_(sample_time) {
  validate(limits_);
  if (!(std::isfinite(sample_time) && sample_time > 0.0 && sample_time <= 1.0)) {
    throw std::invalid_argument("final limiter: sample_time must be in (0, 1] s, got " +
                                std::to_string(sample_time));
  }
  if (!(std::isfinite(config.tracking_frequency) && config.tracking_frequency > 0.0)) {
    throw std::invalid_argument("final limiter: tracking_frequency must be finite and > 0 rad/s");
  }
  if (!(std::isfinite(config.neutral_frequency) && config.neutral_frequency > 0.0)) {
    throw std::invalid_argument("final limiter: neutral_frequency must be finite and > 0 rad/s");
  }
  for (int i = 0; i < kAxes; ++i) axes_[i] = AxisLimiter(limits_.axes[i], sample_time_, config);
}

PlatformCommand FinalLimiter::limit(const PlatformCommand& desired) noexcept {
  const bool finite = is_finite(desired);
  std::array<bool, kAxes> altered{};
  for (int i = 0; i < kAxes; ++i) {
    if (finite) {
      altered[i] = axes_[i].step(desired.axes[i]);
    } else {
      // One non-finite value means the algorithm upstream is broken: distrust the whole
      // command and bring every axis gently to neutral.
      axes_[i].step_to_neutral();
      altered[i] = true;
    }
  }
  counter_.count(altered, {hits_.axis_ticks, hits_.axis_episodes, hits_.ticks, hits_.episodes});
  if (!finite) ++hits_.invalid_ticks;
  return command();
}

void FinalLimiter::reset() noexcept {
  for (AxisLimiter& a : axes_) a.reset();
  counter_.reset();
  hits_ = LimitHits{};
}

bool FinalLimiter::reset(const PlatformCommand& start) noexcept {
  reset();
  bool ok = true;
  for (int i = 0; i < kAxes; ++i) ok = axes_[i].reset(start.axes[i]) && ok;
  if (!ok) reset();
  return ok;
}

PlatformCommand FinalLimiter::command() const noexcept {
  PlatformCommand c;
  for (int i = 0; i < kAxes; ++i) c.axes[i] = axes_[i].state();
  return c;
}

}  // namespace mpcue
