#pragma once
// A 6-DOF Stewart hexapod: joint geometry, actuator limits, neutral and park poses, and its
// kinematics (docs/platform.md, "Hexapod").
//
// Frames. The base frame B is fixed: origin at the centre of the base joints, z up, x forward,
// y left (ISO 8855). The upper frame U moves with the platform: origin at the centre of the
// platform joints, axes parallel to B at neutral. The motion reference point h (the driver's
// head, where the cueing algorithm's specific force and angular velocity are meant) is given in
// U. At neutral the platform is level and U's origin is at (0, 0, neutral_height) in B.
//
// A pose q = (x, y, z, roll, pitch, yaw) is what PlatformCommand holds: the displacement of the
// motion reference point from its neutral position (in B) and the orientation R = Rz(yaw)
// Ry(pitch) Rx(roll) of the platform. Leg i joins base joint b_i (in B) to platform joint u_i
// (in U):
//
//   l_i(q) = m0 + t + R r_i - b_i,   m0 = (0, 0, neutral_height) + h,   r_i = u_i - h,    (H1)
//
// with t = (x, y, z); its length L_i = |l_i| is what the actuator commands.

#include <Eigen/Dense>
#include <array>
#include <string>

#include "mpcue/types.hpp"

namespace mpcue {

using PoseVector = Eigen::Matrix<double, 6, 1>;  ///< x, y, z (m), roll, pitch, yaw (rad)
using LegVector = Eigen::Matrix<double, kLegs, 1>;
using HexapodJacobian = Eigen::Matrix<double, kLegs, 6>;  ///< dL_i / dq_j

/// Limits of one actuator: stroke [min_length, max_length] (m, joint centre to joint centre),
/// |velocity| <= max_velocity (m/s), |acceleration| <= max_acceleration (m/s^2). max_jerk (m/s^3)
/// bounds the jerk of the safety envelope's own braking (ActuatorEnvelope).
struct ActuatorLimits {
  double min_length = 0.0;
  double max_length = 0.0;
  double max_velocity = 0.0;
  double max_acceleration = 0.0;
  double max_jerk = 0.0;
};

struct HexapodGeometry {
  std::string name;
  std::array<Eigen::Vector3d, kLegs> base_joints{};                  ///< b_i in B, m
  std::array<Eigen::Vector3d, kLegs> platform_joints{};              ///< u_i in U, m
  Eigen::Vector3d motion_reference_point = Eigen::Vector3d::Zero();  ///< h in U, m
  double neutral_height = 0.0;  ///< height of U's origin above B's at neutral, m
  std::array<ActuatorLimits, kLegs> actuators{};
  PoseVector park = PoseVector::Zero();  ///< park pose (a command pose: offset from neutral)
};

/// Joints at `radius` from the frame's centre at the given angles (rad, from x towards y), at
/// height z: the usual radius/angle parametrisation of a hexapod's joint circles.
[[nodiscard]] std::array<Eigen::Vector3d, kLegs> joints_on_circle(
    double radius, const std::array<double, kLegs>& angles, double z = 0.0);

/// The neutral height at which leg `leg` has length `leg_length` with the platform level.
/// Throws std::invalid_argument when the joints are further apart horizontally than that.
[[nodiscard]] double neutral_height_for_leg_length(const HexapodGeometry& geometry, int leg,
                                                   double leg_length);

/// Throws std::invalid_argument naming the geometry and the problem unless: every number is
/// finite; each actuator has 0 < min_length < max_length, max_velocity, max_acceleration and
/// max_jerk > 0; neutral_height > 0; the neutral and park legs are inside their strokes (neutral
/// strictly); and the Jacobian at neutral is well conditioned (not a singular configuration:
/// the ratio of its largest to smallest singular value below 1e6).
void validate(const HexapodGeometry& geometry);

/// Inverse and forward kinematics of a validated geometry. All methods are real-time safe
/// (fixed-size Eigen types, no allocation, no exceptions, bounded loops).
class HexapodKinematics {
 public:
  /// Validates the geometry (std::invalid_argument).
  explicit HexapodKinematics(HexapodGeometry geometry);

  /// L_i(q) of eq. (H1).
  [[nodiscard]] LegVector leg_lengths(const PoseVector& pose) const noexcept;
  /// dL/dq at q, with respect to the pose's own coordinates (Euler angles, not the angular
  /// velocity): leg velocities are J q'.
  [[nodiscard]] HexapodJacobian jacobian(const PoseVector& pose) const noexcept;
  /// Leg lengths, velocities and accelerations of a command (pose, its rates and accelerations).
  [[nodiscard]] LegStates legs(const PlatformCommand& command) const noexcept;

  struct Forward {
    PoseVector pose = PoseVector::Zero();
    int iterations = 0;
    bool converged = false;
    double residual = 0.0;  ///< max |L_i(pose) - target_i|, m
  };
  /// Forward kinematics by Newton's method on L(q) = lengths from `guess`: at most
  /// `max_iterations` steps, converged when every leg is within `tolerance` (m).
  [[nodiscard]] Forward forward(const LegVector& lengths, const PoseVector& guess,
                                int max_iterations = 30, double tolerance = 1e-12) const noexcept;
  /// The command whose legs are `legs`: pose by forward(), rates q' = J^-1 L', accelerations
  /// q'' = J^-1 (L'' - c(q, q')) with c the part of L'' that does not depend on q''. `converged`
  /// is false (and the guess is returned at rest) when the legs cannot be assembled near it.
  [[nodiscard]] PlatformCommand command(const LegStates& legs, const PoseVector& guess,
                                        bool* converged = nullptr) const noexcept;

  [[nodiscard]] const HexapodGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const LegVector& neutral_lengths() const noexcept { return neutral_lengths_; }
  [[nodiscard]] LegVector park_lengths() const noexcept { return leg_lengths(geometry_.park); }

 private:
  HexapodGeometry geometry_;
  Eigen::Vector3d m0_;                      // motion reference point at neutral, in B
  std::array<Eigen::Vector3d, kLegs> r_{};  // u_i - h
  LegVector neutral_lengths_;
};

[[nodiscard]] PoseVector pose_of(const PlatformCommand& command) noexcept;
[[nodiscard]] PlatformCommand command_at_rest(const PoseVector& pose) noexcept;

}  // namespace mpcue
