#pragma once
// One sample of the vehicle's motion: what the cueing chain consumes every tick (docs/design.md
// §3.1). SI units, ISO 8855 body axes (x forward, y left, z up), at the vehicle's reference point
// (the centre of gravity for the built-in model and for TORCS).

#include <Eigen/Core>

#include "mpcue/signals/units.hpp"  // kGravity

namespace mpcue {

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
  bool has_angular_acceleration = false;
  bool has_attitude = false;
  /// The simulator is paused: the chain washes the platform back to neutral.
  bool paused = false;
};

}  // namespace mpcue
