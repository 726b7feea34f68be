#include "mpcue/platform/actuator_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mpcue/platform/limits.hpp"

namespace mpcue {
namespace {

double clamp(double x, double lo, double hi) noexcept {
  return !(x >= lo) ? lo : (x > hi ? hi : x);
}

bool finite(const LegState& s) noexcept {
  return std::isfinite(s.length) && std::isfinite(s.velocity) && std::isfinite(s.acceleration);
}

}  // namespace

LegEnvelope::LegEnvelope(const ActuatorLimits& limits, double sample_time) noexcept
    : limits_(limits), T_(sample_time) {
  const double V = limits.max_velocity, A = limits.max_acceleration, J = limits.max_jerk;
  max_ticks_ = static_cast<int>(std::ceil(2.0 * (V / A + 2.0 * A / J) / T_)) + 20;
}

LegState LegEnvelope::advance(const LegState& s, double j) const noexcept {
  const double T = T_;
  LegState n;
  n.acceleration = s.acceleration + j * T;
  n.velocity = s.velocity + s.acceleration * T + j * (T * T / 2.0);
  n.length = s.length + s.velocity * T + s.acceleration * (T * T / 2.0) + j * (T * T * T / 6.0);
  if (std::abs(n.velocity) <= 1e-12 * limits_.max_velocity &&
      std::abs(n.acceleration) <= 1e-12 * limits_.max_acceleration) {
    n.velocity = 0.0;
    n.acceleration = 0.0;
  }
  return n;
}

double LegEnvelope::braking_jerk(const LegState& s) const noexcept {
  const double v = s.velocity, a = s.acceleration, T = T_;
  const double J = limits_.max_jerk, A = limits_.max_acceleration;
  if (v == 0.0 && a == 0.0) return 0.0;
  // Dead-beat: jerks j1 then j2 leave a = 0 and v = 0 after two ticks of (E1).
  const double j1 = -(v + 1.5 * a * T) / (T * T);
  const double j2 = -a / T - j1;
  if (std::abs(j1) <= J && std::abs(j2) <= J) return j1;
  // Otherwise steer the acceleration towards the one that stops the leg exactly as the
  // acceleration returns to zero (continuous jerk-limited braking: |a| = sqrt(2 J |v_e|)).
  const double v_end = v + a * std::abs(a) / (2.0 * J);
  const double target = v_end > 0.0   ? -std::min(A, std::sqrt(2.0 * J * v_end))
                        : v_end < 0.0 ? std::min(A, std::sqrt(-2.0 * J * v_end))
                                      : 0.0;
  return clamp((target - a) / T, -J, J);
}

bool LegEnvelope::within_limits(const LegState& s) const noexcept {
  return finite(s) && s.length >= limits_.min_length && s.length <= limits_.max_length &&
         std::abs(s.velocity) <= limits_.max_velocity &&
         std::abs(s.acceleration) <= limits_.max_acceleration;
}

bool LegEnvelope::viable(const LegState& s) const noexcept {
  if (!within_limits(s)) return false;
  LegState x = s;
  for (int k = 0; k < max_ticks_; ++k) {
    if (x.velocity == 0.0 && x.acceleration == 0.0) return true;
    x = advance(x, braking_jerk(x));
    if (!within_limits(x)) return false;
  }
  return x.velocity == 0.0 && x.acceleration == 0.0;
}

bool LegEnvelope::reachable(const LegState& from, const LegState& to) const noexcept {
  const double A = limits_.max_acceleration, T = T_;
  const double dv = to.velocity - from.velocity;
  const double reach = A * T;
  if (!(std::abs(dv) <= reach * (1.0 + 1e-9))) return false;
  const double trapezoid = T * (from.velocity + to.velocity) / 2.0;
  const double spread = std::max(0.0, (reach * reach - dv * dv) / (4.0 * A));
  const double slack = 1e-9 * (spread + std::abs(trapezoid) + A * T * T);
  return std::abs(to.length - from.length - trapezoid) <= spread + slack;
}

ActuatorEnvelope::ActuatorEnvelope(const HexapodGeometry& geometry, double sample_time,
                                   const EnvelopeConfig& config)
    : kinematics_(geometry), T_(sample_time), config_(config) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0 && sample_time <= 1.0))
    throw std::invalid_argument("actuator envelope: sample time must be finite and in (0, 1] s");
  if (!(std::isfinite(config.tracking_frequency) && config.tracking_frequency > 0.0 &&
        std::isfinite(config.neutral_frequency) && config.neutral_frequency > 0.0))
    throw std::invalid_argument(
        "actuator envelope: tracking_frequency and neutral_frequency must be finite and > 0");
  if (config.bisection_steps < 0 || config.bisection_steps > 30)
    throw std::invalid_argument("actuator envelope: bisection_steps must be in 0..30");
  for (int i = 0; i < kLegs; ++i) legs_[i] = LegEnvelope(geometry.actuators[i], sample_time);
  reset();
}

void ActuatorEnvelope::reset() noexcept { (void)reset(PoseVector::Zero()); }

bool ActuatorEnvelope::reset(const PoseVector& pose) noexcept {
  hits_ = {};
  counter_.reset();
  braked_ = false;
  const LegVector L = kinematics_.leg_lengths(pose);
  bool ok = pose.allFinite();
  for (int i = 0; i < kLegs && ok; ++i) ok = legs_[i].within_limits({L[i], 0.0, 0.0});
  const PoseVector start = ok ? pose : PoseVector::Zero();
  const LegVector S = kinematics_.leg_lengths(start);
  for (int i = 0; i < kLegs; ++i) command_.legs[i] = {S[i], 0.0, 0.0};
  command_.pose = command_at_rest(start);
  command_.limited = false;
  return ok;
}

bool ActuatorEnvelope::at_rest() const noexcept {
  for (const LegState& l : command_.legs)
    if (l.velocity != 0.0 || l.acceleration != 0.0) return false;
  return true;
}

LegState ActuatorEnvelope::intervene(int leg, const LegState& target,
                                     double frequency) const noexcept {
  const LegEnvelope& env = legs_[leg];
  const LegState& s = command_.legs[leg];
  const ActuatorLimits& l = env.limits();
  // Triple pole at -omega of the error dynamics of a continuous triple integrator; in discrete
  // time the tracking is only approximately that, which costs accuracy, never safety.
  const double w = frequency;
  double track = w * w * w * (target.length - s.length) +
                 3.0 * w * w * (target.velocity - s.velocity) +
                 3.0 * w * (target.acceleration - s.acceleration);
  track = clamp(track, -l.max_jerk, l.max_jerk);
  const LegState tracked = env.advance(s, track);
  if (env.viable(tracked)) return tracked;
  // Braking is admissible from a viable state (invariance of S); bisect towards tracking.
  const double brake = env.braking_jerk(s);
  LegState best = env.advance(s, brake);
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < config_.bisection_steps; ++k) {
    const double mid = 0.5 * (lo + hi);
    const LegState c = env.advance(s, brake + mid * (track - brake));
    if (env.viable(c)) {
      lo = mid;
      best = c;
    } else {
      hi = mid;
    }
  }
  return best;
}

const ActuatorCommand& ActuatorEnvelope::limit(const PlatformCommand& desired) noexcept {
  bool valid = is_finite(desired);
  LegStates d{};
  if (valid) {
    d = kinematics_.legs(desired);
    for (const LegState& s : d) valid = valid && finite(s);
  }
  std::array<bool, kLegs> altered{};
  LegStates next{};
  const LegVector neutral = kinematics_.neutral_lengths();
  for (int i = 0; i < kLegs; ++i) {
    const LegEnvelope& env = legs_[i];
    const LegState& s = command_.legs[i];
    const ActuatorLimits& l = env.limits();
    if (!valid) {
      next[i] = intervene(i, {neutral[i], 0.0, 0.0}, config_.neutral_frequency);
      altered[i] = true;
      continue;
    }
    // Re-joining after an intervention must not step the acceleration by more than J T.
    const bool rejoining =
        counter_.altered(static_cast<std::size_t>(i)) || braked_;  // altered or braked last tick
    const bool smooth = !rejoining || std::abs(d[i].acceleration - s.acceleration) <=
                                          l.max_jerk * T_ * (1.0 + 1e-9);
    if (smooth && env.within_limits(d[i]) && env.reachable(s, d[i]) && env.viable(d[i])) {
      next[i] = d[i];
      continue;
    }
    const LegState target{clamp(d[i].length, l.min_length, l.max_length),
                          clamp(d[i].velocity, -l.max_velocity, l.max_velocity),
                          clamp(d[i].acceleration, -l.max_acceleration, l.max_acceleration)};
    next[i] = intervene(i, target, config_.tracking_frequency);
    altered[i] = true;
  }
  command_.legs = next;
  braked_ = false;
  counter_.count(altered, {hits_.leg_ticks, hits_.leg_episodes, hits_.ticks, hits_.episodes});
  if (!valid) ++hits_.invalid_ticks;
  update_pose(counter_.altered() ? nullptr : &desired);
  return command_;
}

const ActuatorCommand& ActuatorEnvelope::brake() noexcept {
  for (int i = 0; i < kLegs; ++i)
    command_.legs[i] = legs_[i].advance(command_.legs[i], legs_[i].braking_jerk(command_.legs[i]));
  ++hits_.braking_ticks;
  // The next desired command re-joins smoothly (jerk-limited).
  braked_ = true;
  update_pose(nullptr);
  command_.limited = true;
  return command_;
}

void ActuatorEnvelope::update_pose(const PlatformCommand* unaltered) noexcept {
  if (unaltered) {
    command_.pose = *unaltered;
    command_.limited = false;
    return;
  }
  command_.limited = true;
  bool ok = false;
  PlatformCommand c = kinematics_.command(command_.legs, pose_of(command_.pose), &ok);
  // The pose must be the one the legs give: should Newton fail from the last pose, it gets a
  // second, bounded, chance from neutral before the pose is held.
  if (!ok) c = kinematics_.command(command_.legs, PoseVector::Zero(), &ok);
  if (ok) {
    command_.pose = c;
  } else {
    ++hits_.forward_kinematics_failures;
    for (AxisState& a : command_.pose.axes) a.velocity = a.acceleration = 0.0;
  }
}

}  // namespace mpcue
