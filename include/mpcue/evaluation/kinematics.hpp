#pragma once
// What the driver's head experiences (docs/design.md §4): specific force and angular velocity at
// the head, in head (body) axes, for the platform (from a command) and for the vehicle (from a
// sample at its reference point). Both are the inputs of the same vestibular models, so the
// specific force is reported with the 1 g removed from z (docs/design.md §2): at rest it is zero.
//
// Real-time safe: fixed-size Eigen types only, no allocation, no exceptions.

#include <Eigen/Core>

#include "mpcue/signals/attitude.hpp"  // R = Rz Ry Rx and the Euler-rate map E
#include "mpcue/types.hpp"

namespace mpcue {

/// Specific force (1 g removed from z) and angular velocity at the head, head axes.
struct HeadMotion {
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    ///< m/s^2
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s (p, q, r)
};

/// The platform's motion at the motion reference point (the command's origin, at the head).
/// The command's linear accelerations are world-frame; the result is in platform axes:
///   f = R^T (a + (0, 0, g)) - (0, 0, g),  omega = E(roll, pitch) (roll', pitch', yaw').
/// So a nose-up tilt (pitch < 0) gives f_x = -g sin(pitch) > 0 and a roll to the right
/// (roll > 0) gives f_y = g sin(roll) cos(pitch) > 0.
HeadMotion platform_motion_at_head(const PlatformCommand& command);

/// The vehicle's motion moved from its reference point to the head at `head_offset` (body axes,
/// m, from the reference point to the head), rigid body:
///   f_head = f_ref + alpha x r + omega x (omega x r)   (alpha only if the sample has it),
///   omega_head = omega_ref; then the 1 g removed from z.
HeadMotion vehicle_motion_at_head(const VehicleSample& sample, const Eigen::Vector3d& head_offset);

}  // namespace mpcue
