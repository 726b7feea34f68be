#include "mpcue/evaluation/kinematics.hpp"

#include <Eigen/Geometry>  // cross()

namespace mpcue {

HeadMotion platform_motion_at_head(const PlatformCommand& command) {
  const double roll = command[Axis::kRoll].position;
  const double pitch = command[Axis::kPitch].position;
  const double yaw = command[Axis::kYaw].position;
  const Eigen::Matrix3d r = rotation_from_euler(roll, pitch, yaw);
  const Eigen::Vector3d a_world(command[Axis::kSurge].acceleration,
                                command[Axis::kSway].acceleration,
                                command[Axis::kHeave].acceleration);
  // f = a - g with g = (0, 0, -9.81) in the world frame, expressed in platform axes.
  HeadMotion m;
  m.specific_force = r.transpose() * (a_world + Eigen::Vector3d(0.0, 0.0, kGravity));
  m.specific_force.z() -= kGravity;
  const Eigen::Vector3d euler_rates(command[Axis::kRoll].velocity, command[Axis::kPitch].velocity,
                                    command[Axis::kYaw].velocity);
  m.angular_velocity = euler_rates_to_body_rates(roll, pitch) * euler_rates;
  return m;
}

HeadMotion vehicle_motion_at_head(const VehicleSample& sample, const Eigen::Vector3d& head_offset) {
  const Eigen::Vector3d& w = sample.angular_velocity;
  HeadMotion m;
  // Rigid-body transport of acceleration (and so of specific force, gravity being uniform).
  m.specific_force = sample.specific_force + w.cross(w.cross(head_offset));
  if (sample.has_angular_acceleration)
    m.specific_force += sample.angular_acceleration.cross(head_offset);
  m.specific_force.z() -= kGravity;
  m.angular_velocity = w;
  return m;
}

}  // namespace mpcue
