#pragma once
// What a run leaves behind: trajectory.csv, metrics.json and the configuration it used
// (docs/outputs.md); its figures and report.html are drawn from these files by the Python
// package mpcue.report (python/mpcue/report/). The metrics themselves: evaluation/run_metrics.hpp,
// computed for a run by evaluate_run (run/run_evaluation.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "mpcue/evaluation/run_metrics.hpp"
#include "mpcue/logs/csv_table.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {

/// trajectory.csv's table: one row per tick (docs/outputs.md gives the columns).
[[nodiscard]] CsvTable trajectory_table(const RunResult& run);
/// metrics.json text.
[[nodiscard]] std::string metrics_json(const RunResult& run, const RunMetrics& metrics);
/// Writes DIR/trajectory.csv, DIR/metrics.json, DIR/config.toml (the run's configuration, as
/// --config reads it) and DIR/platform.toml (as --platform reads it). Creates DIR. Throws
/// InputError.
void write_run_outputs(const RunResult& run, const RunMetrics& metrics,
                       const std::filesystem::path& dir);

}  // namespace mpcue
