#pragma once
// The viable set of one platform axis: the states from which the axis can always brake to rest
// inside its position limits, under the discrete-time double integrator the final limiter
// commands (sample time T, acceleration a held over the interval):
//
//   p+ = p + v T + a T^2 / 2,   v+ = v + a T,   |a| <= A,  |v| <= V,  min <= p <= max.   (1)
//
// Greedy braking from speed s >= 0 (a = -min(A, s/T) each tick) comes to rest after covering
//
//   D(s) = A T^2 n^2 / 2 + n r T + r T / 2,   n = floor(s / (A T)),  r = s - n A T,       (2)
//
// which is the continuous s^2 / (2A) plus r (T - r/A) / 2, in [0, A T^2 / 8]. The viable set is
//
//   S = { (p, v) : |v| <= V,  p + D(max(v, 0)) <= max,  p - D(max(-v, 0)) >= min }.         (3)
//
// S is control invariant: from any state in S the greedy braking step lands in S again, because
// D(s) = (distance of one greedy step) + D(speed after it). So the interval of accelerations that
// keep the next state in S is never empty from a state in S (the argument in full is in
// docs/platform.md). All functions are real-time safe: closed forms, no loops beyond a bounded
// rounding correction, no allocation, no exceptions.

#include "mpcue/platform/limits.hpp"

namespace mpcue {

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  [[nodiscard]] bool contains(double x) const noexcept { return lo <= x && x <= hi; }
  /// Nearest point of the interval; NaN maps to lo, so the result is always inside.
  [[nodiscard]] double clamp(double x) const noexcept {
    return !(x >= lo) ? lo : (x > hi ? hi : x);
  }
};

class BrakingEnvelope {
 public:
  BrakingEnvelope() = default;
  /// `limits` must have passed validate() and sample_time must be finite and > 0 (the caller,
  /// FinalLimiter, checks both at set-up time).
  BrakingEnvelope(const AxisLimits& limits, double sample_time) noexcept;

  /// D(speed) of eq. (2): distance covered braking greedily from `speed` >= 0 to rest.
  [[nodiscard]] double braking_distance(double speed) const noexcept;

  /// (position, velocity) is finite and in S, eq. (3).
  [[nodiscard]] bool viable(double position, double velocity) const noexcept;

  /// The accelerations a, |a| <= A, for which the next state of eq. (1) from (position, velocity)
  /// is in S. Exact (up to rounding) because the conditions of (3) are monotone in a. From a
  /// state in S it is never empty; should rounding make it so at the boundary, the greedy braking
  /// acceleration is returned as a one-point interval (it is the one the invariance proof uses).
  [[nodiscard]] Interval acceleration_interval(double position, double velocity) const noexcept;

  /// The greedy braking acceleration -sign(v) min(A, |v| / T): rest in the next tick if possible.
  [[nodiscard]] double braking_acceleration(double velocity) const noexcept;

  /// Whether some acceleration profile with |a(t)| <= A over one sample time takes the axis from
  /// (p0, v0) to (p1, v1): |v1 - v0| <= A T and the displacement differs from the trapezoid
  /// T (v0 + v1) / 2 by at most (A^2 T^2 - (v1 - v0)^2) / (4 A) (bang-bang extremes), with a
  /// relative slack of 1e-9 so that a profile exactly at the limit is not lost to rounding.
  /// The final limiter passes a desired sample through only if this holds, so its output never
  /// jumps.
  [[nodiscard]] bool reachable(double p0, double v0, double p1, double v1) const noexcept;

  [[nodiscard]] const AxisLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] double sample_time() const noexcept { return T_; }

 private:
  /// Largest next velocity u whose next state stays on the safe side of a limit, given
  /// room = (distance to the limit) - v T / 2: the inverse of G(u) = u T / 2 + D(max(u, 0)),
  /// which is increasing and piecewise linear.
  [[nodiscard]] double max_next_velocity(double room) const noexcept;

  AxisLimits limits_{};
  double T_ = 1.0;
  double A_ = 1.0;         // max_acceleration
  double dv_ = 1.0;        // A T: velocity change of one full-acceleration tick
  double half_AT2_ = 0.5;  // A T^2 / 2
};

}  // namespace mpcue
