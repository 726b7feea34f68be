#pragma once
// A recorded run's metrics: its per-tick series and counters handed to the evaluation
// (evaluation/run_metrics.hpp), judged with the run's [evaluation] settings.

#include "mpcue/config/configuration.hpp"
#include "mpcue/evaluation/run_metrics.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {

/// The vestibular model, head position and sample time of the configuration's [evaluation]:
/// what run_offline perceives a run with. Throws std::invalid_argument for an unknown model.
[[nodiscard]] EvaluationPerception evaluation_perception(const RunConfiguration& config);
/// The metrics' settings of the configuration's [evaluation].
[[nodiscard]] MetricsSettings metrics_settings(const RunConfiguration& config);

[[nodiscard]] RunMetrics evaluate_run(const RunResult& run);

}  // namespace mpcue
