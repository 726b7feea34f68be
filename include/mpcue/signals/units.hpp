#pragma once
// Units and constants used across mpcue: one place for g and for angle conversions, so that no
// stage writes its own (mpcue is SI inside: metres, seconds, radians).

#include <numbers>

namespace mpcue {

inline constexpr double kGravity = 9.81;  // m/s^2, the value used everywhere in mpcue

/// Degrees -> radians.
constexpr double deg_to_rad(double degrees) noexcept { return degrees * std::numbers::pi / 180.0; }
/// Radians -> degrees.
constexpr double rad_to_deg(double radians) noexcept { return radians * 180.0 / std::numbers::pi; }
/// Hz -> rad/s.
constexpr double hz_to_rad_s(double hz) noexcept { return 2.0 * std::numbers::pi * hz; }

}  // namespace mpcue
