#pragma once
// The value types that flow along the chain, in one place: what goes in (VehicleSample), what the
// cueing algorithm commands (PlatformCommand) and what goes to a hexapod's actuators
// (ActuatorCommand). Plain values (no behaviour), so that every stage may use them: this header
// needs only Eigen and the one value of g (signals/units.hpp, standard library only). SI units,
// ISO 8855 axes (x forward, y left, z up).

#include <Eigen/Core>
#include <array>

#include "mpcue/signals/units.hpp"  // kGravity

namespace mpcue {

// ---- The vehicle ----

/// One sample of the vehicle's motion: what the cueing chain consumes every tick (docs/design.md
/// §3.1). Body axes at the vehicle's reference point (the centre of gravity for the built-in model
/// and for TORCS).
struct VehicleSample {
  double t = 0.0;  ///< s
  /// Specific force f = a - g in body axes, m/s^2. At rest on flat ground (0, 0, +9.81).
  Eigen::Vector3d specific_force{0.0, 0.0, kGravity};
  /// Body angular velocity (p, q, r), rad/s; r > 0 turning left.
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  /// Body velocity (v_x, v_y, v_z), m/s; v_x, v_y are needed by the side-slip feature.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  /// Body angular acceleration (p', q', r'), rad/s^2; valid if has_angular_acceleration.
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();
  /// World attitude (roll, pitch, yaw), rad; valid if has_attitude.
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();
  /// Where the vehicle is, for matching a place along the track (lap memory), not for cueing.
  /// World position of the reference point, m, in the simulator's world frame turned to ISO 8855
  /// axes (x, y horizontal, z up, right-handed); origin and heading of x are the simulator's, so
  /// positions compare within one track only. Valid if has_position.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Distance along the track from the start/finish line in the current lap, m (back to 0 at the
  /// line); valid if has_lap_distance.
  double lap_distance = 0.0;
  /// Distance the vehicle has driven since the simulator's start of the race, m (an odometer: it
  /// counts on across laps, along the car's own path; Forza's DistanceTraveled); valid if
  /// has_distance_travelled.
  double distance_travelled = 0.0;
  bool has_angular_acceleration = false;
  bool has_attitude = false;
  bool has_position = false;
  bool has_lap_distance = false;
  bool has_distance_travelled = false;
  /// The simulator is paused: the chain washes the platform back to neutral.
  bool paused = false;
};

// ---- The platform's six Cartesian degrees of freedom ----
// A command is the pose of the platform frame, whose origin is the motion reference point at the
// driver's head (so the platform's specific force and angular velocity at the head follow from the
// command directly). Orientation is roll, pitch, yaw (ISO 8855, R = Rz(yaw) Ry(pitch) Rx(roll)).
// Their limits: platform/limits.hpp.

enum class Axis : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };
inline constexpr int kAxes = 6;
inline constexpr std::array<const char*, kAxes> kAxisNames{"x", "y", "z", "roll", "pitch", "yaw"};

/// State of one axis as commanded.
struct AxisState {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

/// A full platform command: per axis position, velocity and acceleration. Rotational axes hold
/// Euler angles (rad), their rates and accelerations.
struct PlatformCommand {
  std::array<AxisState, kAxes> axes{};
  [[nodiscard]] const AxisState& operator[](Axis a) const { return axes[static_cast<int>(a)]; }
  [[nodiscard]] AxisState& operator[](Axis a) { return axes[static_cast<int>(a)]; }
};

// ---- A hexapod's actuators (geometry and kinematics: platform/hexapod.hpp) ----

inline constexpr int kLegs = 6;

/// Length, rate and acceleration of one leg.
struct LegState {
  double length = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};
using LegStates = std::array<LegState, kLegs>;

/// What goes to the hexapod (the actuator envelope's output, platform/actuator_envelope.hpp).
struct ActuatorCommand {
  LegStates legs{};      ///< to the actuators: always inside their limits
  PlatformCommand pose;  ///< the pose of those legs (the desired one, bit for bit, if unaltered)
  bool limited = false;  ///< some leg was altered this tick
};

}  // namespace mpcue
