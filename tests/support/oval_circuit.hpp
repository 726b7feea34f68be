#pragma once
// A circuit with a known answer for the track-preview tests: an oval of two 200 m straights and
// two 60 m half circles, driven anticlockwise at 30 m/s, so that the reference at any future time
// follows from where the vehicle will be then.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "mpcue/types.hpp"

namespace mpcue::test_support {

inline constexpr double kOvalLapLength = 400.0 + 2.0 * std::numbers::pi * 60.0;  // m
inline constexpr double kOvalSpeed = 30.0;                                       // m/s

// The vehicle sample at distance s along the lap (any s: laps repeat) and time t.
inline VehicleSample oval_circuit_sample(double s, double t, bool with_position) {
  constexpr double kStraight = 200.0, kRadius = 60.0, kSpeed = kOvalSpeed;
  const double arc = std::numbers::pi * kRadius, lap = 2.0 * kStraight + 2.0 * arc;
  s = std::fmod(s, lap);
  double curvature = 0.0;
  Eigen::Vector2d p;
  if (s < kStraight) {
    p = {s, 0.0};
  } else if (s < kStraight + arc) {
    const double a = (s - kStraight) / kRadius;
    p = {kStraight + kRadius * std::sin(a), kRadius - kRadius * std::cos(a)};
    curvature = 1.0 / kRadius;
  } else if (s < 2.0 * kStraight + arc) {
    p = {kStraight - (s - kStraight - arc), 2.0 * kRadius};
  } else {
    const double a = (s - 2.0 * kStraight - arc) / kRadius;
    p = {-kRadius * std::sin(a), kRadius + kRadius * std::cos(a)};
    curvature = 1.0 / kRadius;
  }
  // The curvature the driver steers ramps in over 20 m around each junction (as a clothoid
  // would); the position stays the plain oval's, close enough to name the place.
  const auto ramp = [](double d) { return std::clamp(0.5 + d / 20.0, 0.0, 1.0); };
  const double junctions[] = {kStraight, kStraight + arc, 2.0 * kStraight + arc, lap};
  curvature = (ramp(s - junctions[0]) - ramp(s - junctions[1]) + ramp(s - junctions[2]) -
               ramp(s - junctions[3]) + ramp(s + lap - junctions[3])) /
              kRadius;
  VehicleSample v;
  v.t = t;
  v.velocity = {kSpeed, 0.0, 0.0};
  v.specific_force = {0.0, kSpeed * kSpeed * curvature, kGravity};
  v.angular_velocity = {0.0, 0.0, kSpeed * curvature};
  v.position = {p.x(), p.y(), 0.0};
  v.has_position = with_position;
  return v;
}

}  // namespace mpcue::test_support
