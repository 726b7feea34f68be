#include "mpcue/report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bound_json.hpp"
#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/logs/csv_table.hpp"
#include "mpcue/logs/file_io.hpp"
#include "mpcue/logs/input_error.hpp"

namespace mpcue {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

std::string metrics_json(const RunResult& run, const RunMetrics& m) {
  nlohmann::ordered_json j;
  j["drive"] = run.drive_name;
  j["algorithm"] = run.settings.algorithm;
  j["preprocess"] = std::string(to_string(run.settings.config.preprocessing.mode));
  j["platform"] = run.settings.platform.name;
  j["sample_time_s"] = run.settings.config.sample_time;
  j["samples"] = m.samples;
  for (int c = 0; c < kChannels; ++c) {
    const ChannelMetrics& cm = m.channels[static_cast<std::size_t>(c)];
    // Not found or undefined is null (with a *_found flag for delays), never a number that
    // could be read as measured (the search bound, or the 0 of a constant series).
    const auto unless = [](bool valid, double v) { return valid ? number(v) : nlohmann::json(); };
    j["channels"][kChannelNames[static_cast<std::size_t>(c)]] = {
        {"rmse", number(cm.rmse)},
        {"correlation", unless(cm.correlation_defined, cm.correlation)},
        {"delay_s", unless(cm.delay_found, cm.delay_s)},
        {"delay_found", cm.delay_found},
        {"peak_error", number(cm.peak_error)},
        {"reference_rmse", number(cm.reference_rmse)},
        {"reference_correlation",
         unless(cm.reference_correlation_defined, cm.reference_correlation)},
        {"reference_delay_s", unless(cm.reference_delay_found, cm.reference_delay_s)},
        {"reference_delay_found", cm.reference_delay_found},
        {"false_cue_share", number(cm.false_cue_share)},
        {"spurious_cue_share", number(cm.spurious_cue_share)}};
  }
  for (int a = 0; a < kAxes; ++a) {
    j["workspace_use"][kAxisNames[static_cast<std::size_t>(a)]] =
        number(m.workspace_use[static_cast<std::size_t>(a)]);
    j["limit_hits_per_axis"][kAxisNames[static_cast<std::size_t>(a)]] =
        m.limit_hits.axis_ticks[static_cast<std::size_t>(a)];
  }
  j["limit_hits"] = m.limit_hits.ticks;
  j["limit_hit_episodes"] = m.limit_hits.episodes;
  j["limit_violations"] = m.limit_violations;
  j["non_finite_commands"] = m.non_finite_commands;
  j["oversteer"] = {{"threshold_m_s2", m.oversteer.threshold},
                    {"events", m.oversteer.events},
                    {"window_s", m.oversteer.window_s},
                    {"platform_fy_vs_direct_lateral_correlation",
                     number(m.oversteer.platform_fy_vs_direct_lateral_correlation)},
                    {"platform_yaw_rate_vs_side_slip_rate_correlation",
                     number(m.oversteer.platform_yaw_rate_vs_side_slip_rate_correlation)}};
  nlohmann::ordered_json by_column = nlohmann::ordered_json::object();
  for (const NonFiniteColumn& c : run.non_finite_columns) by_column[c.name] = c.count;
  j["input"] = {{"dropped_samples", run.dropped_samples},
                {"repeated_time_samples", run.repeated_time_samples},
                {"non_finite_time_samples", run.non_finite_time_samples},
                {"resampled", run.resampled},
                {"anti_alias_filtered", run.decimated},
                {"non_finite_in_log", by_column},
                {"non_finite_values", m.input.non_finite_values},
                {"clamped_values", m.input.clamped_values},
                {"slew_limited_values", m.input.slew_limited_values}};
  if (m.hexapod) {
    const HexapodGeometry& g = *run.settings.hexapod;
    nlohmann::ordered_json a;
    a["limit_hits"] = m.actuator_hits.ticks;
    a["limit_hit_episodes"] = m.actuator_hits.episodes;
    for (int i = 0; i < kLegs; ++i) {
      const std::string leg = fmt::format("leg_{}", i + 1);
      a["limit_hits_per_leg"][leg] = m.actuator_hits.leg_ticks[i];
      a["length_min_m"][leg] = number(m.leg_min[i]);
      a["length_max_m"][leg] = number(m.leg_max[i]);
      a["stroke_m"][leg] = {g.actuators[i].min_length, g.actuators[i].max_length};
    }
    a["invalid_ticks"] = m.actuator_hits.invalid_ticks;
    a["forward_kinematics_failures"] = m.actuator_hits.forward_kinematics_failures;
    a["violations"] = m.actuator_violations;
    j["actuators"] = a;
  }
  if (run.solver.used) {
    const SolverRecord& sr = run.solver;
    std::vector<double> iterations(sr.qp_iterations.begin(), sr.qp_iterations.end());
    std::vector<double> us;
    us.reserve(sr.tick_solve_time_s.size());
    for (double s : sr.tick_solve_time_s) us.push_back(1e6 * s);
    const Spread it = spread(iterations);
    const Spread t = spread(us);
    j["solver"] = {
        {"fallbacks", sr.counters.fallbacks},
        {"braking_fallbacks", sr.counters.braking_fallbacks},
        {"relaxed_solves", sr.counters.relaxed_solves},
        {"guessed_ticks", sr.counters.guessed_ticks},
        {"iteration_limit_hits", sr.counters.iteration_limit_hits},
        {"time_limit_hits", sr.counters.time_limit_hits},
        {"qps", sr.qp_iterations.size()},
        {"iterations", {{"median", it.median}, {"max", it.max}}},
        {"solve_time_us", {{"median", t.median}, {"p99", t.p99}, {"max", t.max}}},
        {"dumped_qps", sr.dumped_qps},
        {"horizon", mpc_stage_layout(run.settings.config.mpc, run.settings.config.sample_time)
                        .horizon_periods},
        {"prediction", std::string(to_string(run.settings.config.mpc.prediction))},
        {"method", run.settings.config.mpc.solver}};
    // What the plan stayed inside: a hexapod's linearised legs, or the Cartesian box.
    const bool legs = run.settings.hexapod && run.settings.config.mpc.workspace == "legs";
    j["solver"]["workspace"] = legs ? "legs" : "box";
    if (legs) {
      j["solver"]["leg_relinearisations"] = sr.counters.leg_relinearisations;
      const MpcCounters::LegLinearisation& e = sr.counters.leg_linearisation;
      j["solver"]["leg_linearisation_error_m"] = {
          {"rms", e.samples > 0 ? std::sqrt(e.squared_sum / static_cast<double>(e.samples)) : 0.0},
          {"max", e.max},
          {"samples", e.samples}};
    }
  }
  if (!run.settings.lap_memory.empty())
    j["lap_memory"] = {{"file", run.settings.lap_memory},
                       {"loaded", run.lap_memory_loaded},
                       {"saved", run.lap_memory_saved}};
  if (m.bound) j["bound"] = detail::bound_object(*m.bound, true);
  return j.dump(2) + "\n";
}

CsvTable trajectory_table(const RunResult& run) {
  std::vector<std::string> names{"t"};
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}_velocity", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}_acceleration", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("desired_{}", a));
  names.insert(names.end(),
               {"limited", "vehicle_v_x", "vehicle_v_y", "vehicle_side_slip_angle",
                "vehicle_side_slip_rate", "vehicle_course_rate",
                "vehicle_direct_lateral_acceleration", "vehicle_centrifugal_acceleration",
                "cued_direct_lateral_acceleration", "cued_side_slip_rate"});
  for (const char* c : kChannelNames)
    for (const char* kind : {"vehicle", "reference", "platform", "perceived_vehicle",
                             "perceived_reference", "perceived_platform"})
      names.push_back(fmt::format("{}_{}", kind, c));
  const bool hexapod = run.settings.hexapod.has_value();
  if (hexapod) {
    for (int i = 0; i < kLegs; ++i) names.push_back(fmt::format("leg_{}", i + 1));
    for (int i = 0; i < kLegs; ++i) names.push_back(fmt::format("leg_{}_velocity", i + 1));
    names.push_back("actuator_limited");
  }
  CsvTable table(names);
  std::vector<double> row;
  for (const TickRecord& t : run.ticks) {
    row.clear();
    row.push_back(t.input.t);
    for (const AxisState& a : t.platform.axes) row.push_back(a.position);
    for (const AxisState& a : t.platform.axes) row.push_back(a.velocity);
    for (const AxisState& a : t.platform.axes) row.push_back(a.acceleration);
    for (const AxisState& a : t.chain.desired.axes) row.push_back(a.position);
    row.push_back(t.chain.limited ? 1.0 : 0.0);
    row.push_back(t.chain.vehicle.velocity.x());
    row.push_back(t.chain.vehicle.velocity.y());
    row.push_back(t.side_slip.side_slip_angle);
    row.push_back(t.side_slip.side_slip_rate);
    row.push_back(t.side_slip.course_rate);
    row.push_back(t.side_slip.direct_lateral_acceleration);
    row.push_back(t.side_slip.centrifugal_acceleration);
    row.push_back(t.cued_side_slip.direct_lateral_acceleration);
    row.push_back(t.cued_side_slip.side_slip_rate);
    for (int c = 0; c < kChannels; ++c) {
      row.push_back(channel(t.vehicle_at_head, c));
      row.push_back(channel(t.chain.reference, c));
      row.push_back(channel(t.platform_at_head, c));
      row.push_back(channel(t.perceived_vehicle, c));
      row.push_back(channel(t.perceived_reference, c));
      row.push_back(channel(t.perceived_platform, c));
    }
    if (hexapod) {
      for (const LegState& l : t.legs) row.push_back(l.length);
      for (const LegState& l : t.legs) row.push_back(l.velocity);
      row.push_back(t.actuator_limited ? 1.0 : 0.0);
    }
    table.add_row(row);
  }
  return table;
}

void write_run_outputs(const RunResult& run, const RunMetrics& metrics,
                       const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  write_csv(trajectory_table(run), dir / "trajectory.csv");
  detail::write_file(dir / "metrics.json", metrics_json(run, metrics));
  // The configuration the run used, in the form --config and --platform read, so that the run
  // can be repeated and its report (report.html) can show it.
  detail::write_file(dir / "config.toml", to_toml(run.settings.config));
  detail::write_file(dir / "platform.toml", platform_to_toml(PlatformDescription{
                                                run.settings.platform, run.settings.hexapod}));
}

}  // namespace mpcue
