#include "mpcue/report/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bound_json.hpp"
#include "mpcue/logs/csv_table.hpp"
#include "mpcue/logs/input_error.hpp"

namespace mpcue {
namespace {

// Channel c (0..5: f_x, f_y, f_z, omega_x, omega_y, omega_z) of a head-motion-like pair.
template <typename Motion>
double channel(const Motion& m, int c) {
  return c < 3 ? m.specific_force[c] : m.angular_velocity[c - 3];
}

std::vector<double> series(const RunResult& run, auto&& get) {
  std::vector<double> out;
  out.reserve(run.ticks.size());
  for (const TickRecord& t : run.ticks) out.push_back(get(t));
  return out;
}

double threshold(const VestibularParameters& v, int c) {
  return c < 3 ? v.thresholds.specific_force[c] : v.thresholds.angular_velocity[c - 3];
}

OversteerMetrics oversteer_metrics(const RunResult& run) {
  OversteerMetrics m;
  m.threshold = run.settings.config.evaluation.oversteer_threshold;
  const std::size_t n = run.ticks.size();
  const double dt = run.settings.config.sample_time;
  // Windows: |v_y'| above the threshold (at cueing speed), widened by 0.2 s on each side.
  std::vector<char> in(n, 0);
  const auto widen = static_cast<std::ptrdiff_t>(std::lround(0.2 / dt));
  for (std::size_t i = 0; i < n; ++i) {
    const SideSlipSignals& s = run.ticks[i].side_slip;
    if (s.weight > 0.5 && std::abs(s.direct_lateral_acceleration) > m.threshold) {
      const auto lo = std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(i) - widen);
      const auto hi = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(n) - 1,
                                               static_cast<std::ptrdiff_t>(i) + widen);
      for (auto j = lo; j <= hi; ++j) in[static_cast<std::size_t>(j)] = 1;
    }
  }
  std::vector<double> platform_fy, direct, platform_r, beta_rate;
  for (std::size_t i = 0; i < n; ++i) {
    if (!in[i]) continue;
    if (i == 0 || !in[i - 1]) ++m.events;
    const TickRecord& t = run.ticks[i];
    platform_fy.push_back(t.platform_at_head.specific_force.y());
    direct.push_back(t.side_slip.direct_lateral_acceleration);
    platform_r.push_back(t.platform_at_head.angular_velocity.z());
    beta_rate.push_back(t.side_slip.side_slip_rate);
  }
  m.window_s = static_cast<double>(platform_fy.size()) * dt;
  if (platform_fy.size() < 3) {
    m.platform_fy_vs_direct_lateral_correlation = NAN;
    m.platform_yaw_rate_vs_side_slip_rate_correlation = NAN;
    return m;
  }
  m.platform_fy_vs_direct_lateral_correlation =
      is_constant_series(platform_fy) || is_constant_series(direct)
          ? NAN
          : pearson_correlation(platform_fy, direct);
  // The side-slip feature subtracts beta' from the yaw rate reference (eq. 14): look at -beta'.
  for (double& b : beta_rate) b = -b;
  m.platform_yaw_rate_vs_side_slip_rate_correlation =
      is_constant_series(platform_r) || is_constant_series(beta_rate)
          ? NAN
          : pearson_correlation(platform_r, beta_rate);
  return m;
}

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

RunMetrics evaluate_run(const RunResult& run) {
  RunMetrics m;
  const RunConfiguration& cfg = run.settings.config;
  const VestibularParameters vestibular =
      VestibularParameters::from_name(cfg.evaluation.vestibular_model);
  for (int c = 0; c < 6; ++c) {
    const auto vehicle =
        series(run, [c](const TickRecord& t) { return channel(t.perceived_vehicle, c); });
    const auto reference =
        series(run, [c](const TickRecord& t) { return channel(t.perceived_reference, c); });
    const auto platform =
        series(run, [c](const TickRecord& t) { return channel(t.perceived_platform, c); });
    ChannelMetrics& cm = m.channels[static_cast<std::size_t>(c)];
    cm = channel_metrics(vehicle, reference, platform, threshold(vestibular, c), cfg.sample_time,
                         cfg.evaluation.max_delay_s);
    // The false-cue share is judged against what the algorithm was asked to reproduce.
    cm.false_cue_share = false_cue_share(platform, reference, threshold(vestibular, c));
  }
  std::vector<PlatformCommand> commands;
  commands.reserve(run.ticks.size());
  for (const TickRecord& t : run.ticks) commands.push_back(t.platform);
  m.workspace_use = workspace_use(commands, run.settings.platform);
  m.limit_hits = run.limit_hits;
  m.limit_violations = run.limit_violations;
  m.non_finite_commands = run.non_finite_commands;
  m.samples = run.ticks.size();
  m.oversteer = oversteer_metrics(run);
  m.input = run.input_counters;
  m.hexapod = run.settings.hexapod.has_value();
  if (m.hexapod) {
    m.actuator_hits = run.actuator_hits;
    m.actuator_violations = run.actuator_violations;
    m.leg_min.fill(INFINITY);
    m.leg_max.fill(-INFINITY);
    for (const TickRecord& t : run.ticks)
      for (int i = 0; i < kLegs; ++i) {
        m.leg_min[i] = std::min(m.leg_min[i], t.legs[i].length);
        m.leg_max[i] = std::max(m.leg_max[i], t.legs[i].length);
      }
  }
  return m;
}

std::string metrics_json(const RunResult& run, const RunMetrics& m) {
  nlohmann::ordered_json j;
  j["drive"] = run.drive_name;
  j["algorithm"] = run.settings.algorithm;
  j["preprocess"] = std::string(to_string(run.settings.config.preprocessing.mode));
  j["platform"] = run.settings.platform.name;
  j["sample_time_s"] = run.settings.config.sample_time;
  j["samples"] = m.samples;
  for (int c = 0; c < 6; ++c) {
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
        {"iteration_limit_hits", sr.counters.iteration_limit_hits},
        {"time_limit_hits", sr.counters.time_limit_hits},
        {"qps", sr.qp_iterations.size()},
        {"iterations", {{"median", it.median}, {"max", it.max}}},
        {"solve_time_us", {{"median", t.median}, {"p99", t.p99}, {"max", t.max}}},
        {"dumped_qps", sr.dumped_qps},
        {"horizon", mpc_stage_layout(run.settings.config.mpc, run.settings.config.sample_time)
                        .horizon_periods},
        {"prediction", std::string(to_string(run.settings.config.mpc.prediction))}};
  }
  if (m.bound) j["bound"] = detail::bound_object(*m.bound, true);
  return j.dump(2) + "\n";
}

Spread spread(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(
                                        std::floor(q * static_cast<double>(v.size() - 1) + 0.5)))];
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  return s;
}

namespace {

CsvTable trajectory_table(const RunResult& run) {
  std::vector<std::string> names{"t"};
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}_velocity", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("platform_{}_acceleration", a));
  for (const char* a : kAxisNames) names.push_back(fmt::format("desired_{}", a));
  names.insert(names.end(),
               {"limited", "vehicle_v_x", "vehicle_v_y", "vehicle_side_slip_angle",
                "vehicle_side_slip_rate", "vehicle_course_rate",
                "vehicle_direct_lateral_acceleration", "vehicle_centrifugal_acceleration"});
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
    for (int c = 0; c < 6; ++c) {
      row.push_back(channel(t.vehicle_at_head, c));
      row.push_back(c < 3 ? t.chain.reference.specific_force[c]
                          : t.chain.reference.angular_velocity[c - 3]);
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

}  // namespace

void write_run_outputs(const RunResult& run, const RunMetrics& metrics,
                       const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));
  write_csv(trajectory_table(run), dir / "trajectory.csv");
  std::ofstream json(dir / "metrics.json");
  if (!(json << metrics_json(run, metrics)))
    throw InputError(fmt::format("{}: cannot write", (dir / "metrics.json").string()));
  write_comparison_plots({&run}, dir);
  write_leg_plot(run, dir / "legs.png");
}

}  // namespace mpcue
