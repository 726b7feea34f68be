#include "mpcue/cueing/input_validation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mpcue {
namespace {

// One value: non-finite -> last valid; clamp to +-limit around `centre`; slew-limit against the
// last valid value. Counts what it did.
double limit_value(double raw, double last, double centre, double limit, double max_step,
                   InputValidationCounters& c) noexcept {
  double v = raw;
  if (!std::isfinite(v)) {
    ++c.non_finite_values;
    return last;
  }
  if (v > centre + limit || v < centre - limit) {
    ++c.clamped_values;
    v = std::clamp(v, centre - limit, centre + limit);
  }
  if (max_step > 0.0 && std::abs(v - last) > max_step) {
    ++c.slew_limited_values;
    v = last + std::clamp(v - last, -max_step, max_step);
  }
  return v;
}

}  // namespace

InputValidator::InputValidator(const InputLimits& limits, double sample_time)
    : limits_(limits), sample_time_(sample_time) {
  if (!(sample_time > 0.0))
    throw std::invalid_argument("input validator: sample time must be positive");
  reset();
}

void InputValidator::reset() noexcept {
  last_ = VehicleSample{};
  has_last_ = false;
  counters_ = {};
}

VehicleSample InputValidator::step(const VehicleSample& raw) noexcept {
  ++counters_.samples;
  VehicleSample out = raw;
  // The first sample has no history to slew against.
  const double jerk_step =
      has_last_ && limits_.max_jerk > 0.0 ? limits_.max_jerk * sample_time_ : 0.0;
  const double omega_step = has_last_ && limits_.max_angular_acceleration_rate > 0.0
                                ? limits_.max_angular_acceleration_rate * sample_time_
                                : 0.0;
  for (int i = 0; i < 3; ++i) {
    const double centre = i == 2 ? kGravity : 0.0;
    const double limit = i == 2 ? limits_.max_specific_force_z : limits_.max_specific_force_xy;
    out.specific_force[i] = limit_value(raw.specific_force[i], last_.specific_force[i], centre,
                                        limit, jerk_step, counters_);
    out.angular_velocity[i] = limit_value(raw.angular_velocity[i], last_.angular_velocity[i], 0.0,
                                          limits_.max_angular_velocity, omega_step, counters_);
    out.velocity[i] =
        limit_value(raw.velocity[i], last_.velocity[i], 0.0, limits_.max_speed, 0.0, counters_);
    out.angular_acceleration[i] =
        limit_value(raw.angular_acceleration[i], last_.angular_acceleration[i], 0.0,
                    limits_.max_angular_acceleration, 0.0, counters_);
    out.attitude[i] = limit_value(raw.attitude[i], last_.attitude[i], 0.0, 10.0 * std::numbers::pi,
                                  0.0, counters_);
  }
  if (!std::isfinite(raw.t)) {
    ++counters_.non_finite_values;
    out.t = last_.t + sample_time_;
  }
  last_ = out;
  has_last_ = true;
  return out;
}

}  // namespace mpcue
