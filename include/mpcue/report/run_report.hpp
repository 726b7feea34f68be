#pragma once
// What a run leaves behind: trajectory.csv, metrics.json and plots in the style of the paper's
// Figs. 5-7, and the metrics themselves (docs/design.md §4).

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mpcue/evaluation/metrics.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/run/run_bound.hpp"

namespace mpcue {

inline constexpr std::array<const char*, 6> kChannelNames{"f_x",     "f_y",     "f_z",
                                                          "omega_x", "omega_y", "omega_z"};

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
  std::array<ChannelMetrics, 6> channels{};
  std::array<double, kAxes> workspace_use{};  ///< max |position| / limit on that side, per axis
  LimitHits limit_hits;
  std::size_t limit_violations = 0;
  std::size_t non_finite_commands = 0;
  std::size_t samples = 0;
  OversteerMetrics oversteer;
  InputValidationCounters input;
  /// Hexapod only: actuator envelope interventions, leg commands outside the actuator limits
  /// (must be 0), and the range of each leg's commanded length.
  bool hexapod = false;
  ActuatorHits actuator_hits;
  std::size_t actuator_violations = 0;
  std::array<double, kLegs> leg_min{}, leg_max{};
  /// `mpcue run --bound`: the run against the achievable bound (metrics.json "bound").
  std::optional<RunBound> bound;
};

/// Median, 99th percentile and maximum of a series (0 for an empty one).
struct Spread {
  double median = 0.0, p99 = 0.0, max = 0.0;
};
[[nodiscard]] Spread spread(std::vector<double> values);

[[nodiscard]] RunMetrics evaluate_run(const RunResult& run);
/// metrics.json text.
[[nodiscard]] std::string metrics_json(const RunResult& run, const RunMetrics& metrics);
/// Writes DIR/trajectory.csv, DIR/metrics.json and DIR/*.png (legs.png for a hexapod). Creates DIR.
/// Throws InputError.
void write_run_outputs(const RunResult& run, const RunMetrics& metrics,
                       const std::filesystem::path& dir);
/// Hexapod runs: the six leg lengths with the stroke, and the envelope's interventions (PNG).
void write_leg_plot(const RunResult& run, const std::filesystem::path& path);
/// Comparison plots of several runs of one drive (Figs. 5-7 with one line per run) into DIR.
void write_comparison_plots(const std::vector<const RunResult*>& runs,
                            const std::filesystem::path& dir, const std::string& prefix = "");

}  // namespace mpcue
