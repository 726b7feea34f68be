#include "mpcue/cueing/leg_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpcue {

void shrink_into_leg_rows(const HexapodJacobian& jacobian, const LegVector& up,
                          const LegVector& down, PoseVector& lo, PoseVector& hi) noexcept {
  // One pass, each side by the least factor of its rows: shrinking a side never fills another
  // row, so every row holds afterwards. (Water-filling, growing the sides a tight row leaves
  // free, changed the tracking by under 0.1 % on double-s and the TORCS lap on both hexapods
  // at 1.5x the cost: not worth it.)
  PoseVector keep_hi = PoseVector::Ones(), keep_lo = PoseVector::Ones();
  for (int i = 0; i < kLegs; ++i) {
    // The corner that lengthens leg i most takes hi_j where J_ij > 0 and lo_j where J_ij < 0;
    // the one that shortens it most the other sides. Both sums are >= 0.
    double lengthen = 0.0, shorten = 0.0;
    for (int j = 0; j < 6; ++j) {
      const double a = jacobian(i, j);
      lengthen += a > 0.0 ? a * hi[j] : a * lo[j];
      shorten -= a > 0.0 ? a * lo[j] : a * hi[j];
    }
    if (lengthen > up[i]) {
      const double f = std::max(0.0, up[i]) / lengthen;
      for (int j = 0; j < 6; ++j) {
        if (jacobian(i, j) > 0.0) keep_hi[j] = std::min(keep_hi[j], f);
        if (jacobian(i, j) < 0.0) keep_lo[j] = std::min(keep_lo[j], f);
      }
    }
    if (shorten > down[i]) {
      const double f = std::max(0.0, down[i]) / shorten;
      for (int j = 0; j < 6; ++j) {
        if (jacobian(i, j) > 0.0) keep_lo[j] = std::min(keep_lo[j], f);
        if (jacobian(i, j) < 0.0) keep_hi[j] = std::min(keep_hi[j], f);
      }
    }
  }
  hi = hi.cwiseProduct(keep_hi);
  lo = lo.cwiseProduct(keep_lo);
}

LegConstraints::LegConstraints(const HexapodGeometry& geometry, double margin)
    : kinematics_(geometry) {
  if (!(margin >= 0.0 && margin < 0.5))
    throw std::invalid_argument("mpc: the legs' margin (limit_margin) must be in [0, 0.5)");
  const LegVector& neutral = kinematics_.neutral_lengths();
  const double keep = 1.0 - margin;
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& a = geometry.actuators[static_cast<std::size_t>(i)];
    min_length_[i] = neutral[i] - keep * (neutral[i] - a.min_length);
    max_length_[i] = neutral[i] + keep * (a.max_length - neutral[i]);
    max_velocity_[i] = keep * a.max_velocity;
    stroke_min_[i] = a.min_length;
    stroke_max_[i] = a.max_length;
    brake_acceleration_[i] = keep * a.max_acceleration;
    brake_jerk_[i] = keep * a.max_jerk;
    // Farther from a stroke than a brake from the velocity limit needs, that limit binds.
    braking_room_[i] = braking_distance(i, max_velocity_[i]);
  }
}

double LegConstraints::braking_distance(int leg, double speed) const noexcept {
  // The envelope's braking from speed v, the deceleration ramped up at the jerk limit J and
  // held at A: v^2 / (2 A) + v A / (2 J) (to first order in the ramp).
  const auto i = static_cast<Eigen::Index>(leg);
  const double a = brake_acceleration_[i];
  return speed * speed / (2.0 * a) + speed * a / (2.0 * brake_jerk_[i]);
}

double LegConstraints::arrival_speed(int leg, double room) const noexcept {
  // The largest v whose braking_distance fits in `room`: the positive root of that quadratic.
  const auto i = static_cast<Eigen::Index>(leg);
  const double a = brake_acceleration_[i], ramp = a / (2.0 * brake_jerk_[i]);
  const double d = std::max(0.0, room);
  return a * (std::sqrt(ramp * ramp + 2.0 * d / a) - ramp);
}

double LegConstraints::limit_towards(int leg, double room) const noexcept {
  // arrival_speed grows with the room and reaches the velocity limit at braking_room_.
  return room >= braking_room_[static_cast<Eigen::Index>(leg)]
             ? max_velocity_[static_cast<Eigen::Index>(leg)]
             : arrival_speed(leg, room);
}

LegVector LegConstraints::lengthening_limit(const Linearisation& at) const noexcept {
  LegVector v;
  for (int i = 0; i < kLegs; ++i) v[i] = limit_towards(i, stroke_max_[i] - at.lengths[i]);
  return v;
}

LegVector LegConstraints::shortening_limit(const Linearisation& at) const noexcept {
  LegVector v;
  for (int i = 0; i < kLegs; ++i) v[i] = limit_towards(i, at.lengths[i] - stroke_min_[i]);
  return v;
}

void LegConstraints::linearise(const PoseVector& predicted, const PoseBox& room,
                               Linearisation& out) const noexcept {
  // Not moved back inside a stroke it is outside of (the last plan was inside its own
  // linearisation, which the true legs differ from at second order, or is past a stroke between
  // two of its stage ends): the box about it then only lets that leg shorten, and it keeps
  // the last plan itself feasible (a centre moved towards neutral cut it off: measured, one QP
  // in ten infeasible on double-s).
  out.centre = predicted.cwiseMax(room.lower).cwiseMin(room.upper);
  out.lengths = kinematics_.leg_lengths(out.centre);
  out.jacobian = kinematics_.jacobian(out.centre);
}

PoseBox LegConstraints::pose_box(const Linearisation& at, const PoseBox& room) const noexcept {
  PoseVector lo = (room.lower - at.centre).cwiseMin(0.0);
  PoseVector hi = (room.upper - at.centre).cwiseMax(0.0);
  const LegVector up = (max_length_ - at.lengths).cwiseMax(0.0);
  const LegVector down = (at.lengths - min_length_).cwiseMax(0.0);
  shrink_into_leg_rows(at.jacobian, up, down, lo, hi);
  return {at.centre + lo, at.centre + hi};
}

PoseBox LegConstraints::rate_box(const Linearisation& at, const PoseVector& predicted_rate,
                                 const PoseBox& room) const noexcept {
  const PoseVector r = predicted_rate.cwiseMax(room.lower).cwiseMin(room.upper);
  const LegVector rates = at.jacobian * r;
  // Each leg's limit towards each stroke: its velocity limit, and near the stroke the speed
  // the actuator envelope can still brake from inside it (arriving faster, the envelope acts:
  // measured on the training drives, 9 of the 10 episodes of the envelope left by the boxes
  // alone, docs/mpc.md).
  const LegVector lengthen = lengthening_limit(at), shorten = shortening_limit(at);
  // Only where a leg moves fast for its limit: the Cartesian rate limits' corners exceed the
  // legs' limit at every pose of these presets, and a box about the predicted rates at every
  // stage made 2-133 QPs per drive infeasible for no change in tracking (docs/mpc.md).
  bool fast = false;
  for (int i = 0; i < kLegs; ++i)
    fast |= rates[i] > kRateBoxFrom * lengthen[i] || -rates[i] > kRateBoxFrom * shorten[i];
  if (!fast) return room;
  PoseVector lo = room.lower - r, hi = room.upper - r;
  const LegVector up = (lengthen - rates).cwiseMax(0.0);
  const LegVector down = (rates + shorten).cwiseMax(0.0);
  shrink_into_leg_rows(at.jacobian, up, down, lo, hi);
  return {r + lo, r + hi};
}

LegVector LegConstraints::predicted_lengths(const Linearisation& at,
                                            const PoseVector& pose) const noexcept {
  return at.lengths + at.jacobian * (pose - at.centre);
}

}  // namespace mpcue
