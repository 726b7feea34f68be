#include "mpcue/platform/motion_supervisor.hpp"

#include <cmath>
#include <stdexcept>

#include "mpcue/platform/limits.hpp"

namespace mpcue {

const char* to_string(MotionState s) noexcept {
  switch (s) {
    case MotionState::kParked:
      return "parked";
    case MotionState::kStarting:
      return "starting";
    case MotionState::kCueing:
      return "cueing";
    case MotionState::kParking:
      return "parking";
    case MotionState::kEmergencyStop:
      return "emergency-stop";
    case MotionState::kStopped:
      return "stopped";
  }
  return "?";
}

QuinticRamp::QuinticRamp(const PlatformCommand& from, const PoseVector& to,
                         double duration) noexcept
    : target_(to), duration_(duration) {
  // p(t) = sum c_k t^k with p(0) = p0, p'(0) = v0, p''(0) = a0, p(D) = p1, p'(D) = p''(D) = 0.
  const double D = duration, D2 = D * D, D3 = D2 * D, D4 = D3 * D, D5 = D4 * D;
  for (int k = 0; k < kAxes; ++k) {
    const double p0 = from.axes[k].position, v0 = from.axes[k].velocity,
                 a0 = from.axes[k].acceleration, h = to[k] - p0;
    auto& c = c_[k];
    c[0] = p0;
    c[1] = v0;
    c[2] = a0 / 2.0;
    c[3] = (20.0 * h - (12.0 * v0) * D - (3.0 * a0) * D2) / (2.0 * D3);
    c[4] = (-30.0 * h + (16.0 * v0) * D + (3.0 * a0) * D2) / (2.0 * D4);
    c[5] = (12.0 * h - (6.0 * v0) * D - a0 * D2) / (2.0 * D5);
  }
}

PlatformCommand QuinticRamp::at(double t) const noexcept {
  // The end exactly, at rest (the polynomial leaves rounding-level rates there).
  if (t >= duration_) return command_at_rest(target_);
  if (t < 0.0) t = 0.0;
  PlatformCommand out;
  for (int k = 0; k < kAxes; ++k) {
    const auto& c = c_[k];
    out.axes[k].position = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
    out.axes[k].velocity = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])));
    out.axes[k].acceleration = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]));
  }
  return out;
}

MotionSupervisor::MotionSupervisor(const HexapodGeometry& geometry, double sample_time,
                                   const SupervisorConfig& config, const EnvelopeConfig& envelope)
    : envelope_(geometry, sample_time, envelope), config_(config), T_(sample_time) {
  if (!(std::isfinite(config.start_duration) && config.start_duration > 0.0 &&
        std::isfinite(config.park_duration) && config.park_duration > 0.0))
    throw std::invalid_argument("motion supervisor: start and park durations must be > 0 s");
  if (!(std::isfinite(config.input_timeout) && config.input_timeout >= 0.0))
    throw std::invalid_argument("motion supervisor: input_timeout must be finite and >= 0 s");
  (void)envelope_.reset(geometry.park);
}

void MotionSupervisor::request_start() noexcept {
  if (state_ != MotionState::kParked) return;
  ramp_ = QuinticRamp(envelope_.command().pose, PoseVector::Zero(), config_.start_duration);
  ramp_time_ = 0.0;
  state_ = MotionState::kStarting;
}

void MotionSupervisor::begin_parking() noexcept {
  ramp_ = QuinticRamp(envelope_.command().pose, envelope_.kinematics().geometry().park,
                      config_.park_duration);
  ramp_time_ = 0.0;
  state_ = MotionState::kParking;
}

void MotionSupervisor::request_park() noexcept {
  if (state_ == MotionState::kStarting || state_ == MotionState::kCueing ||
      state_ == MotionState::kStopped)
    begin_parking();
}

void MotionSupervisor::emergency_stop() noexcept {
  if (state_ != MotionState::kStopped) state_ = MotionState::kEmergencyStop;
}

void MotionSupervisor::cue_from_neutral() noexcept {
  envelope_.reset();
  ramp_time_ = 0.0;
  without_input_ = 0.0;
  state_ = MotionState::kCueing;
}

const ActuatorCommand& MotionSupervisor::tick(const PlatformCommand* cueing) noexcept {
  switch (state_) {
    case MotionState::kParked:
    case MotionState::kStopped:
      return envelope_.command();  // at rest: holds
    case MotionState::kStarting:
    case MotionState::kParking: {
      ramp_time_ += T_;
      const ActuatorCommand& out = envelope_.limit(ramp_.at(ramp_time_));
      if (ramp_time_ >= ramp_.duration() - 0.5 * T_ && envelope_.at_rest())
        state_ = state_ == MotionState::kStarting ? MotionState::kCueing : MotionState::kParked;
      return out;
    }
    case MotionState::kCueing:
      if (cueing && is_finite(*cueing)) {
        without_input_ = 0.0;
        return envelope_.limit(*cueing);
      }
      without_input_ += T_;
      if (without_input_ > config_.input_timeout && envelope_.at_rest()) {
        without_input_ = 0.0;
        begin_parking();
      }
      return envelope_.brake();
    case MotionState::kEmergencyStop: {
      const ActuatorCommand& out = envelope_.brake();
      if (envelope_.at_rest()) state_ = MotionState::kStopped;
      return out;
    }
  }
  return envelope_.command();
}

}  // namespace mpcue
