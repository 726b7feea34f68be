#pragma once
// Start, park and stop of a hexapod: one small state machine in front of the actuator envelope
// (docs/platform.md, "Start, park and stop").
//
//   kParked --request_start--> kStarting --ramp done--> kCueing
//   kCueing --request_park, or no input for input_timeout--> kParking --done--> kParked
//   kStarting --request_park--> kParking
//   any --emergency_stop--> kEmergencyStop --all legs at rest--> kStopped
//   kStopped --request_park--> kParking
//
// Ramps are quintic (rest-to-rest or from the current motion to rest: position, velocity and
// acceleration continuous at both ends) in pose space; the actuator envelope still guards every
// tick. The emergency stop brakes every leg under the envelope's braking policy.

#include <array>

#include "mpcue/platform/actuator_envelope.hpp"

namespace mpcue {

enum class MotionState { kParked, kStarting, kCueing, kParking, kEmergencyStop, kStopped };
[[nodiscard]] const char* to_string(MotionState s) noexcept;

struct SupervisorConfig {
  double start_duration = 3.0;  ///< s, park to neutral
  double park_duration = 3.0;   ///< s, from wherever the platform is to park
  /// s without a cueing command (tick(nullptr) or a non-finite one) after which cueing stops and
  /// the platform parks. Until then the platform brakes (legs to rest).
  double input_timeout = 0.2;
};

/// Quintic segment per axis from (p0, v0, a0) at t = 0 to (p1, 0, 0) at t = duration.
class QuinticRamp {
 public:
  QuinticRamp() = default;
  QuinticRamp(const PlatformCommand& from, const PoseVector& to, double duration) noexcept;
  [[nodiscard]] PlatformCommand at(double t) const noexcept;
  [[nodiscard]] double duration() const noexcept { return duration_; }

 private:
  std::array<std::array<double, 6>, kAxes> c_{};  // coefficients of t^0 .. t^5
  PoseVector target_ = PoseVector::Zero();
  double duration_ = 1.0;
};

class MotionSupervisor {
 public:
  /// Starts parked, at rest at the geometry's park pose. Throws std::invalid_argument for
  /// invalid settings (durations finite and > 0, timeout finite and >= 0).
  MotionSupervisor(const HexapodGeometry& geometry, double sample_time,
                   const SupervisorConfig& config = {}, const EnvelopeConfig& envelope = {});

  void request_start() noexcept;   ///< kParked -> kStarting; ignored otherwise
  void request_park() noexcept;    ///< kStarting, kCueing, kStopped -> kParking
  void emergency_stop() noexcept;  ///< any -> kEmergencyStop (kStopped stays)
  /// Straight to kCueing, at rest at neutral, counts cleared: where a start ramp ends, without
  /// it (an offline run, which has no rig to start). From then on tick() is the envelope's
  /// limit() on every finite command.
  void cue_from_neutral() noexcept;

  /// One tick. `cueing` is the cueing chain's command this tick (nullptr if none arrived); it is
  /// used only in kCueing. Real-time: no allocation, no exceptions, bounded time.
  const ActuatorCommand& tick(const PlatformCommand* cueing) noexcept;

  [[nodiscard]] MotionState state() const noexcept { return state_; }
  [[nodiscard]] const ActuatorEnvelope& envelope() const noexcept { return envelope_; }

 private:
  void begin_parking() noexcept;

  ActuatorEnvelope envelope_;
  SupervisorConfig config_;
  double T_;
  MotionState state_ = MotionState::kParked;
  QuinticRamp ramp_;
  double ramp_time_ = 0.0;
  double without_input_ = 0.0;
};

}  // namespace mpcue
