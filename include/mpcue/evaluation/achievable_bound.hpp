#pragma once
// The achievable bound (docs/bound.md): for each perceived channel of a drive, the least RMSE
// against a target that any cueing algorithm could reach inside the limits the MPC respects
// (positions, velocities, accelerations, the tilt rate, all shrunk by limit_margin), knowing the
// whole future. One QP over the whole drive per channel: one stage per tick, the MPC's linear
// model of that channel's subsystem (cueing/mpc_model.hpp), tracking that channel only, solved
// by the Riccati interior-point solver (linear in the stages).
//
// Channels 0..5 = f_x, f_y, f_z, omega_x, omega_y, omega_z; their subsystems: f_x and omega_y
// longitudinal/pitch, f_y and omega_x lateral/roll, f_z vertical, omega_z yaw.
//
// Offline code: allocates, throws std::invalid_argument on invalid input.

#include <array>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/evaluation/laps.hpp"
#include "mpcue/perception/vestibular.hpp"
#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

inline constexpr int kBoundChannels = 6;

/// What the platform's perceived motion is compared with.
enum class BoundTarget : int {
  kTracking = 0,  ///< the perceived pre-processed reference (what the algorithm is asked for)
  kFidelity = 1,  ///< the perceived unscaled vehicle at the head (what the driver would feel)
};
inline constexpr int kBoundTargets = 2;
[[nodiscard]] std::string_view to_string(BoundTarget target) noexcept;

/// One perceived series per channel, one value per tick, all of the same length.
using PerceivedSeries = std::array<std::vector<double>, kBoundChannels>;

/// The model, limits and solver of the bound.
struct BoundSettings {
  double sample_time = 0.01;
  PlatformLimits platform;
  /// limit_margin and max_tilt_rate are used (the MPC's hard constraints,
  /// mpc_subsystem_bounds()); the weights, horizon and prediction are not.
  MpcParameters mpc;
  /// The perception model of the bound and of its measurements: the evaluation's (the targets
  /// are perceived with it), not necessarily the MPC's own.
  VestibularParameters vestibular = VestibularParameters::telban_cardullo();
  /// Regularisation of the pure tracking cost (R must be positive definite): eps (|x|^2 + |u|^2)
  /// per tick, in SI units. The bound is the exact optimum of the regularised cost; its RMSE
  /// exceeds the unregularised optimum's by a relative ~1e-6 at most on the drives measured.
  double regularisation = 1e-6;
  /// Interior-point tolerances (primal, dual; complementarity a tenth of it).
  double tolerance = 1e-9;
  /// Where a channel's QP stalls short of `tolerance` at double precision's accuracy limit (a
  /// long drive with a glitch of tens of m/s^2), it is solved again at 100x the tolerance, and
  /// again, up to this; looser, the bound fails naming the channel and the residuals reached.
  double loosest_tolerance = 1e-5;
  /// The tilt trade-off's weights (tilt_trade_off()); empty (the default): not computed.
  std::vector<double> trade_off_weights;
  int max_iterations = 200;
};

/// The QP of one channel's bound, as the Riccati solver takes it (horizon = ticks - 1; the state
/// at tick 0 is at rest), and the model it is built on.
struct ChannelBoundQp {
  MpcSubsystemModel model;
  solver::LqProblemData data;
  solver::StageData stage;
  int horizon = 0;
};
[[nodiscard]] ChannelBoundQp channel_bound_qp(int channel, std::span<const double> target,
                                              const BoundSettings& settings);

/// One channel's whole-drive optimum.
struct ChannelBound {
  double bound_rmse = 0.0;    ///< the optimum's RMSE against the target (linear model)
  double nothing_rmse = 0.0;  ///< the platform at rest: the target's RMS
  solver::Status status = solver::Status::kSolved;
  int iterations = 0;
  double tolerance = 0.0;  ///< the tolerance it was solved to (BoundSettings::tolerance or looser)
  /// The optimum's platform motion, per tick: the subsystem's axes set, the others at rest.
  std::vector<PlatformCommand> trajectory;
};
[[nodiscard]] ChannelBound channel_bound(int channel, std::span<const double> target,
                                         const BoundSettings& settings);

/// One optimum of the tilt trade-off: a force's tracking against the rotation rate its tilt
/// coordination makes, both errors in the bound's linear model, whole drive, true future.
struct TiltTradeOffPoint {
  double weight = 0.0;      ///< lambda: the rate's weight, both errors normalised (below)
  double force_rmse = 0.0;  ///< the force channel's RMSE against its target
  double rate_rmse = 0.0;   ///< the rate channel's RMSE against its target
};
/// The weights `mpcue bound` traces the tilt trade-off at.
inline constexpr std::array<double, 8> kTiltTradeOffWeights{0.0, 0.01, 0.03, 0.1,
                                                            0.3, 1.0,  3.0,  10.0};
/// The force channel (0: f_x, 1: f_y) and the rate of the same subsystem its tilt makes (f_x:
/// omega_y, 4; f_y: omega_x, 3).
[[nodiscard]] int tilt_rate_channel(int force_channel);
/// Per weight lambda, the platform motion (surge and pitch, or sway and roll) minimising
///   |e_force|^2 / N_force^2 + lambda |e_rate|^2 / N_rate^2
/// over the whole drive inside the MPC's limits (N: each target's RMS; e: the linear model's
/// errors), the channel bound's QP with a second output. lambda = 0 is the force's own bound;
/// growing lambda trades it for the rate's. The per-channel bounds are not jointly reachable
/// (docs/bound.md): this is the whole front between the two, since the achievable squared errors
/// form a convex set. Throws std::invalid_argument on a force channel other than 0 or 1, targets
/// of different lengths or a negative weight; std::runtime_error as channel_bound().
[[nodiscard]] std::vector<TiltTradeOffPoint> tilt_trade_off(int force_channel,
                                                            std::span<const double> force_target,
                                                            std::span<const double> rate_target,
                                                            std::span<const double> weights,
                                                            const BoundSettings& settings);

/// The RMSE of a platform motion's channel against a target in the bound's linear model: at each
/// tick the model's platform states are the motion's (position, velocity, angle, rate), the
/// vestibular states run on, driven between ticks by the motion's accelerations held over the
/// tick. For a motion that double-integrates its accelerations (the final limiter's commands,
/// the bound's own optimum) this is the model's exact response, so a run measured so and the
/// bound are measured the same way.
[[nodiscard]] double linear_model_rmse(int channel, std::span<const PlatformCommand> motion,
                                       std::span<const double> target,
                                       const BoundSettings& settings);
/// The same model's error (perceived platform - target) at each tick, whose RMS
/// linear_model_rmse() is: for measuring part of a drive (a lap) with the whole drive's states.
[[nodiscard]] std::vector<double> linear_model_errors(int channel,
                                                      std::span<const PlatformCommand> motion,
                                                      std::span<const double> target,
                                                      const BoundSettings& settings);

/// (nothing - run) / (nothing - bound): 0 for doing nothing, 1 for the bound. NaN when the bound
/// is not below doing nothing by more than a relative 1e-9 (nothing to close).
[[nodiscard]] double gap_closed(double nothing_rmse, double bound_rmse, double run_rmse) noexcept;

/// Progress of the whole computation for a terminal: (QPs solved, QPs in all).
using BoundProgress = std::function<void(int, int)>;

/// Every channel for both targets, and the per-channel optima put together.
struct AchievableBound {
  BoundSettings settings;
  std::array<std::array<ChannelBound, kBoundChannels>, kBoundTargets> channels;
  /// Per target, one platform motion of the force optima (f_x: surge and pitch, f_y: sway and
  /// roll, f_z: heave) with the omega_z optimum (yaw): the per-channel optima are not jointly
  /// reachable in general (omega_x, omega_y need other tilts than the forces' optima; yaw turns
  /// world x into body y; together they may exceed a hexapod's legs). Its perceived RMSE per
  /// channel through the evaluation's full kinematics (platform_motion_at_head, the vestibular
  /// system) says how far the joint motion is from the per-channel bounds.
  std::array<std::vector<PlatformCommand>, kBoundTargets> joint;
  std::array<std::array<double, kBoundChannels>, kBoundTargets> joint_rmse{};
  /// With a hexapod: ticks of the joint motion whose legs leave their stroke (inverse
  /// kinematics of the pose); nullopt for a Cartesian platform.
  std::array<std::optional<std::size_t>, kBoundTargets> joint_ticks_outside_legs{};
  /// With BoundSettings::trade_off_weights: the tilt trade-off of f_x's tracking and omega_y's
  /// fidelity ([0]) and of f_y's tracking and omega_x's fidelity ([1]); else empty.
  std::array<std::vector<TiltTradeOffPoint>, 2> tilt_trade_off;
  double solve_seconds = 0.0;  ///< wall time of all the QPs
  /// The loosest tolerance any channel was solved to (BoundSettings::tolerance unless one
  /// stalled short of it).
  [[nodiscard]] double tolerance_met() const noexcept;
};

/// One channel and target of a run against its bound.
struct ChannelGap {
  double bound_rmse = 0.0;
  double nothing_rmse = 0.0;
  double run_rmse = 0.0;    ///< the run's platform motion in the bound's linear model
  double gap_closed = 0.0;  ///< gap_closed(nothing, bound, run); NaN when there is no gap
  double joint_rmse = 0.0;  ///< AchievableBound::joint_rmse (evaluation chain)
};

using BoundGaps = std::array<std::array<ChannelGap, kBoundChannels>, kBoundTargets>;

/// The run against the bound over part of the drive (a lap, or from the second lap on), its
/// ticks [span.first, span.end): every RMSE of the whole drive's series (the bound's optimum,
/// doing nothing, the run) taken over those ticks only. joint_rmse is not measured per part
/// (NaN).
struct PartGaps {
  Lap span;
  BoundGaps gaps{};
};

struct RunBound {
  AchievableBound bound;
  BoundGaps gaps{};
  /// Per lap (evaluation/laps.hpp), when the drive has positions and closes at least one lap;
  /// else empty.
  std::vector<PartGaps> laps;
  /// From the second lap's first tick to the end of the drive (what a lap memory can preview);
  /// with laps, and at least [mpc.track_preview] min_lap_length driven after the first.
  std::optional<PartGaps> from_second_lap;
};

/// targets[t][c]: target t, channel c, per tick (all series of one length). Throws
/// std::invalid_argument on series of different lengths, non-finite values or invalid settings.
[[nodiscard]] AchievableBound achievable_bound(
    const std::array<PerceivedSeries, kBoundTargets>& targets, const BoundSettings& settings,
    const std::optional<HexapodGeometry>& hexapod = {}, const BoundProgress& progress = {});

}  // namespace mpcue
