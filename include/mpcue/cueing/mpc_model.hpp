#pragma once
// The MPC's prediction models (paper eqs. 8-11, after Beghi 2012 and Bruschetta 2017): the system
// Sigma_V of platform integrators, otoliths and semicircular canals, split into four decoupled LTI
// subsystems. In the two coupled ones the otolith senses the tilt's gravity component (small
// angle: f_x = a_x - g theta, f_y = a_y + g phi, docs/design.md §2), so tilt coordination emerges
// from the optimisation. Inputs are platform linear and angular accelerations (the angular rate is
// a state, so tilt-rate limits are state bounds and angular-acceleration limits input bounds).
//
// State layout (continuous and ZOH-discrete at the control period):
//   longitudinal/pitch, lateral/roll: [position, velocity, angle, rate, otolith..., canal...]
//                                     inputs [linear acceleration, angular acceleration]
//   vertical:                         [position, velocity, otolith...], input [acceleration]
//   yaw:                              [angle, rate, canal...], input [angular acceleration]

#include <Eigen/Dense>
#include <string_view>

#include "mpcue/perception/vestibular.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

enum class MpcSubsystemKind : int {
  kLongitudinalPitch = 0,
  kLateralRoll = 1,
  kVertical = 2,
  kYaw = 3
};
inline constexpr int kMpcSubsystems = 4;
[[nodiscard]] std::string_view to_string(MpcSubsystemKind kind) noexcept;

struct MpcSubsystemModel {
  MpcSubsystemKind kind{};
  Eigen::MatrixXd A, B;    ///< continuous
  Eigen::MatrixXd Ad, Bd;  ///< zero-order hold at the control period
  /// Perceived specific force and perceived angular rate as rows over the state (no input
  /// feed-through: the otolith is strictly proper and the canal sees the rate state). Zero rows
  /// where the subsystem has no such channel.
  Eigen::RowVectorXd perceived_force, perceived_rate;
  bool has_force = false, has_rate = false;
  /// State indices (-1 if absent) and the platform axes they command.
  int position = -1, velocity = -1, angle = -1, rate = -1;
  int linear_input = -1, angular_input = -1;
  Axis linear_axis = Axis::kSurge, angular_axis = Axis::kPitch;
  /// Reference channels: index 0..2 into the specific force, 0..2 into the angular velocity.
  int force_channel = -1, rate_channel = -1;
  [[nodiscard]] int states() const { return static_cast<int>(A.rows()); }
  [[nodiscard]] int inputs() const { return static_cast<int>(B.cols()); }
};

/// Builds one subsystem with the given vestibular parameters, discretised exactly at
/// `sample_time`. Throws std::invalid_argument for an invalid sample time.
[[nodiscard]] MpcSubsystemModel make_mpc_subsystem(MpcSubsystemKind kind,
                                                   const VestibularParameters& vestibular,
                                                   double sample_time);

}  // namespace mpcue
