#pragma once
// Runs the cueing chain over a whole drive and records every stage, with the perceived signals
// of the vehicle, of the pre-processed reference and of the platform (docs/design.md §4).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mpcue/config/configuration.hpp"
#include "mpcue/cueing/algorithm_factory.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/evaluation/evaluation_perception.hpp"
#include "mpcue/platform/actuator_envelope.hpp"
#include "mpcue/run/drive.hpp"

namespace mpcue {

/// make_algorithm (cueing/algorithm_factory.hpp) with the configuration's parameters and sample
/// time. Throws std::invalid_argument for an unknown name.
[[nodiscard]] std::unique_ptr<CueingAlgorithm> make_algorithm(
    const std::string& name, const RunConfiguration& config, const PlatformLimits& platform,
    const HexapodGeometry* hexapod = nullptr);

struct RunSettings {
  std::string algorithm = "washout";
  RunConfiguration config;  ///< config.preprocessing.mode selects the pre-processing
  PlatformLimits platform;
  /// A hexapod: the chain's command then passes the actuator envelope (docs/platform.md), and
  /// the platform's motion is that of the envelope's legs.
  std::optional<HexapodGeometry> hexapod;
  /// MPC only: write the QPs of every `dump_every`-th tick and of the slowest tick to this
  /// directory (empty: none), in the solver's dump format (docs/solver.md).
  std::string dump_qp_dir;
  int dump_every = 100;
  /// The MPC's lap memory kept between drives ([mpc] prediction = "track"; docs/mpc.md, "A lap
  /// memory kept between drives"): read before the drive when the file exists, written after
  /// it when a lap is remembered (empty: none).
  std::string lap_memory;
};

/// What the MPC's solver did over a run (empty for other algorithms).
struct SolverRecord {
  bool used = false;
  std::vector<double> tick_solve_time_s;  ///< all four QPs of a tick
  std::vector<int> qp_iterations;         ///< every QP
  MpcCounters counters;
  std::size_t dumped_qps = 0;
};

/// One tick of the run, every stage.
struct TickRecord {
  VehicleSample input;  ///< as read, before validation
  ChainTick chain;
  SideSlipSignals side_slip;
  PlausibleSideSlip cued_side_slip;  ///< the share of v_y' and beta' the pre-processing cues
  HeadMotion vehicle_at_head;        ///< unscaled vehicle, at the driver's head
  /// The platform's motion, the one definition every output uses (trajectory.csv's platform_*
  /// columns, platform_at_head and so the perceived platform signals, workspace_use, the plots):
  /// the final command for a Cartesian platform; for a hexapod the pose the envelope's legs give
  /// (forward kinematics, rates q' = J^-1 L' and accelerations from the leg states; the desired
  /// command itself, bit for bit, on ticks the envelope left every leg alone).
  PlatformCommand platform;
  HeadMotion platform_at_head;  ///< from `platform`
  /// What the driver perceives of the vehicle, of the chain's reference and of the platform
  /// (EvaluationPerception, evaluation/evaluation_perception.hpp).
  PerceivedMotion perceived_vehicle;
  PerceivedMotion perceived_reference;
  PerceivedMotion perceived_platform;
  bool within_limits = true;  ///< the final command is inside the platform limits
  /// Hexapod only: the envelope's output.
  LegStates legs{};
  bool actuator_limited = false;  ///< the envelope altered some leg
  bool legs_within_limits = true;
};

struct RunResult {
  std::string drive_name;
  RunSettings settings;
  std::size_t dropped_samples = 0;
  std::size_t repeated_time_samples = 0;
  std::size_t non_finite_time_samples = 0;
  bool resampled = false;
  bool decimated = false;
  std::vector<NonFiniteColumn> non_finite_columns;  ///< of the log (Drive)
  std::vector<TickRecord> ticks;
  InputValidationCounters input_counters;
  LimitHits limit_hits;
  std::size_t limit_violations = 0;     ///< output samples outside the limits: must be 0
  std::size_t non_finite_commands = 0;  ///< must be 0
  /// Hexapod only: actuator envelope interventions and leg commands outside the actuator
  /// limits (must be 0).
  ActuatorHits actuator_hits;
  std::size_t actuator_violations = 0;
  SolverRecord solver;
  /// With RunSettings::lap_memory: whether the drive started from that file's lap and whether
  /// its own lap was written there.
  bool lap_memory_loaded = false;
  bool lap_memory_saved = false;
};

/// Progress of a long run, for a terminal: `report(ticks_done, ticks_total)` every `every` ticks
/// (and once at the end), outside the chain's own work.
struct RunProgress {
  std::function<void(std::size_t, std::size_t)> report;
  std::size_t every = 100;
};

/// Runs the chain tick by tick over the drive. Throws std::invalid_argument on invalid settings.
[[nodiscard]] RunResult run_offline(const Drive& drive, const RunSettings& settings,
                                    const RunProgress* progress = nullptr);

}  // namespace mpcue
