#include "mpcue/evaluation/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mpcue {
namespace {

double threshold(const PerceptionThresholds& t, int c) {
  return c < 3 ? t.specific_force[c] : t.angular_velocity[c - 3];
}

template <typename Motion>
std::vector<double> channel_series(std::span<const Motion> motions, int c) {
  std::vector<double> out;
  out.reserve(motions.size());
  for (const Motion& m : motions) out.push_back(channel(m, c));
  return out;
}

void check_length(std::size_t n, std::size_t size, const char* what) {
  if (size != n)
    throw std::invalid_argument(std::string("evaluate_series: ") + what + " has " +
                                std::to_string(size) + " ticks, not " + std::to_string(n));
}

}  // namespace

OversteerMetrics oversteer_metrics(std::span<const SideSlipSignals> side_slip,
                                   std::span<const HeadMotion> platform_at_head, double threshold,
                                   double sample_time) {
  if (side_slip.size() != platform_at_head.size())
    throw std::invalid_argument("oversteer_metrics: series of different lengths");
  OversteerMetrics m;
  m.threshold = threshold;
  const std::size_t n = side_slip.size();
  // Windows: |v_y'| above the threshold (at cueing speed), widened by 0.2 s on each side.
  std::vector<char> in(n, 0);
  const auto widen = static_cast<std::ptrdiff_t>(std::lround(0.2 / sample_time));
  for (std::size_t i = 0; i < n; ++i) {
    const SideSlipSignals& s = side_slip[i];
    if (s.weight > 0.5 && std::abs(s.direct_lateral_acceleration) > m.threshold) {
      const auto lo = std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(i) - widen);
      const auto hi = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(n) - 1,
                                               static_cast<std::ptrdiff_t>(i) + widen);
      for (auto j = lo; j <= hi; ++j) in[static_cast<std::size_t>(j)] = 1;
    }
  }
  std::vector<double> platform_fy, direct, platform_r, beta_rate;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in[i]) continue;
    if (i == 0 || !in[i - 1]) ++m.events;
    platform_fy.push_back(platform_at_head[i].specific_force.y());
    direct.push_back(side_slip[i].direct_lateral_acceleration);
    platform_r.push_back(platform_at_head[i].angular_velocity.z());
    beta_rate.push_back(side_slip[i].side_slip_rate);
  }
  m.window_s = static_cast<double>(platform_fy.size()) * sample_time;
  if (platform_fy.size() < 3) {
    m.platform_fy_vs_direct_lateral_correlation = NAN;
    m.platform_yaw_rate_vs_side_slip_rate_correlation = NAN;
    return m;
  }
  m.platform_fy_vs_direct_lateral_correlation =
      is_constant_series(platform_fy) || is_constant_series(direct)
          ? NAN
          : pearson_correlation(platform_fy, direct);
  // The side-slip feature subtracts beta' from the yaw rate reference (eq. 14): look at -beta'.
  for (double& b : beta_rate) b = -b;
  m.platform_yaw_rate_vs_side_slip_rate_correlation =
      is_constant_series(platform_r) || is_constant_series(beta_rate)
          ? NAN
          : pearson_correlation(platform_r, beta_rate);
  return m;
}

RunMetrics evaluate_series(const RunSeries& series, const PlatformLimits& platform,
                           const MetricsSettings& settings) {
  const std::size_t n = series.perceived_vehicle.size();
  check_length(n, series.perceived_reference.size(), "perceived_reference");
  check_length(n, series.perceived_platform.size(), "perceived_platform");
  check_length(n, series.platform_at_head.size(), "platform_at_head");
  check_length(n, series.platform.size(), "platform");
  check_length(n, series.side_slip.size(), "side_slip");
  if (series.hexapod) check_length(n, series.legs.size(), "legs");

  RunMetrics m;
  for (int c = 0; c < kChannels; ++c) {
    const auto vehicle = channel_series(series.perceived_vehicle, c);
    const auto reference = channel_series(series.perceived_reference, c);
    const auto platform_perceived = channel_series(series.perceived_platform, c);
    const double t = threshold(settings.thresholds, c);
    ChannelMetrics& cm = m.channels[static_cast<std::size_t>(c)];
    cm = channel_metrics(vehicle, reference, platform_perceived, t, settings.sample_time,
                         settings.max_delay_s);
    // The false-cue share is judged against what the algorithm was asked to reproduce.
    cm.false_cue_share = false_cue_share(platform_perceived, reference, t);
  }
  m.workspace_use = workspace_use(series.platform, platform);
  m.samples = n;
  m.oversteer = oversteer_metrics(series.side_slip, series.platform_at_head,
                                  settings.oversteer_threshold, settings.sample_time);
  m.hexapod = series.hexapod;
  if (m.hexapod) {
    m.leg_min.fill(INFINITY);
    m.leg_max.fill(-INFINITY);
    for (const LegStates& legs : series.legs)
      for (int i = 0; i < kLegs; ++i) {
        m.leg_min[i] = std::min(m.leg_min[i], legs[i].length);
        m.leg_max[i] = std::max(m.leg_max[i], legs[i].length);
      }
  }
  return m;
}

}  // namespace mpcue
