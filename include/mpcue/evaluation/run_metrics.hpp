#pragma once
// The metrics of a whole run (docs/outputs.md, docs/perception.md "What a run is judged on"),
// computed from its per-tick series: the perceived signals (evaluation_perception.hpp), the
// platform's poses, the vehicle's side-slip signals and, for a hexapod, the legs. Offline code:
// series of different lengths throw std::invalid_argument. run/run_evaluation.hpp gathers a
// recorded run's series and calls this.

#include <array>
#include <cstddef>
#include <optional>
#include <span>

#include "mpcue/cueing/input_validation.hpp"      // InputValidationCounters
#include "mpcue/cueing/preprocessing.hpp"         // SideSlipSignals
#include "mpcue/evaluation/achievable_bound.hpp"  // RunBound
#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/evaluation/metrics.hpp"
#include "mpcue/perception/vestibular.hpp"
#include "mpcue/platform/actuator_envelope.hpp"  // ActuatorHits
#include "mpcue/platform/final_limiter.hpp"      // LimitHits
#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// The six channels a run is judged on, in this order: specific force x, y, z, then angular
/// velocity roll, pitch, yaw.
inline constexpr int kChannels = 6;
inline constexpr std::array<const char*, kChannels> kChannelNames{"f_x",     "f_y",     "f_z",
                                                                  "omega_x", "omega_y", "omega_z"};

/// Channel c (0..5, kChannelNames) of a motion at the head or a perceived one (HeadMotion,
/// PerceivedMotion, CueingReference: anything with a specific force and an angular velocity).
template <typename Motion>
[[nodiscard]] double channel(const Motion& m, int c) {
  return c < 3 ? m.specific_force[c] : m.angular_velocity[c - 3];
}

/// How well the platform follows the vehicle's direct lateral acceleration v_y' where the car
/// oversteers (the paper's claim): windows where |v_y'| exceeds a threshold, widened a little.
struct OversteerMetrics {
  double threshold = 2.5;  ///< m/s^2 on |v_y'|
  double window_s = 0.0;   ///< total duration of the windows
  int events = 0;          ///< number of separate windows
  /// Pearson correlation of the platform's f_y (at the head, unperceived) with the vehicle's v_y'
  /// inside the windows; NaN when there are no windows or a signal is constant in them (the
  /// correlation is undefined; metrics.json writes null).
  double platform_fy_vs_direct_lateral_correlation = 0.0;
  /// Pearson correlation of the platform's yaw rate with -beta' (the side-slip rate term of
  /// eq. 14) inside the same windows; NaN as above.
  double platform_yaw_rate_vs_side_slip_rate_correlation = 0.0;
};

struct RunMetrics {
  std::array<ChannelMetrics, kChannels> channels{};
  std::array<double, kAxes> workspace_use{};  ///< max |position| / limit on that side, per axis
  /// The run's own counters (not computed from the series): the final limiter's interventions,
  /// commands outside the limits and non-finite commands (both must be 0).
  LimitHits limit_hits;
  std::size_t limit_violations = 0;
  std::size_t non_finite_commands = 0;
  std::size_t samples = 0;
  OversteerMetrics oversteer;
  InputValidationCounters input;  ///< the run's own, as the limit counters
  /// Hexapod only: actuator envelope interventions, leg commands outside the actuator limits
  /// (must be 0; the run's own counters), and the range of each leg's commanded length.
  bool hexapod = false;
  ActuatorHits actuator_hits;
  std::size_t actuator_violations = 0;
  std::array<double, kLegs> leg_min{}, leg_max{};
  /// `mpcue run --bound`: the run against the achievable bound (metrics.json "bound").
  std::optional<RunBound> bound;
};

/// A run's per-tick series, one entry per tick each.
struct RunSeries {
  std::span<const PerceivedMotion> perceived_vehicle;
  std::span<const PerceivedMotion> perceived_reference;
  std::span<const PerceivedMotion> perceived_platform;
  std::span<const HeadMotion> platform_at_head;  ///< unperceived, for the oversteer windows
  std::span<const PlatformCommand> platform;     ///< the pose the platform takes
  std::span<const SideSlipSignals> side_slip;    ///< the vehicle's, from the pre-processing
  bool hexapod = false;
  std::span<const LegStates> legs;  ///< hexapod only: the envelope's legs
};

/// What the series are judged with: the [evaluation] settings (config/configuration.hpp) and the
/// run's sample time.
struct MetricsSettings {
  double sample_time = 0.01;  ///< s
  /// Thresholds of the vestibular model the signals were perceived with: false and spurious
  /// cues (metrics.hpp).
  PerceptionThresholds thresholds = PerceptionThresholds::benson();
  double max_delay_s = 1.0;          ///< largest lag searched for the delays, s
  double oversteer_threshold = 2.5;  ///< m/s^2 on |v_y'|
};

/// The oversteer windows: ticks where the side-slip feature is active (weight > 0.5) and |v_y'|
/// exceeds the threshold, widened by 0.2 s on each side; the correlations inside them (NaN with
/// fewer than 3 samples in the windows, or a signal constant there).
[[nodiscard]] OversteerMetrics oversteer_metrics(std::span<const SideSlipSignals> side_slip,
                                                 std::span<const HeadMotion> platform_at_head,
                                                 double threshold, double sample_time);

/// The metrics the series give: channels, workspace use, oversteer, samples and (hexapod) the
/// legs' ranges. The run's counters (RunMetrics says which) are left at zero for the caller.
[[nodiscard]] RunMetrics evaluate_series(const RunSeries& series, const PlatformLimits& platform,
                                         const MetricsSettings& settings);

}  // namespace mpcue
