#pragma once
// A hexapod's legs inside the MPC (docs/mpc.md, "Leg constraints"). Every tick, for every stage
// of the horizon, the leg lengths are linearised about the pose the last plan predicts for that
// stage (a real-time iteration: one linearisation per tick, about the shifted previous plan),
//
//   L(q) ~ L(c) + J(c) (q - c),                                                        (L1)
//
// and turned into a box of poses c + [lo, hi] (lo <= 0 <= hi) whose every corner keeps every
// linearised leg inside its stroke: for leg i,
//
//   L_i(c) + sum_j max(J_ij hi_j, J_ij lo_j) <= L_max,i,
//   L_i(c) + sum_j min(J_ij hi_j, J_ij lo_j) >= L_min,i.                               (L2)
//
// The box is per axis, so the four decoupled QPs take it as their stages' state bounds and stay
// decoupled (the coupled QP's cost: docs/mpc.md). The leg rates L' = J(q) q' give a box of pose
// rates the same way. The Cartesian limits stay the room the box is cut from, and the only
// constraint of platforms without legs.

#include "mpcue/platform/hexapod.hpp"

namespace mpcue {

/// Per-axis bounds of a pose or of pose rates (x, y, z, roll, pitch, yaw).
struct PoseBox {
  PoseVector lower = PoseVector::Zero();
  PoseVector upper = PoseVector::Zero();
};

/// Shrinks the box offsets lo <= 0 <= hi until the rows of (L2) hold at every corner: per leg
/// i, the upper row's sides (those that lengthen leg i) are scaled by min(1, up_i / their sum),
/// the lower row's by min(1, down_i / theirs), each side by the least factor of the rows it is
/// in (so the result does not depend on the legs' order). up and down >= 0 are the legs'
/// slacks to their limits. Real-time.
void shrink_into_leg_rows(const HexapodJacobian& jacobian, const LegVector& up,
                          const LegVector& down, PoseVector& lo, PoseVector& hi) noexcept;

class LegConstraints {
 public:
  /// The share of a leg's velocity limit its predicted rate must reach for rate_box() to cut.
  static constexpr double kRateBoxFrom = 0.5;

  /// One stage's linearisation (L1): the centre c and the legs' lengths and Jacobian there.
  struct Linearisation {
    PoseVector centre = PoseVector::Zero();
    LegVector lengths = LegVector::Zero();
    HexapodJacobian jacobian = HexapodJacobian::Zero();
  };

  /// The legs of `geometry` (validated: std::invalid_argument), each stroke shrunk by `margin`
  /// (a share in [0, 0.5) of the way from the neutral length to each end, as the MPC's
  /// limit_margin shrinks the Cartesian limits) and each velocity limit by the same share.
  LegConstraints(const HexapodGeometry& geometry, double margin);

  /// Linearises about `predicted` clamped into `room`. Real-time.
  void linearise(const PoseVector& predicted, const PoseBox& room,
                 Linearisation& out) const noexcept;
  /// The box of poses about the centre, inside `room`, whose corners keep every linearised leg
  /// inside its shrunk stroke (L2). Real-time.
  [[nodiscard]] PoseBox pose_box(const Linearisation& at, const PoseBox& room) const noexcept;
  /// The box of pose rates about `predicted_rate` (clamped into `room`), inside `room`, whose
  /// corners keep every leg's rate J(c) q' towards each stroke within its limit that way
  /// (lengthening_limit, shortening_limit), where the legs move fast: `room` itself when every
  /// leg's predicted rate is below kRateBoxFrom of its limit, or when no combination of the
  /// room's rates can exceed a leg's limit. Real-time.
  [[nodiscard]] PoseBox rate_box(const Linearisation& at, const PoseVector& predicted_rate,
                                 const PoseBox& room) const noexcept;
  /// Each leg's limit on its rate towards its longest and its shortest length at `at`: the
  /// shrunk velocity limit, and the speed from which braking at the shrunk acceleration and jerk
  /// limits (the actuator envelope's model, docs/platform.md) stops it inside its unshrunk stroke
  /// from the centre's length (arrival_speed). Real-time.
  [[nodiscard]] LegVector lengthening_limit(const Linearisation& at) const noexcept;
  [[nodiscard]] LegVector shortening_limit(const Linearisation& at) const noexcept;
  /// The largest speed from which leg `leg` brakes within `room` (m, clamped at 0): the positive
  /// v of v^2 / (2 A) + v A / (2 J) = room, A and J the shrunk acceleration and jerk limits.
  [[nodiscard]] double arrival_speed(int leg, double room) const noexcept;
  /// The linearised leg lengths (L1) at `pose`.
  [[nodiscard]] LegVector predicted_lengths(const Linearisation& at,
                                            const PoseVector& pose) const noexcept;

  [[nodiscard]] const HexapodKinematics& kinematics() const noexcept { return kinematics_; }
  [[nodiscard]] const LegVector& min_length() const noexcept { return min_length_; }
  [[nodiscard]] const LegVector& max_length() const noexcept { return max_length_; }
  [[nodiscard]] const LegVector& max_velocity() const noexcept { return max_velocity_; }

 private:
  HexapodKinematics kinematics_;
  LegVector min_length_, max_length_, max_velocity_;  // shrunk by the margin
  LegVector stroke_min_, stroke_max_;                 // the actuators' own
  LegVector brake_acceleration_, brake_jerk_;         // shrunk by the margin
  LegVector braking_room_;  // braking_distance from the shrunk velocity limit
  [[nodiscard]] double braking_distance(int leg, double speed) const noexcept;
  [[nodiscard]] double limit_towards(int leg, double room) const noexcept;
};

}  // namespace mpcue
