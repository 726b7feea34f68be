#include "mpcue/run/run_bound.hpp"

#include <cmath>
#include <stdexcept>

namespace mpcue {
namespace {

double channel(const PerceivedMotion& m, int c) {
  return c < 3 ? m.specific_force[c] : m.angular_velocity[c - 3];
}

double rms_over(const std::vector<double>& x, std::size_t first, std::size_t end) {
  double sum = 0.0;
  for (std::size_t k = first; k < end; ++k) sum += x[k] * x[k];
  return end > first ? std::sqrt(sum / static_cast<double>(end - first)) : 0.0;
}

}  // namespace

BoundSettings bound_settings(const RunSettings& settings) {
  BoundSettings s;
  s.sample_time = settings.config.sample_time;
  s.platform = settings.platform;
  s.mpc = settings.config.mpc;
  s.vestibular = VestibularParameters::from_name(settings.config.evaluation.vestibular_model);
  return s;
}

std::array<PerceivedSeries, kBoundTargets> bound_targets(const RunResult& run) {
  std::array<PerceivedSeries, kBoundTargets> t;
  for (int c = 0; c < kBoundChannels; ++c) {
    auto& tracking = t[0][static_cast<std::size_t>(c)];
    auto& fidelity = t[1][static_cast<std::size_t>(c)];
    tracking.reserve(run.ticks.size());
    fidelity.reserve(run.ticks.size());
    for (const TickRecord& r : run.ticks) {
      tracking.push_back(channel(r.perceived_reference, c));
      fidelity.push_back(channel(r.perceived_vehicle, c));
    }
  }
  return t;
}

AchievableBound drive_bound(const RunResult& run, const BoundProgress& progress,
                            std::span<const double> trade_off_weights) {
  BoundSettings settings = bound_settings(run.settings);
  settings.trade_off_weights.assign(trade_off_weights.begin(), trade_off_weights.end());
  return achievable_bound(bound_targets(run), settings, run.settings.hexapod, progress);
}

RunBound run_bound(const RunResult& run, const BoundProgress& progress) {
  return run_bound(run, drive_bound(run, progress));
}

RunBound run_bound(const RunResult& run, const AchievableBound& bound) {
  RunBound out;
  out.bound = bound;
  const auto targets = bound_targets(run);
  if (bound.joint[0].size() != run.ticks.size())
    throw std::invalid_argument("bound: computed for a drive of another length");
  std::vector<PlatformCommand> motion;
  std::vector<VehicleSample> samples;
  motion.reserve(run.ticks.size());
  samples.reserve(run.ticks.size());
  for (const TickRecord& r : run.ticks) {
    motion.push_back(r.platform);
    samples.push_back(r.input);
  }
  const TrackPreviewSettings& memory = run.settings.config.mpc.track_preview;
  const std::vector<Lap> laps = split_laps(samples, {memory.close_radius, memory.min_lap_length});
  const bool per_lap = laps.size() > 1;
  if (per_lap) {
    double after_first = 0.0;
    for (const Lap& l : laps) {
      out.laps.push_back({l, {}});
      if (&l != &laps.front()) after_first += l.length;
    }
    // Not for the last second of a one-lap log (a TORCS log ends past its grid point): the
    // figure from lap 2 needs at least min_lap_length driven after lap 1.
    if (after_first >= memory.min_lap_length)
      out.from_second_lap = PartGaps{{laps[1].first, run.ticks.size(), false, after_first}, {}};
  }
  for (int t = 0; t < kBoundTargets; ++t)
    for (int c = 0; c < kBoundChannels; ++c) {
      const auto ti = static_cast<std::size_t>(t), ci = static_cast<std::size_t>(c);
      const ChannelBound& b = bound.channels[ti][ci];
      ChannelGap& g = out.gaps[ti][ci];
      g.bound_rmse = b.bound_rmse;
      g.nothing_rmse = b.nothing_rmse;
      const std::vector<double> run_errors =
          linear_model_errors(c, motion, targets[ti][ci], bound.settings);
      g.run_rmse = rms_over(run_errors, 0, run_errors.size());
      g.gap_closed = gap_closed(g.nothing_rmse, g.bound_rmse, g.run_rmse);
      g.joint_rmse = bound.joint_rmse[ti][ci];
      if (!per_lap) continue;
      // Each part's RMSEs of the whole drive's error series: the states at a lap's first tick
      // are where the drive left them, as the driver felt it.
      const std::vector<double> bound_errors =
          linear_model_errors(c, b.trajectory, targets[ti][ci], bound.settings);
      const auto measure = [&](PartGaps& part) {
        ChannelGap& pg = part.gaps[ti][ci];
        const Lap& s = part.span;
        pg.bound_rmse = rms_over(bound_errors, s.first, s.end);
        pg.nothing_rmse = rms_over(targets[ti][ci], s.first, s.end);
        pg.run_rmse = rms_over(run_errors, s.first, s.end);
        pg.gap_closed = gap_closed(pg.nothing_rmse, pg.bound_rmse, pg.run_rmse);
        pg.joint_rmse = std::nan("");
      };
      for (PartGaps& part : out.laps) measure(part);
      if (out.from_second_lap) measure(*out.from_second_lap);
    }
  return out;
}

}  // namespace mpcue
