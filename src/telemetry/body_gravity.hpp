#pragma once
// The specific force of gravity's reaction in body axes: f = a - g, so for a kinematic
// acceleration a (what game engines report: zero at rest) f = a + R_tilt^T (0, 0, g), with
// R_tilt = Ry(pitch) Rx(roll) in ISO 8855 angles (pitch > 0 nose down, roll > 0 right side
// down). Nose up gives f_x > 0 (the seat back pushes the driver forward), right side down gives
// f_y > 0.

#include <cmath>

#include <Eigen/Core>

#include "mpcue/vehicle/vehicle_sample.hpp"

namespace mpcue::detail {

inline Eigen::Vector3d gravity_reaction_in_body(double roll, double pitch) noexcept {
  const double cp = std::cos(pitch);
  return {-std::sin(pitch) * kGravity, std::sin(roll) * cp * kGravity,
          std::cos(roll) * cp * kGravity};
}

}  // namespace mpcue::detail
