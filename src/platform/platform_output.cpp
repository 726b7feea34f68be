#include "mpcue/platform/platform_output.hpp"

#include <cmath>
#include <stdexcept>

#include "mpcue/platform/limits.hpp"

namespace mpcue {

PlatformOutput::PlatformOutput(const PlatformLimits& limits,
                               const std::optional<HexapodGeometry>& hexapod, double sample_time,
                               PlatformStart start, const SupervisorConfig& supervisor,
                               const EnvelopeConfig& envelope) {
  validate(limits);
  if (!(std::isfinite(sample_time) && sample_time > 0.0 && sample_time <= 1.0))
    throw std::invalid_argument("platform output: sample time must be finite and in (0, 1] s");
  if (hexapod) {
    supervisor_.emplace(*hexapod, sample_time, supervisor, envelope);
    if (start == PlatformStart::kCueing) supervisor_->cue_from_neutral();
  }
}

bool PlatformOutput::accepts_command() const noexcept {
  return !supervisor_ || supervisor_->state() == MotionState::kCueing;
}

const ActuatorCommand& PlatformOutput::tick(const PlatformCommand* command,
                                            bool final_limited) noexcept {
  if (supervisor_) return supervisor_->tick(command);
  // No legs: the pose is the command. Without one (not expected: a Cartesian platform always
  // accepts), the last pose is held at rest rather than sending something unchecked.
  if (command) {
    cartesian_.pose = *command;
    cartesian_.limited = final_limited;
  } else {
    for (AxisState& a : cartesian_.pose.axes) a.velocity = a.acceleration = 0.0;
    cartesian_.limited = true;
  }
  return cartesian_;
}

void PlatformOutput::request_start() noexcept {
  if (supervisor_) supervisor_->request_start();
}
void PlatformOutput::request_park() noexcept {
  if (supervisor_) supervisor_->request_park();
}
void PlatformOutput::emergency_stop() noexcept {
  if (supervisor_) supervisor_->emergency_stop();
}

MotionState PlatformOutput::state() const noexcept {
  return supervisor_ ? supervisor_->state() : MotionState::kCueing;
}

const ActuatorCommand& PlatformOutput::command() const noexcept {
  return supervisor_ ? supervisor_->envelope().command() : cartesian_;
}

const ActuatorEnvelope* PlatformOutput::envelope() const noexcept {
  return supervisor_ ? &supervisor_->envelope() : nullptr;
}

const ActuatorHits& PlatformOutput::interventions() const noexcept {
  return supervisor_ ? supervisor_->envelope().hits() : no_hits_;
}

}  // namespace mpcue
