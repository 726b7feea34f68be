#include "mpcue/run/run_evaluation.hpp"

#include <vector>

namespace mpcue {
namespace {

template <typename T>
std::vector<T> gather(const RunResult& run, T TickRecord::*member) {
  std::vector<T> out;
  out.reserve(run.ticks.size());
  for (const TickRecord& t : run.ticks) out.push_back(t.*member);
  return out;
}

}  // namespace

EvaluationPerception evaluation_perception(const RunConfiguration& config) {
  return EvaluationPerception(VestibularParameters::from_name(config.evaluation.vestibular_model),
                              config.evaluation.head_offset, config.sample_time);
}

MetricsSettings metrics_settings(const RunConfiguration& config) {
  MetricsSettings s;
  s.sample_time = config.sample_time;
  s.thresholds = VestibularParameters::from_name(config.evaluation.vestibular_model).thresholds;
  s.max_delay_s = config.evaluation.max_delay_s;
  s.oversteer_threshold = config.evaluation.oversteer_threshold;
  return s;
}

RunMetrics evaluate_run(const RunResult& run) {
  const auto perceived_vehicle = gather(run, &TickRecord::perceived_vehicle);
  const auto perceived_reference = gather(run, &TickRecord::perceived_reference);
  const auto perceived_platform = gather(run, &TickRecord::perceived_platform);
  const auto platform_at_head = gather(run, &TickRecord::platform_at_head);
  const auto platform = gather(run, &TickRecord::platform);
  const auto side_slip = gather(run, &TickRecord::side_slip);
  const bool hexapod = run.settings.hexapod.has_value();
  const auto legs = hexapod ? gather(run, &TickRecord::legs) : std::vector<LegStates>{};
  RunSeries series;
  series.perceived_vehicle = perceived_vehicle;
  series.perceived_reference = perceived_reference;
  series.perceived_platform = perceived_platform;
  series.platform_at_head = platform_at_head;
  series.platform = platform;
  series.side_slip = side_slip;
  series.hexapod = hexapod;
  series.legs = legs;

  RunMetrics m =
      evaluate_series(series, run.settings.platform, metrics_settings(run.settings.config));
  m.limit_hits = run.limit_hits;
  m.limit_violations = run.limit_violations;
  m.non_finite_commands = run.non_finite_commands;
  m.input = run.input_counters;
  if (hexapod) {
    m.actuator_hits = run.actuator_hits;
    m.actuator_violations = run.actuator_violations;
  }
  return m;
}

}  // namespace mpcue
