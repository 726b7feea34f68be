#pragma once
// Input validation and limiting (docs/design.md §3.1): the first stage of the chain. Real telemetry
// has spikes (a TORCS kerb strike gives +-60 m/s^2), dropped values and garbage; nothing non-finite
// and nothing implausible may reach the cueing algorithm.

#include <cstdint>

#include "mpcue/types.hpp"

namespace mpcue {

struct InputLimits {
  double max_specific_force_xy = 50.0;   ///< m/s^2 (about 5 g: fast corners reach 4-4.5 g)
  double max_specific_force_z = 40.0;    ///< m/s^2, |f_z - g|
  double max_angular_velocity = 3.0;     ///< rad/s per axis
  double max_speed = 120.0;              ///< m/s per axis of body velocity
  double max_angular_acceleration = 50;  ///< rad/s^2 per axis
  /// Slew-rate limits that take the edge off single-sample spikes while passing ABS pulsing
  /// (~12 Hz, a few m/s^2) and real transients. Zero disables.
  double max_jerk = 2000.0;                      ///< m/s^3 on specific force
  double max_angular_acceleration_rate = 100.0;  ///< rad/s^2 on angular velocity changes
};

struct InputValidationCounters {
  std::uint64_t samples = 0;
  std::uint64_t non_finite_values = 0;  ///< replaced by the last valid value
  std::uint64_t clamped_values = 0;     ///< beyond a magnitude limit
  std::uint64_t slew_limited_values = 0;
};

/// Validates and limits each sample. Real-time: no allocation, no exceptions.
class InputValidator {
 public:
  InputValidator(const InputLimits& limits, double sample_time);
  /// A sample whose every field is finite and within the limits.
  [[nodiscard]] VehicleSample step(const VehicleSample& raw) noexcept;
  void reset() noexcept;
  [[nodiscard]] const InputValidationCounters& counters() const noexcept { return counters_; }

 private:
  InputLimits limits_;
  double sample_time_;
  VehicleSample last_;
  bool has_last_ = false;
  InputValidationCounters counters_;
};

}  // namespace mpcue
