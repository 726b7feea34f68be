#pragma once
// Model-predictive motion cueing (docs/design.md §3.4, paper eqs. 8-11): every tick, four decoupled
// QPs (longitudinal/pitch, lateral/roll, vertical, yaw) track the reference's *perceived* motion
// over a horizon while the platform's position, velocity, angle, angular-rate (tilt-rate) and
// acceleration limits hold as hard constraints. Solved by mpcue's Riccati interior-point solver,
// warm-started from the shifted previous solution. If a QP is not solved, the subsystem follows
// its shifted previous plan (or brakes to rest), and the event is counted.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/cueing/leg_constraints.hpp"
#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/cueing/solver_diagnostics.hpp"
#include "mpcue/cueing/track_preview.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/solver/qp_solver.hpp"

namespace mpcue {

/// How the reference is predicted over the horizon.
enum class ReferencePrediction {
  kHold,  ///< the current reference persists (live; timid: every demand is assumed to last)
  /// It decays exponentially to zero with `decay_time` (live: high-passed references do decay,
  /// and measured it tracks best of the live strategies without a memory, docs/mpc.md).
  kDecay,
  kOracle,  ///< the true future (offline only, via preview(): an upper bound for evaluation)
  /// From the vehicle's own state (live): the centrifugal part and the course rate persist
  /// through the pre-processing filters, the side-slip transients decay (Preprocessor::predict).
  kVehicle,
  /// Track preview (live): from the second lap on, what the reference did at the same place on
  /// the last lap, time-warped to the current speed; the live guess (`live_guess`) where nothing
  /// is remembered (the first lap, another line, no position). The chain keeps the lap memory
  /// (track_preview.hpp).
  kTrack,
  /// The linear guess (live, no memory): the corpus-fitted least-squares predictor from the
  /// reference's recent history, the side-slip signals and the speed (linear_guess.hpp). The
  /// chain computes it.
  kLinear,
};
[[nodiscard]] std::string_view to_string(ReferencePrediction p) noexcept;
/// "hold", "decay", "vehicle", "track", "linear" or "oracle"; throws std::invalid_argument
/// otherwise.
[[nodiscard]] ReferencePrediction reference_prediction_from_string(std::string_view name);

/// Weights of one subsystem's cost (SI units squared in the denominators).
struct MpcWeights {
  double perceived_force = 1.0;  ///< on (perceived f - perceived reference f)^2
  double perceived_rate = 1.0;   ///< on (perceived omega - perceived reference omega)^2
  double position = 1.0;         ///< washout: platform position^2
  double velocity = 0.5;
  double angle = 1.0;
  double rate = 0.1;
  double linear_input = 1e-3;   ///< linear acceleration^2
  double angular_input = 1e-2;  ///< angular acceleration^2
  friend bool operator==(const MpcWeights&, const MpcWeights&) = default;
};

struct MpcParameters {
  /// Prediction horizon, s. In seconds (not control periods) so that the cueing does not change
  /// with the control rate; converted to stages at set-up by mpc_stage_layout().
  double horizon_time = 1.0;
  /// Move blocking, s: the QP plans inputs held over this time (its model is discretised
  /// exactly at that stage length) and is re-solved every control period. Rounded to a whole
  /// number of control periods (at least 1); 0 or anything below half a period plans every
  /// period (no blocking). Cost per tick is about linear in the stage count.
  double block_time = 0.05;
  /// Non-uniform move blocking, s: each QP stage's length, short stages first. Each rounded to
  /// whole control periods; the model is discretised exactly per stage length and the stage
  /// costs are weighted by the stage's duration. When not empty it replaces horizon_time and
  /// block_time (the horizon is the sum); empty: uniform stages of block_time over
  /// horizon_time. The default, 20 stages over 3 s, was chosen on the corpus's training drives
  /// (docs/mpc.md, "Defaults chosen on the corpus"): it costs about what 20 uniform stages over
  /// 1 s cost. Clear it to give horizon_time and block_time.
  std::vector<double> block_times = {0.01, 0.02, 0.03, 0.04, 0.05, 0.05, 0.05, 0.05, 0.1, 0.1,
                                     0.1,  0.15, 0.15, 0.2,  0.2,  0.25, 0.3,  0.35, 0.4, 0.4};
  /// kTrack, the lap memory, is the live guess wherever no position comes in.
  ReferencePrediction prediction = ReferencePrediction::kTrack;
  /// kTrack's guess where the memory has nothing: "linear" (LinearGuess, chosen on the corpus:
  /// docs/mpc.md, "The linear guess") or "decay" (the reference decaying with decay_time).
  std::string live_guess = "linear";
  double decay_time = 0.5;  ///< s, for kDecay
  /// s of the horizon kOracle knows; beyond, the last known reference decays with decay_time
  /// (0: exactly kDecay; at least the horizon: the whole true future). How much foresight buys.
  double oracle_foresight = 100.0;
  double transient_time = 0.3;  ///< s, decay of v_y' and beta' for kVehicle
  /// The lap memory of kTrack ([mpc.track_preview]); its live guess is `live_guess`.
  TrackPreviewSettings track_preview;
  std::string vestibular_model = "telban-cardullo";
  MpcWeights longitudinal{.perceived_force = 1.0,
                          .perceived_rate = 10.0,
                          .position = 4.0,
                          .velocity = 1.0,
                          .angle = 1.0,
                          .rate = 1.0,
                          .linear_input = 1e-3,
                          .angular_input = 1e-2};
  MpcWeights lateral{.perceived_force = 1.0,
                     .perceived_rate = 10.0,
                     .position = 1.0,
                     .velocity = 1.0,
                     .angle = 1.0,
                     .rate = 1.0,
                     .linear_input = 1e-3,
                     .angular_input = 1e-2};
  MpcWeights vertical{.perceived_force = 1.0,
                      .perceived_rate = 0.0,
                      .position = 10.0,
                      .velocity = 1.0,
                      .angle = 0.0,
                      .rate = 0.0,
                      .linear_input = 1e-3,
                      .angular_input = 0.0};
  MpcWeights yaw{.perceived_force = 0.0,
                 .perceived_rate = 20.0,
                 .position = 0.0,
                 .velocity = 0.0,
                 .angle = 1.0,
                 .rate = 0.1,
                 .linear_input = 0.0,
                 .angular_input = 1e-3};
  /// The weights while the plan rests on a guess of the future (Foresight::kGuessed): every
  /// prediction but kOracle, and kTrack where the memory does not preview (a first lap, a
  /// departure, inputs without a position). A guess is often wrong, so these keep more of the
  /// workspace in reserve (washout) than the weights for a known future above. Chosen on the
  /// corpus's training drives' first laps (docs/mpc.md, "Weights for a guessed future"). A
  /// subsystem whose guess weights equal its weights solves one QP; different ones cost a second
  /// QP's set-up and memory, not time per tick.
  MpcWeights guess_longitudinal{.perceived_force = 1.0,
                                .perceived_rate = 10.0,
                                .position = 0.5,
                                .velocity = 20.0,
                                .angle = 0.2,
                                .rate = 0.06,
                                .linear_input = 5e-5,
                                .angular_input = 0.2};
  MpcWeights guess_lateral{.perceived_force = 1.0,
                           .perceived_rate = 4.5,
                           .position = 1.0,
                           .velocity = 14.0,
                           .angle = 0.3,
                           .rate = 1.7,
                           .linear_input = 2e-4,
                           .angular_input = 1.2e-3};
  MpcWeights guess_vertical = vertical;
  MpcWeights guess_yaw = yaw;
  /// Terminal cost: this times the infinite-horizon cost-to-go of the stage cost (DARE).
  double terminal_scale = 1.0;
  /// Roll and pitch rates are kept below this (tilt-rate perception threshold, 3 deg/s).
  double max_tilt_rate = 0.0523598776;
  /// The constraints use the platform limits shrunk by this share (room for rounding, so the
  /// final limiter never has to act on a solved plan); on a hexapod also each leg's stroke
  /// (from its neutral length to either end) and velocity limit.
  double limit_margin = 0.02;
  /// What the plan must stay inside on a hexapod: "legs" (each leg's stroke and velocity limit,
  /// linearised about the last plan every tick, inside the Cartesian limits: docs/mpc.md, "Leg
  /// constraints") or "box" (the Cartesian limits only; the actuator envelope then holds the
  /// legs). Platforms without legs always plan inside the box.
  std::string workspace = "legs";
  /// Interior point: Newton steps per QP.
  /// 50, not 30: with 2 correctors a QP of a corpus training drive still needed 32 (docs/mpc.md,
  /// "Tuned on the corpus"); the worst tick stays ~50 x 4 QPs x 10 us, far inside 10 ms.
  int max_iterations = 50;
  /// The QPs' method: "auto" (the dual active set unless its Gram matrix is too large),
  /// "dual_active_set" or "interior_point" (docs/solver.md, "Choosing the method").
  std::string solver = "auto";
  /// Dual active set: cap on working-set changes per QP (0: 10 x the QP's inputs + 100).
  int max_working_set_changes = 0;
  double tolerance = 1e-6;     ///< primal and dual residual tolerance of the QPs
  double time_budget_s = 0.0;  ///< per QP, 0 = none
  /// Gondzio correctors per interior-point iteration. 2: with 0 (plain Mehrotra, 11 % fewer
  /// instructions per tick) a few QPs per corpus drive jammed at the iteration cap (still at
  /// 100) and fell back to the shifted plan; with 2 none did (docs/mpc.md, "Tuned on the corpus").
  int correctors = 2;
  /// A warm-started QP not solved after this many iterations restarts cold (0: never).
  int warm_restart_iterations = solver::Settings{}.warm_restart_iterations;
};

/// The QP solver's settings the MPC solves with (method, caps, tolerances, budget; costates
/// off: the MPC reads the plan, never the costates). Throws std::invalid_argument for an
/// unknown `[mpc] solver`. The QP replay benchmark (bench/qp_replay.cpp) solves with these too.
[[nodiscard]] solver::Settings mpc_solver_settings(const MpcParameters& parameters);

/// The horizon and move blocking in control periods, from the times in seconds.
struct MpcStageLayout {
  /// Control periods per QP stage: round(block_time / T), >= 1 (non-uniform: the first stage's)
  int block_periods = 1;
  int stages = 2;           ///< QP stages: round(horizon_time / (block_periods T)), >= 2
  int horizon_periods = 2;  ///< the sum of the stage lengths (the horizon actually predicted)
  /// Control periods of each stage (stages entries; all block_periods when uniform).
  std::vector<int> stage_periods;
  [[nodiscard]] bool uniform() const noexcept {
    for (int n : stage_periods)
      if (n != block_periods) return false;
    return true;
  }
};
/// At the default 100 Hz: 5 periods per stage, 20 stages, 100 periods. With block_times: one
/// stage per entry, each round(t / T) periods. Throws std::invalid_argument naming the [mpc] key
/// when the times give fewer than 2 stages or more than kMaxMpcStages, a horizon above
/// kMaxMpcHorizonPeriods control periods, or a block_times entry that is not a positive time of
/// at least half a control period.
[[nodiscard]] MpcStageLayout mpc_stage_layout(const MpcParameters& parameters, double sample_time);
inline constexpr int kMaxMpcStages = 200;
inline constexpr int kMaxMpcHorizonPeriods = 20000;

/// The hard constraints of one subsystem's QP: the platform limits shrunk by limit_margin, the
/// roll and pitch rates also kept below max_tilt_rate. State bounds in the order of `idxbx`
/// (position, velocity, angle, rate, those the subsystem has), input bounds in the model's input
/// order. The one definition the MPC and the achievable bound (evaluation/achievable_bound.hpp)
/// share, so that the bound is inside exactly the MPC's limits.
struct MpcSubsystemBounds {
  std::vector<int> idxbx;
  Eigen::VectorXd lbx, ubx, lbu, ubu;
};
[[nodiscard]] MpcSubsystemBounds mpc_subsystem_bounds(const MpcSubsystemModel& model,
                                                      const PlatformLimits& limits,
                                                      const MpcParameters& parameters);

class MpcCueing final : public CueingAlgorithm, public SolverDiagnostics {
 public:
  /// Set-up (allocates, throws std::invalid_argument on invalid parameters). With a hexapod and
  /// `workspace = "legs"`, the plan also keeps its legs inside their strokes (LegConstraints).
  MpcCueing(const MpcParameters& parameters, const PlatformLimits& limits, double sample_time,
            const HexapodGeometry* hexapod = nullptr);
  ~MpcCueing() override;
  MpcCueing(const MpcCueing&) = delete;
  MpcCueing& operator=(const MpcCueing&) = delete;
  PlatformCommand step(const CueingReference& reference) noexcept override;
  void reset() noexcept override;
  void preview(std::span<const CueingReference> future, Foresight foresight) noexcept override {
    preview_ = future;
    foresight_ = foresight;
  }
  void track_actual(const PlatformCommand& command) noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return "mpc"; }
  [[nodiscard]] std::size_t prediction_length() const noexcept override {
    return parameters_.prediction == ReferencePrediction::kVehicle ||
                   parameters_.prediction == ReferencePrediction::kTrack ||
                   parameters_.prediction == ReferencePrediction::kLinear
               ? static_cast<std::size_t>(layout_.horizon_periods)
               : 0;
  }
  [[nodiscard]] bool wants_linear_guess() const noexcept override {
    return parameters_.prediction == ReferencePrediction::kLinear ||
           (parameters_.prediction == ReferencePrediction::kTrack &&
            parameters_.live_guess == "linear");
  }
  [[nodiscard]] const TrackPreviewSettings* track_preview_settings() const noexcept override {
    return parameters_.prediction == ReferencePrediction::kTrack ? &parameters_.track_preview
                                                                 : nullptr;
  }
  [[nodiscard]] double live_decay_time() const noexcept override { return parameters_.decay_time; }
  [[nodiscard]] double prediction_transient_time() const noexcept override {
    return parameters_.transient_time;
  }

  /// Warm start of the QPs from the shifted previous solution (on by default; off for
  /// benchmarks of cold solves).
  void set_warm_start(bool on) noexcept;
  [[nodiscard]] const SolverDiagnostics* solver_diagnostics() const noexcept override {
    return this;
  }
  [[nodiscard]] const MpcTickStatistics& last_tick() const noexcept override { return last_; }
  [[nodiscard]] const MpcCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] const MpcParameters& parameters() const noexcept { return parameters_; }
  /// Stages of each QP and control periods per stage (from horizon_time and block_time).
  [[nodiscard]] int stages() const noexcept { return layout_.stages; }
  [[nodiscard]] const MpcStageLayout& layout() const noexcept { return layout_; }
  /// The plan keeps a hexapod's legs inside their strokes (a hexapod and workspace = "legs").
  [[nodiscard]] bool plans_legs() const noexcept { return legs_.has_value(); }

  using QpView = MpcQpView;
  [[nodiscard]] QpView last_qp(MpcSubsystemKind kind) const noexcept override;

 private:
  struct Subsystem;
  void predict_reference(const CueingReference& now) noexcept;
  /// Leg constraints: the poses the last plan predicts at the new stage ends (as it is, and
  /// re-blocked onto the new stages); each stage's legs linearised about one of them; the
  /// stage's pose and rate bounds from them (the margined ones into the QPs' stage data, the
  /// unmargined ones into the retry's bounds); after the solves, the linearisation's error at
  /// the new plan.
  struct LegRoom {
    PoseBox pose, rate;
  };
  void predict_leg_trajectories() noexcept;
  /// Linearises every stage end about `poses`; the rate boxes are then cut about `rates` (the
  /// same trajectory's), until the next linearisation.
  void linearise_legs(const std::vector<PoseVector>& poses,
                      const std::vector<PoseVector>& rates) noexcept;
  /// A QP infeasible even at the platform's limits: its state bounds widened to the stage ends
  /// of the hardest braking from the current state (the last retry's bounds).
  void write_braking_bounds(Subsystem& s) noexcept;
  void write_leg_bounds(const LegConstraints& legs, const LegRoom& room, bool unmargined) noexcept;
  void measure_leg_linearisation() noexcept;
  MpcParameters parameters_;
  double sample_time_;
  MpcStageLayout layout_;
  std::vector<Subsystem> subsystems_;
  /// Predicted reference inputs over the horizon, per control period: k = 0..horizon,
  /// [f_x f_y f_z w_x w_y w_z].
  std::vector<Eigen::Matrix<double, 6, 1>> reference_;
  /// The stage grid, precomputed at set-up (k = 0..stages): each stage time's window of control
  /// periods whose perceived reference is averaged, and the weight of the stage's cost (its
  /// duration over the mean stage's: 1 for uniform stages); the stage of each period of the
  /// horizon (fallback plans); exp(-k T / decay_time) for k = 0..horizon.
  std::vector<int> window_first_, window_last_, stage_of_period_;
  std::vector<double> stage_weight_, decay_factor_;
  std::size_t oracle_known_ = 0;  // periods of the horizon kOracle knows (oracle_foresight)
  bool uniform_ = true;  ///< all stages of block_periods (the warm start is shifted by a stage)
  /// Leg constraints (a hexapod with workspace = "legs"): the legs, the Cartesian room the
  /// boxes are cut from, each stage's linearisation (k = 0..stages), and
  /// where in the last plan each new stage end falls (its stage and the time into it).
  std::optional<LegConstraints> legs_, legs_full_;  // with limit_margin, without
  LegRoom leg_room_, leg_room_full_;
  std::vector<LegConstraints::Linearisation> leg_at_;
  // The predicted poses and rates per stage end: the last plan's, and it re-blocked onto the
  // new stages (predict_leg_trajectories).
  std::vector<PoseVector> leg_pose_, leg_rate_, leg_pose_reblocked_, leg_rate_reblocked_;
  const std::vector<PoseVector>* linearised_rates_ = nullptr;  // of the linearisation in leg_at_
  std::vector<int> leg_from_stage_;
  std::vector<double> leg_from_time_;
  std::span<const CueingReference> preview_;
  Foresight foresight_ = Foresight::kGuessed;  // of preview_
  MpcTickStatistics last_;
  MpcCounters counters_;
};

}  // namespace mpcue
