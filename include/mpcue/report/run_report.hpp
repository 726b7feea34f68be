#pragma once
// What a run leaves behind: trajectory.csv, metrics.json and plots in the style of the paper's
// Figs. 5-7 (docs/outputs.md). The metrics themselves: evaluation/run_metrics.hpp, computed for a
// run by evaluate_run (run/run_evaluation.hpp).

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
