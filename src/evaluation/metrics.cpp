#include "mpcue/evaluation/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mpcue {
namespace {

void check_lengths(std::span<const double> a, std::span<const double> b, const char* what) {
  if (a.size() != b.size())
    throw std::invalid_argument(std::string(what) + ": series of different lengths (" +
                                std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                                ")");
}

}  // namespace

// Constant within rounding: a mean-removed constant is rounding noise, and correlating noise
// gives an arbitrary number, so such a series correlates with nothing.
bool is_constant_series(std::span<const double> x) {
  if (x.empty()) return true;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double scale = std::max(std::abs(*lo), std::abs(*hi));
  return *hi - *lo <= 1e-12 * scale;
}

namespace {

double mean(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}

// Pearson correlation of two equal-length spans (no checks).
double correlation(std::span<const double> a, std::span<const double> b) {
  if (is_constant_series(a) || is_constant_series(b)) return 0.0;
  const double ma = mean(a), mb = mean(b);
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (!(saa > 0.0) || !(sbb > 0.0)) return 0.0;
  return std::clamp(sab / std::sqrt(saa * sbb), -1.0, 1.0);
}

int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

double rmse(std::span<const double> signal, std::span<const double> reference) {
  check_lengths(signal, reference, "rmse");
  if (signal.empty()) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < signal.size(); ++i)
    s += (signal[i] - reference[i]) * (signal[i] - reference[i]);
  return std::sqrt(s / static_cast<double>(signal.size()));
}

double pearson_correlation(std::span<const double> a, std::span<const double> b) {
  check_lengths(a, b, "pearson_correlation");
  return correlation(a, b);
}

double delay_seconds(std::span<const double> signal, std::span<const double> reference,
                     double sample_time, double max_lag_s) {
  return delay_estimate(signal, reference, sample_time, max_lag_s).seconds;
}

DelayEstimate delay_estimate(std::span<const double> signal, std::span<const double> reference,
                             double sample_time, double max_lag_s) {
  check_lengths(signal, reference, "delay_seconds");
  if (!(sample_time > 0.0) || !(max_lag_s >= 0.0))
    throw std::invalid_argument("delay_seconds: sample time must be positive, max lag >= 0");
  const long n = static_cast<long>(signal.size());
  if (n < 2) return {};
  const long max_lag = std::min<long>(std::lround(max_lag_s / sample_time), n / 2);
  // rho(k) = corr(reference[t], signal[t + k]) over the overlap.
  const auto rho = [&](long k) {
    const long len = n - std::abs(k);
    const std::span<const double> ref = reference.subspan(
        static_cast<std::size_t>(std::max(0L, -k)), static_cast<std::size_t>(len));
    const std::span<const double> sig =
        signal.subspan(static_cast<std::size_t>(std::max(0L, k)), static_cast<std::size_t>(len));
    return correlation(ref, sig);
  };
  long best = 0;
  double best_rho = -std::numeric_limits<double>::infinity();
  for (long k = -max_lag; k <= max_lag; ++k) {
    const double r = rho(k);
    if (r > best_rho) {
      best_rho = r;
      best = k;
    }
  }
  if (best_rho == 0.0) return {};  // nothing correlates at any lag
  double lag = static_cast<double>(best);
  const bool inside = best > -max_lag && best < max_lag;
  // Sub-sample peak: vertex of the parabola through (best - 1, best, best + 1).
  if (inside) {
    const double rm = rho(best - 1), rp = rho(best + 1);
    const double curvature = rm - 2.0 * best_rho + rp;
    if (curvature < 0.0) lag += std::clamp(0.5 * (rm - rp) / curvature, -0.5, 0.5);
  }
  return {lag * sample_time, inside};
}

double peak_error(std::span<const double> signal, std::span<const double> reference) {
  check_lengths(signal, reference, "peak_error");
  double worst = 0.0;
  for (std::size_t i = 0; i < signal.size(); ++i)
    worst = std::max(worst, std::abs(signal[i] - reference[i]));
  return worst;
}

double false_cue_share(std::span<const double> platform, std::span<const double> reference,
                       double threshold) {
  check_lengths(platform, reference, "false_cue_share");
  if (!(threshold >= 0.0)) throw std::invalid_argument("false_cue_share: threshold must be >= 0");
  if (platform.empty()) return 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < platform.size(); ++i) {
    const bool both_felt = std::abs(platform[i]) > threshold && std::abs(reference[i]) > threshold;
    if (both_felt && sign_of(platform[i]) != sign_of(reference[i])) ++count;
  }
  return static_cast<double>(count) / static_cast<double>(platform.size());
}

double spurious_cue_share(std::span<const double> platform, std::span<const double> reference,
                          double threshold) {
  check_lengths(platform, reference, "spurious_cue_share");
  if (!(threshold >= 0.0))
    throw std::invalid_argument("spurious_cue_share: threshold must be >= 0");
  if (platform.empty()) return 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < platform.size(); ++i)
    if (std::abs(platform[i]) > threshold && !(std::abs(reference[i]) > threshold)) ++count;
  return static_cast<double>(count) / static_cast<double>(platform.size());
}

ChannelMetrics channel_metrics(std::span<const double> vehicle, std::span<const double> reference,
                               std::span<const double> platform, double threshold,
                               double sample_time, double max_lag_s) {
  check_lengths(platform, vehicle, "channel_metrics (platform, vehicle)");
  check_lengths(platform, reference, "channel_metrics (platform, reference)");
  ChannelMetrics m;
  m.rmse = rmse(platform, vehicle);
  m.correlation = pearson_correlation(platform, vehicle);
  m.correlation_defined = !is_constant_series(platform) && !is_constant_series(vehicle);
  const DelayEstimate delay = delay_estimate(platform, vehicle, sample_time, max_lag_s);
  m.delay_s = delay.seconds;
  m.delay_found = m.correlation_defined && delay.found;
  m.reference_rmse = rmse(platform, reference);
  m.reference_correlation = pearson_correlation(platform, reference);
  m.reference_correlation_defined = !is_constant_series(platform) && !is_constant_series(reference);
  const DelayEstimate reference_delay = delay_estimate(platform, reference, sample_time, max_lag_s);
  m.reference_delay_s = reference_delay.seconds;
  m.reference_delay_found = m.reference_correlation_defined && reference_delay.found;
  m.false_cue_share = mpcue::false_cue_share(platform, vehicle, threshold);
  m.spurious_cue_share = mpcue::spurious_cue_share(platform, vehicle, threshold);
  m.peak_error = peak_error(platform, vehicle);
  return m;
}

double workspace_use(std::span<const double> position, const AxisLimits& limits) {
  double use = 0.0;
  for (double p : position) {
    double u = 0.0;
    if (p > 0.0) u = limits.max_position > 0.0 ? p / limits.max_position : INFINITY;
    if (p < 0.0) u = limits.min_position < 0.0 ? p / limits.min_position : INFINITY;
    if (std::isnan(p)) u = INFINITY;  // a NaN position is outside any workspace
    use = std::max(use, u);
  }
  return use;
}

std::array<double, kAxes> workspace_use(std::span<const PlatformCommand> commands,
                                        const PlatformLimits& limits) {
  std::array<double, kAxes> use{};
  for (int a = 0; a < kAxes; ++a) {
    const auto axis = static_cast<std::size_t>(a);
    for (const PlatformCommand& c : commands) {
      const double p = c.axes[axis].position;
      use[axis] =
          std::max(use[axis], workspace_use(std::span<const double>(&p, 1), limits.axes[axis]));
    }
  }
  return use;
}

Spread spread(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(
                                        std::floor(q * static_cast<double>(v.size() - 1) + 0.5)))];
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

}  // namespace mpcue
