#pragma once
// The final limiter (safety envelope): the last stage before the platform. Every tick it takes
// the cueing algorithm's desired command and returns one that is inside the limits (position
// box, velocity, acceleration), finite, and viable (the platform can always still brake to rest
// inside the box), whatever the input. A desired command that is itself viable and reachable
// from the previous output within one tick passes through bit for bit; otherwise the limiter
// intervenes (a "limit hit") and tracks the desired command with bounded acceleration until it
// can re-join it. Algorithm and guarantee: docs/platform.md; per-axis mathematics:
// braking_envelope.hpp.

#include <array>
#include <cstdint>

#include "mpcue/platform/braking_envelope.hpp"
#include "mpcue/platform/intervention_counter.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/signals/units.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

struct LimiterConfig {
  /// Natural frequency (rad/s) of the critically damped tracking of the desired command while
  /// intervening. Exact discrete pole placement, so any value is stable at any sample time.
  double tracking_frequency = hz_to_rad_s(2.0);
  /// Natural frequency (rad/s) of the gentle return to neutral after a non-finite command.
  double neutral_frequency = hz_to_rad_s(0.25);
};

/// Critically damped discrete tracking of one axis: the acceleration that, fed forward with the
/// desired acceleration, drives the error between the desired state and the propagated state
/// to zero with a double closed-loop pole at r = exp(-omega T) (exact for the model of
/// braking_envelope.hpp eq. (1)).
class AxisTracker {
 public:
  AxisTracker() = default;
  AxisTracker(double natural_frequency, double sample_time) noexcept;
  /// Unconstrained tracking acceleration from the state (p, v) towards `desired`.
  [[nodiscard]] double acceleration(double p, double v, const AxisState& desired) const noexcept;

 private:
  double T_ = 1.0;
  double kp_ = 0.0;
  double kd_ = 0.0;
};

/// One axis of the final limiter. Its state is what it last commanded.
class AxisLimiter {
 public:
  AxisLimiter() = default;
  AxisLimiter(const AxisLimits& limits, double sample_time, const LimiterConfig& config) noexcept;

  /// One tick with a finite desired state; true when it intervened (output != desired).
  bool step(const AxisState& desired) noexcept;
  /// One tick of braking and returning to neutral at rest (the desired command was invalid).
  void step_to_neutral() noexcept;

  [[nodiscard]] const AxisState& state() const noexcept { return state_; }
  [[nodiscard]] const BrakingEnvelope& envelope() const noexcept { return envelope_; }
  void reset() noexcept { state_ = AxisState{}; }
  /// Takes `start` as the last command if it is finite, |acceleration| <= A and (position,
  /// velocity) viable; otherwise resets to neutral at rest and returns false.
  bool reset(const AxisState& start) noexcept;

 private:
  /// Applies the tracking acceleration clamped to the viable interval (eq. (1)).
  void intervene(const AxisTracker& tracker, const AxisState& target) noexcept;

  BrakingEnvelope envelope_{};
  AxisTracker tracker_{};
  AxisTracker neutral_tracker_{};
  AxisState state_{};
};

/// Counts of interventions. A limit hit on an axis is a tick in which the limiter's output on
/// that axis differs from the desired command; an episode is a run of consecutive such ticks.
/// A tick with a non-finite desired command counts as a hit on every axis.
struct LimitHits {
  std::array<std::uint64_t, kAxes> axis_ticks{};
  std::array<std::uint64_t, kAxes> axis_episodes{};
  /// Ticks in which at least one axis was altered, and runs of such ticks.
  std::uint64_t ticks = 0;
  std::uint64_t episodes = 0;
  /// Ticks whose desired command held a NaN or an infinity (included in the counts above).
  std::uint64_t invalid_ticks = 0;
};

class FinalLimiter {
 public:
  /// Throws std::invalid_argument if `limits` fail validate(), sample_time is not finite and in
  /// (0, 1] s, or a configured frequency is not finite and > 0. Starts at neutral, at rest.
  FinalLimiter(const PlatformLimits& limits, double sample_time, const LimiterConfig& config = {});

  /// One tick. Real-time: no allocation, no exceptions, no I/O, bounded time.
  /// Guarantee, for any input: every axis of the result is finite, within [min, max], |velocity|
  /// <= max_velocity, |acceleration| <= max_acceleration, and (position, velocity) is viable.
  /// Per axis the result is `desired` unchanged when its acceleration is within the limit and
  /// its (position, velocity) is viable and reachable within one tick from the previous result;
  /// otherwise it follows eq. (1) of braking_envelope.hpp from the previous result with the
  /// returned acceleration. If any value of `desired` is not finite, the whole command is
  /// distrusted and every axis brakes and returns to neutral.
  [[nodiscard]] PlatformCommand limit(const PlatformCommand& desired) noexcept;

  /// Neutral at rest, hit counts cleared.
  void reset() noexcept;
  /// Starts from `start` (e.g. the platform's actual state), hit counts cleared. Returns false
  /// and resets to neutral if some axis of it is not a viable state.
  bool reset(const PlatformCommand& start) noexcept;

  /// The last command returned (neutral at rest before the first tick).
  [[nodiscard]] PlatformCommand command() const noexcept;
  [[nodiscard]] const LimitHits& hits() const noexcept { return hits_; }
  /// Whether the last tick altered axis `a` / any axis.
  [[nodiscard]] bool intervened(Axis a) const noexcept {
    return counter_.altered(static_cast<std::size_t>(a));
  }
  [[nodiscard]] bool intervened() const noexcept { return counter_.altered(); }

  [[nodiscard]] const PlatformLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] double sample_time() const noexcept { return sample_time_; }
  [[nodiscard]] const AxisLimiter& axis(Axis a) const noexcept {
    return axes_[static_cast<int>(a)];
  }

 private:
  PlatformLimits limits_;
  double sample_time_;
  std::array<AxisLimiter, kAxes> axes_{};
  InterventionCounter<kAxes> counter_;
  LimitHits hits_{};
};

}  // namespace mpcue
