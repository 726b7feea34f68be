#include "mpcue/run/drive.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "mpcue/logs/input_error.hpp"
#include "mpcue/vehicle/anti_alias_decimator.hpp"
#include "mpcue/vehicle/scenarios.hpp"

namespace mpcue {
namespace {

VehicleSample interpolate(const VehicleSample& a, const VehicleSample& b, double t) {
  const double w = (t - a.t) / (b.t - a.t);
  VehicleSample s = a;  // flags from the earlier sample
  s.t = t;
  s.specific_force = (1.0 - w) * a.specific_force + w * b.specific_force;
  s.angular_velocity = (1.0 - w) * a.angular_velocity + w * b.angular_velocity;
  s.velocity = (1.0 - w) * a.velocity + w * b.velocity;
  s.angular_acceleration = (1.0 - w) * a.angular_acceleration + w * b.angular_acceleration;
  s.attitude = (1.0 - w) * a.attitude + w * b.attitude;  // angles close together between samples
  // Position and distances where both samples have them; a lap distance that goes back between
  // the two (the start/finish line) keeps the earlier sample's rather than run backwards.
  if (a.has_position && b.has_position) s.position = (1.0 - w) * a.position + w * b.position;
  if (a.has_lap_distance && b.has_lap_distance && b.lap_distance >= a.lap_distance) {
    s.lap_distance = (1.0 - w) * a.lap_distance + w * b.lap_distance;
  }
  if (a.has_distance_travelled && b.has_distance_travelled) {
    s.distance_travelled = (1.0 - w) * a.distance_travelled + w * b.distance_travelled;
  }
  return s;
}

// Names a sample in error messages: the file's line where known.
class SamplePlace {
 public:
  SamplePlace(const std::string& name, const DriveSource& source) : name_(name), source_(source) {}

  // "log.csv:17", "log.csv: sample 17" or "drive 'x': sample 17".
  [[nodiscard]] std::string prefix(std::size_t i) const {
    if (!source_.lines.empty()) return fmt::format("{}:{}", source_.file, source_.lines[i]);
    return fmt::format("{}: sample {}", whole(), i + 1);
  }
  // "line 17" or "sample 17".
  [[nodiscard]] std::string place(std::size_t i) const {
    if (!source_.lines.empty()) return fmt::format("line {}", source_.lines[i]);
    return fmt::format("sample {}", i + 1);
  }
  [[nodiscard]] std::string whole() const {
    return source_.file.empty() ? fmt::format("drive '{}'", name_) : std::string(source_.file);
  }

 private:
  const std::string& name_;
  const DriveSource& source_;
};

double median_step(const std::vector<VehicleSample>& samples) {
  std::vector<double> steps;
  steps.reserve(samples.size() - 1);
  for (std::size_t i = 1; i < samples.size(); ++i) steps.push_back(samples[i].t - samples[i - 1].t);
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

}  // namespace

Drive make_drive(std::string name, const std::vector<VehicleSample>& samples, double sample_time,
                 double max_gap, const DriveSource& source) {
  if (!(std::isfinite(sample_time) && sample_time > 0.0))
    throw std::invalid_argument("make_drive: the sample time must be finite and > 0 s");
  if (!(std::isfinite(max_gap) && max_gap > 0.0))
    throw std::invalid_argument("make_drive: max_gap must be finite and > 0 s");
  if (!source.lines.empty() && source.lines.size() != samples.size())
    throw std::invalid_argument("make_drive: one line number per sample");
  Drive d;
  d.name = std::move(name);
  d.source_samples = samples.size();
  const SamplePlace where(d.name, source);
  std::vector<VehicleSample> kept;
  std::vector<std::size_t> origin;  // index in `samples` of each kept sample
  kept.reserve(samples.size());
  origin.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const VehicleSample& s = samples[i];
    if (!std::isfinite(s.t)) {
      ++d.non_finite_time_samples;
      continue;
    }
    if (!kept.empty()) {
      const double previous = kept.back().t;
      // Time going back means two recordings, or a restart, in one file: which part is meant
      // cannot be guessed, so the operator is told where, rather than losing data silently.
      if (s.t < previous) {
        throw InputError(fmt::format(
            "{}: time goes backwards, t = {} s after t = {} s on {} (time stamps must not "
            "decrease)",
            where.prefix(i), s.t, previous, where.place(origin.back())));
      }
      if (s.t == previous) {  // keep the last of a run of equal stamps (the settled state)
        ++d.repeated_time_samples;
        kept.back() = s;
        origin.back() = i;
        continue;
      }
      // Interpolating across a long gap would invent motion, and the grid would grow without
      // bound (a 1e7 s gap is 1e9 control periods).
      if (s.t - previous > max_gap) {
        throw InputError(fmt::format(
            "{}: time jumps {:.6g} s, from t = {} s on {} to t = {} s: longer than [input] "
            "max_gap = {} s",
            where.prefix(i), s.t - previous, previous, where.place(origin.back()), s.t, max_gap));
      }
    }
    kept.push_back(s);
    origin.push_back(i);
  }
  d.dropped_samples = d.repeated_time_samples + d.non_finite_time_samples;
  const double span = kept.empty() ? 0.0 : kept.back().t - kept.front().t;
  if (kept.size() < 2 || span < sample_time) {
    throw InputError(fmt::format(
        "{}: {} sample(s) with increasing finite time, spanning {:.6g} s; at least one control "
        "period ({} s) is needed",
        where.whole(), kept.size(), span, sample_time));
  }
  const double t0 = kept.front().t;
  for (VehicleSample& s : kept) s.t -= t0;

  // Already on the grid (every step within 1 % of the control period)?
  bool uniform = true;
  for (std::size_t i = 1; i < kept.size() && uniform; ++i) {
    const double step = kept[i].t - kept[i - 1].t;
    uniform = std::abs(step - sample_time) <= 0.01 * sample_time;
  }
  if (uniform) {
    for (std::size_t i = 0; i < kept.size(); ++i) kept[i].t = static_cast<double>(i) * sample_time;
    d.samples = std::move(kept);
    return d;
  }
  d.resampled = true;
  const auto n = static_cast<std::size_t>(std::floor(kept.back().t / sample_time)) + 1;
  d.samples.reserve(n);
  if (median_step(kept) < 0.99 * sample_time) {
    // Faster than the control rate: the samples of each period (t_k - T, t_k] through the
    // anti-alias filter, as the live server does with the packets between two ticks.
    d.decimated = true;
    AntiAliasDecimator decimator;
    std::size_t j = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * sample_time;
      const double period_end = t + 1e-6 * sample_time;  // a stamp on the grid belongs to it
      while (j < kept.size() && kept[j].t <= period_end) decimator.add(kept[j++]);
      VehicleSample s;
      if (decimator.take(s)) {
        s.t = t;
      } else {  // a period without a sample (a short gap): interpolate across it
        const std::size_t b = std::min(j, kept.size() - 1);
        s = interpolate(kept[b - 1], kept[b], std::min(t, kept[b].t));
      }
      d.samples.push_back(s);
    }
    return d;
  }
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * sample_time;
    while (j + 2 < kept.size() && kept[j + 1].t <= t) ++j;
    d.samples.push_back(interpolate(kept[j], kept[j + 1], std::min(t, kept[j + 1].t)));
  }
  return d;
}

Drive load_scenario_drive(const std::string& scenario, double sample_time) {
  return make_drive(scenario, run_scenario(scenario, sample_time), sample_time);
}

Drive load_log_drive(const std::string& path, double sample_time, double max_gap) {
  const VehicleLog log = read_vehicle_log(path);
  check_channel_coverage(log, path);
  Drive d = make_drive(std::filesystem::path(path).stem().string(), log.samples, sample_time,
                       max_gap, DriveSource{path, log.line_numbers});
  d.non_finite_columns = log.non_finite_columns;
  return d;
}

}  // namespace mpcue
