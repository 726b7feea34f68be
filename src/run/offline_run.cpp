#include "mpcue/run/offline_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/solver_diagnostics.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/platform_output.hpp"
#include "mpcue/run/lap_memory_file.hpp"
#include "mpcue/run/run_evaluation.hpp"
#include "mpcue/solver/qp_dump.hpp"

namespace mpcue {
namespace {

// Checked against the limits directly, not through the envelope's own code.
bool inside(const HexapodGeometry& g, const LegStates& legs) {
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& a = g.actuators[i];
    const LegState& l = legs[i];
    constexpr double kTolerance = 1e-9;
    if (!(l.length >= a.min_length - kTolerance && l.length <= a.max_length + kTolerance &&
          std::abs(l.velocity) <= a.max_velocity + kTolerance &&
          std::abs(l.acceleration) <= a.max_acceleration + kTolerance))
      return false;
  }
  return true;
}

}  // namespace

std::unique_ptr<CueingAlgorithm> make_algorithm(const std::string& name,
                                                const RunConfiguration& config,
                                                const PlatformLimits& platform,
                                                const HexapodGeometry* hexapod) {
  return make_algorithm(name, config.washout, config.mpc, platform, config.sample_time, hexapod);
}

namespace {

solver::QpDump qp_dump(const SolverDiagnostics& mpc, MpcSubsystemKind kind, std::size_t tick) {
  const MpcQpView v = mpc.last_qp(kind);
  solver::QpDump d;
  d.data = *v.data;
  d.horizon = v.stages;
  d.x0 = *v.x0;
  d.stage = *v.stage;
  d.solution = *v.solution;
  d.name = fmt::format("tick {} subsystem {} status {} iterations {}", tick, to_string(kind),
                       solver::to_string(v.info->status), v.info->iterations);
  return d;
}

// One file per subsystem: DIR/<stem>-<subsystem>.qp.
void write_dumps(const std::vector<solver::QpDump>& dumps, const std::filesystem::path& dir,
                 const std::string& stem) {
  std::filesystem::create_directories(dir);
  for (std::size_t s = 0; s < dumps.size(); ++s)
    solver::write_qp_dump_file(
        (dir / fmt::format("{}-{}.qp", stem, to_string(static_cast<MpcSubsystemKind>(s)))).string(),
        dumps[s]);
}

}  // namespace

RunResult run_offline(const Drive& drive, const RunSettings& settings,
                      const RunProgress* progress) {
  const RunConfiguration& cfg = settings.config;
  MotionCueingChain chain(cfg.input_limits, cfg.preprocessing,
                          make_algorithm(settings.algorithm, cfg, settings.platform,
                                         settings.hexapod ? &*settings.hexapod : nullptr),
                          settings.platform, cfg.sample_time);
  const bool lap_memory_loaded =
      !settings.lap_memory.empty() && read_lap_memory(chain, settings.lap_memory);
  // Solver statistics and QP dumps of an algorithm that solves QPs (the MPC).
  const SolverDiagnostics* mpc = chain.algorithm().solver_diagnostics();
  // The oracle needs the pre-processed future: one pass of validation and pre-processing first.
  std::vector<CueingReference> future;
  if (mpc && cfg.mpc.prediction == ReferencePrediction::kOracle) {
    InputValidator validator(cfg.input_limits, cfg.sample_time);
    Preprocessor preprocessor(cfg.preprocessing, cfg.sample_time);
    future.reserve(drive.samples.size());
    for (const VehicleSample& s : drive.samples)
      future.push_back(preprocessor.step(validator.step(s)));
  }
  double slowest = -1.0;
  std::vector<solver::QpDump> slowest_dumps;
  const std::filesystem::path dump_dir = settings.dump_qp_dir;
  EvaluationPerception perception = evaluation_perception(cfg);

  // The same tail as serve's, cueing from neutral from the first tick (no rig to start).
  PlatformOutput output(settings.platform, settings.hexapod, cfg.sample_time,
                        PlatformStart::kCueing);

  RunResult result;
  result.drive_name = drive.name;
  result.settings = settings;
  result.dropped_samples = drive.dropped_samples;
  result.resampled = drive.resampled;
  result.repeated_time_samples = drive.repeated_time_samples;
  result.non_finite_time_samples = drive.non_finite_time_samples;
  result.decimated = drive.decimated;
  result.non_finite_columns = drive.non_finite_columns;
  result.ticks.reserve(drive.samples.size());
  for (std::size_t k = 0; k < drive.samples.size(); ++k) {
    const VehicleSample& sample = drive.samples[k];
    TickRecord r;
    r.input = sample;
    if (!future.empty()) chain.preview(std::span<const CueingReference>(future).subspan(k + 1));
    r.chain = chain.tick(sample);
    if (mpc) {
      const MpcTickStatistics& st = mpc->last_tick();
      result.solver.used = true;
      result.solver.tick_solve_time_s.push_back(st.solve_time_s);
      for (int it : st.iterations) result.solver.qp_iterations.push_back(it);
      if (!dump_dir.empty()) {
        std::vector<solver::QpDump> dumps;
        if ((settings.dump_every > 0 && k % static_cast<std::size_t>(settings.dump_every) == 0) ||
            st.solve_time_s > slowest)
          for (int s = 0; s < kMpcSubsystems; ++s)
            dumps.push_back(qp_dump(*mpc, static_cast<MpcSubsystemKind>(s), k));
        if (settings.dump_every > 0 && k % static_cast<std::size_t>(settings.dump_every) == 0) {
          write_dumps(dumps, dump_dir, fmt::format("tick{:06d}", k));
          result.solver.dumped_qps += dumps.size();
        }
        if (st.solve_time_s > slowest) {
          slowest = st.solve_time_s;
          slowest_dumps = std::move(dumps);
        }
      }
    }
    r.side_slip = chain.preprocessor().side_slip();
    r.cued_side_slip = chain.preprocessor().plausible_side_slip();
    const ActuatorCommand& a = output.tick(&r.chain.command, r.chain.limited);
    r.platform = a.pose;
    if (output.has_hexapod()) {
      r.legs = a.legs;
      r.actuator_limited = a.limited;
      r.legs_within_limits = inside(*settings.hexapod, a.legs);
      if (!r.legs_within_limits) ++result.actuator_violations;
    }
    // The unscaled vehicle as the driver would feel it in the car is the validated sample.
    const PerceivedTick p = perception.step(r.chain.vehicle, r.chain.reference, r.platform);
    r.vehicle_at_head = p.vehicle_at_head;
    r.platform_at_head = p.platform_at_head;
    r.perceived_vehicle = p.perceived_vehicle;
    r.perceived_reference = p.perceived_reference;
    r.perceived_platform = p.perceived_platform;
    r.within_limits = contains(settings.platform, r.chain.command, 1e-9);
    if (!r.within_limits) ++result.limit_violations;
    if (!is_finite(r.chain.command)) ++result.non_finite_commands;
    result.ticks.push_back(r);
    if (progress && progress->report && progress->every > 0 &&
        ((k + 1) % progress->every == 0 || k + 1 == drive.samples.size()))
      progress->report(k + 1, drive.samples.size());
  }
  if (mpc) result.solver.counters = mpc->counters();
  if (!slowest_dumps.empty()) {
    write_dumps(slowest_dumps, dump_dir, "slowest");
    result.solver.dumped_qps += slowest_dumps.size();
  }
  result.input_counters = chain.input_counters();
  result.limit_hits = chain.limit_hits();
  result.lap_memory_loaded = lap_memory_loaded;
  if (!settings.lap_memory.empty())
    result.lap_memory_saved = write_lap_memory(chain, settings.lap_memory);
  if (output.has_hexapod()) result.actuator_hits = output.interventions();
  return result;
}

}  // namespace mpcue
