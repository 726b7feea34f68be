#pragma once
// The results table `mpcue run` prints: one line per run (tracking, oversteer, limiter hits),
// then the actuators' and the solver's figures where they apply.

#include <ostream>
#include <string>
#include <vector>

#include "mpcue/evaluation/run_metrics.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {

/// A run's name in the table and its output folder: "<algorithm>-<pre-processing mode>".
[[nodiscard]] std::string variant_name(const std::string& algorithm, PreprocessingMode mode);

/// The table of `runs` (with their `metrics`, same order) to `out`.
void print_results_table(std::ostream& out, const std::vector<RunResult>& runs,
                         const std::vector<RunMetrics>& metrics);

}  // namespace mpcue
