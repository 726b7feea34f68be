#pragma once
// The limits of the platform's six degrees of freedom (the axes and the command: types.hpp), and
// checks on them and on commands against them (set-up and evaluation code).

#include <array>
#include <string>

#include "mpcue/types.hpp"

namespace mpcue {

/// Limits of one axis: position [min, max] (m or rad), |velocity| <= max_velocity (m/s, rad/s),
/// |acceleration| <= max_acceleration (m/s^2, rad/s^2).
struct AxisLimits {
  double min_position = 0.0;
  double max_position = 0.0;
  double max_velocity = 0.0;
  double max_acceleration = 0.0;
};

struct PlatformLimits {
  std::string name;
  std::array<AxisLimits, kAxes> axes{};
  [[nodiscard]] const AxisLimits& operator[](Axis a) const { return axes[static_cast<int>(a)]; }
  [[nodiscard]] AxisLimits& operator[](Axis a) { return axes[static_cast<int>(a)]; }
};

/// Throws std::invalid_argument naming the preset, the axis and the offending field unless every
/// axis has finite limits with min_position < 0 < max_position (neutral must be inside the box,
/// the limiter brakes to it) and max_velocity > 0, max_acceleration > 0.
void validate(const PlatformLimits& limits);

/// True when every axis of `command` is finite and within the limits widened by `tolerance`
/// (same number for m, rad, m/s, rad/s, m/s^2, rad/s^2): min - tol <= position <= max + tol,
/// |velocity| <= max_velocity + tol, |acceleration| <= max_acceleration + tol.
/// Real-time safe; used to count limit violations of any command stream.
[[nodiscard]] bool contains(const PlatformLimits& limits, const PlatformCommand& command,
                            double tolerance = 0.0) noexcept;

/// True when every position, velocity and acceleration of `command` is finite. Real-time safe.
[[nodiscard]] bool is_finite(const PlatformCommand& command) noexcept;

}  // namespace mpcue
