#include "mpcue/report/results_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

namespace mpcue {

std::string variant_name(const std::string& algorithm, PreprocessingMode mode) {
  return fmt::format("{}-{}", algorithm, to_string(mode));
}

void print_results_table(std::ostream& out, const std::vector<RunResult>& runs,
                         const std::vector<RunMetrics>& metrics) {
  out << fmt::format("\n{:<22}{:>12}{:>12}{:>12}{:>12}{:>12}{:>12}{:>8}{:>8}\n", "run", "f_y rmse",
                     "f_y corr", "r rmse", "r corr", "f_y~vy'", "f_x rmse", "hits", "viol.");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunMetrics& m = metrics[i];
    const ChannelMetrics& fy = m.channels[1];
    const ChannelMetrics& wz = m.channels[5];
    const ChannelMetrics& fx = m.channels[0];
    out << fmt::format(
        "{:<22}{:>12.4f}{:>12.3f}{:>12.4f}{:>12.3f}{:>12.3f}{:>12.4f}{:>8}{:>8}\n",
        variant_name(runs[i].settings.algorithm, runs[i].settings.config.preprocessing.mode),
        fy.reference_rmse, fy.reference_correlation, wz.reference_rmse, wz.reference_correlation,
        m.oversteer.platform_fy_vs_direct_lateral_correlation, fx.reference_rmse,
        m.limit_hits.ticks, m.limit_violations);
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunMetrics& m = metrics[i];
    if (!m.hexapod) continue;
    const double lo = *std::min_element(m.leg_min.begin(), m.leg_min.end());
    const double hi = *std::max_element(m.leg_max.begin(), m.leg_max.end());
    const HexapodGeometry& g = *runs[i].settings.hexapod;
    out << fmt::format(
        "{:<22}actuators: legs {:.4f}-{:.4f} m (stroke {:.3f}-{:.3f} m), {} envelope hits, {} "
        "violations\n",
        variant_name(runs[i].settings.algorithm, runs[i].settings.config.preprocessing.mode), lo,
        hi, g.actuators[0].min_length, g.actuators[0].max_length, m.actuator_hits.ticks,
        m.actuator_violations);
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const SolverRecord& sr = runs[i].solver;
    if (!sr.used) continue;
    std::vector<double> us;
    for (double t : sr.tick_solve_time_s) us.push_back(1e6 * t);
    const Spread t = spread(us);
    out << fmt::format(
        "{:<22}solver: tick median {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} fallbacks, {} "
        "iteration-limit hits\n",
        variant_name(runs[i].settings.algorithm, runs[i].settings.config.preprocessing.mode),
        t.median, t.p99, t.max, sr.counters.fallbacks, sr.counters.iteration_limit_hits);
  }
  out << "\nrmse/corr: platform perceived vs perceived pre-processed reference (tracking);\n"
         "f_y~vy': correlation of platform f_y with the vehicle's direct lateral acceleration\n"
         "in the oversteer windows; hits: final-limiter interventions; viol.: samples outside\n"
         "the limits (always 0).\n";
}

}  // namespace mpcue
