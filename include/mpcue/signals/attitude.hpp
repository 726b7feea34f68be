#pragma once
// Attitude of a rigid body (vehicle or platform) in ISO 8855 Euler angles, the one definition in
// mpcue: roll about x, pitch about y, yaw about z, applied as R = Rz(yaw) Ry(pitch) Rx(roll),
// which maps body axes to world axes (roll > 0 right side down, pitch > 0 nose down, yaw > 0
// turning left). The rate map E gives the body angular velocity from the Euler rates,
//   omega_body = E(roll, pitch) (roll', pitch', yaw'),
// and gravity's reaction in body axes is R^T (0, 0, g) (yaw drops out).
//
// Tests keep their own copies (Eigen's AngleAxis products, finite differences) on purpose: they
// are the independent truth these functions are checked against.
//
// Real-time safe: inline, fixed-size Eigen types, no allocation, no exceptions.

#include <cmath>

#include <Eigen/Core>

#include "mpcue/signals/units.hpp"

namespace mpcue {

/// R = Rz(yaw) Ry(pitch) Rx(roll): maps body axes to world (neutral-pose) axes.
inline Eigen::Matrix3d rotation_from_euler(double roll, double pitch, double yaw) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d r;
  // Rz(yaw) * Ry(pitch) * Rx(roll), multiplied out.
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

/// The tilt Ry(pitch) Rx(roll): body axes -> heading axes (the attitude without its yaw; the
/// heading frame's z is world vertical).
inline Eigen::Matrix3d tilt_rotation(double roll, double pitch) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d r;
  r << cp, sp * sr, sp * cr,  //
      0.0, cr, -sr,           //
      -sp, cp * sr, cp * cr;
  return r;
}

/// E(roll, pitch) with omega_body = E * (roll', pitch', yaw') for the sequence above:
///   [1, 0, -sin(pitch); 0, cos(roll), sin(roll) cos(pitch); 0, -sin(roll), cos(roll) cos(pitch)].
inline Eigen::Matrix3d euler_rates_to_body_rates(double roll, double pitch) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d e;
  // omega_body = roll' e_x + Rx^T (pitch' e_y) + Rx^T Ry^T (yaw' e_z).
  e << 1.0, 0.0, -sp,    //
      0.0, cr, sr * cp,  //
      0.0, -sr, cr * cp;
  return e;
}

/// dE/dt for Euler rates (roll', pitch'), for the body angular acceleration
///   omega' = E (roll'', pitch'', yaw'') + E' (roll', pitch', yaw').
inline Eigen::Matrix3d euler_rate_map_derivative(double roll, double pitch, double roll_rate,
                                                 double pitch_rate) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  Eigen::Matrix3d e_dot;
  e_dot << 0.0, 0.0, -cp * pitch_rate,                                   //
      0.0, -sr * roll_rate, cr * cp * roll_rate - sr * sp * pitch_rate,  //
      0.0, -cr * roll_rate, -sr * cp * roll_rate - cr * sp * pitch_rate;
  return e_dot;
}

/// E^-1: Euler rates (roll', pitch', yaw') from the body angular velocity,
///   [1, sin(roll) tan(pitch), cos(roll) tan(pitch); 0, cos(roll), -sin(roll);
///    0, sin(roll)/cos(pitch), cos(roll)/cos(pitch)].
/// Singular at pitch = +-90 deg (gimbal lock): the entries are then infinite or NaN.
inline Eigen::Matrix3d body_rates_to_euler_rates(double roll, double pitch) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), tp = std::tan(pitch);
  Eigen::Matrix3d m;
  m << 1.0, sr * tp, cr * tp,  //
      0.0, cr, -sr,            //
      0.0, sr / cp, cr / cp;
  return m;
}

/// Gravity's reaction in body axes, R^T (0, 0, g) = g (-sin(pitch), sin(roll) cos(pitch),
/// cos(roll) cos(pitch)): the specific force f = a - g of a body at rest with this attitude.
/// Nose up (pitch < 0) gives f_x > 0, right side down (roll > 0) gives f_y > 0.
inline Eigen::Vector3d gravity_reaction_in_body(double roll, double pitch) noexcept {
  const double cp = std::cos(pitch);
  return {-std::sin(pitch) * kGravity, std::sin(roll) * cp * kGravity,
          std::cos(roll) * cp * kGravity};
}

}  // namespace mpcue
