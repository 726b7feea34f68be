#pragma once
// Leg lengths of a hexapod pose written from eq. (H1) of docs/platform.md with Eigen's own
// rotations, independently of HexapodKinematics: the truth the pose-consistency tests compare
// the written legs with.
#include <Eigen/Geometry>

#include "mpcue/platform/hexapod.hpp"

namespace mpcue::test {

/// L_i = |m0 + t + R (u_i - h) - b_i|, m0 = (0, 0, neutral_height) + h, R = Rz Ry Rx.
inline LegVector leg_lengths_of(const HexapodGeometry& g, const PoseVector& q) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(q[5], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(q[4], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(q[3], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d h = g.motion_reference_point;
  const Eigen::Vector3d m = Eigen::Vector3d(0.0, 0.0, g.neutral_height) + h + q.head<3>();
  LegVector L;
  for (int i = 0; i < kLegs; ++i)
    L[i] = (m + R * (g.platform_joints[i] - h) - g.base_joints[i]).norm();
  return L;
}

/// Leg rates of a pose moving at q' (central difference of leg_lengths_of along q').
inline LegVector leg_rates_of(const HexapodGeometry& g, const PoseVector& q, const PoseVector& dq) {
  constexpr double h = 1e-6;
  return (leg_lengths_of(g, q + h * dq) - leg_lengths_of(g, q - h * dq)) / (2.0 * h);
}

}  // namespace mpcue::test
