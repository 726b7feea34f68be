#include "mpcue/run/run_bound.hpp"

#include <stdexcept>

namespace mpcue {
namespace {

double channel(const PerceivedMotion& m, int c) {
  return c < 3 ? m.specific_force[c] : m.angular_velocity[c - 3];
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

AchievableBound drive_bound(const RunResult& run, const BoundProgress& progress) {
  return achievable_bound(bound_targets(run), bound_settings(run.settings), run.settings.hexapod,
                          progress);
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
  motion.reserve(run.ticks.size());
  for (const TickRecord& r : run.ticks) motion.push_back(r.platform);
  for (int t = 0; t < kBoundTargets; ++t)
    for (int c = 0; c < kBoundChannels; ++c) {
      const auto ti = static_cast<std::size_t>(t), ci = static_cast<std::size_t>(c);
      const ChannelBound& b = bound.channels[ti][ci];
      ChannelGap& g = out.gaps[ti][ci];
      g.bound_rmse = b.bound_rmse;
      g.nothing_rmse = b.nothing_rmse;
      g.run_rmse = linear_model_rmse(c, motion, targets[ti][ci], bound.settings);
      g.gap_closed = gap_closed(g.nothing_rmse, g.bound_rmse, g.run_rmse);
      g.joint_rmse = bound.joint_rmse[ti][ci];
    }
  return out;
}

}  // namespace mpcue
