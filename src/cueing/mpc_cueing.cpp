#include "mpcue/cueing/mpc_cueing.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "mpcue/signals/lti.hpp"

namespace mpcue {

std::string_view to_string(ReferencePrediction p) noexcept {
  switch (p) {
    case ReferencePrediction::kHold:
      return "hold";
    case ReferencePrediction::kDecay:
      return "decay";
    case ReferencePrediction::kOracle:
      return "oracle";
    case ReferencePrediction::kVehicle:
      return "vehicle";
    case ReferencePrediction::kTrack:
      return "track";
    case ReferencePrediction::kLinear:
      return "linear";
  }
  return "?";
}

ReferencePrediction reference_prediction_from_string(std::string_view name) {
  if (name == "hold") return ReferencePrediction::kHold;
  if (name == "decay") return ReferencePrediction::kDecay;
  if (name == "oracle") return ReferencePrediction::kOracle;
  if (name == "vehicle") return ReferencePrediction::kVehicle;
  if (name == "track") return ReferencePrediction::kTrack;
  if (name == "linear") return ReferencePrediction::kLinear;
  throw std::invalid_argument("unknown reference prediction '" + std::string(name) +
                              "' (known: hold, decay, vehicle, track, linear, oracle)");
}

namespace {
solver::Method qp_method_from_string(std::string_view name) {
  if (name == "auto") return solver::Method::kAuto;
  if (name == "dual_active_set") return solver::Method::kDualActiveSet;
  if (name == "interior_point") return solver::Method::kInteriorPoint;
  throw std::invalid_argument(
      "mpc: solver must be \"auto\", \"dual_active_set\" or "
      "\"interior_point\" (got \"" +
      std::string(name) + "\")");
}

// A number as a person writes it (std::to_string gives six decimals).
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

solver::Settings mpc_solver_settings(const MpcParameters& p) {
  solver::Settings settings;
  settings.method = qp_method_from_string(p.solver);
  settings.max_working_set_changes = p.max_working_set_changes;
  settings.max_iterations = p.max_iterations;
  settings.tol_primal = p.tolerance;
  settings.tol_dual = p.tolerance;
  settings.tol_comp = p.tolerance * 0.1;
  settings.time_limit_s = p.time_budget_s;
  settings.max_correctors = p.correctors;
  settings.warm_restart_iterations = p.warm_restart_iterations;
  settings.costates = false;  // the MPC reads the plan (x, u), never the costates
  return settings;
}

MpcStageLayout mpc_stage_layout(const MpcParameters& p, double sample_time) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("mpc: sample time must be positive");
  if (!(p.horizon_time > 0.0) || !std::isfinite(p.horizon_time))
    throw std::invalid_argument("[mpc] horizon_time must be a positive time, s");
  if (!(p.block_time >= 0.0) || !std::isfinite(p.block_time))
    throw std::invalid_argument("[mpc] block_time must be >= 0 s");
  MpcStageLayout l;
  if (!p.block_times.empty()) {
    // Non-uniform: one stage per entry, each in whole control periods to the nearest.
    const std::size_t n = p.block_times.size();
    if (n < 2) throw std::invalid_argument("[mpc] block_times must list at least 2 stages (has 1)");
    if (n > static_cast<std::size_t>(kMaxMpcStages))
      throw std::invalid_argument("[mpc] block_times lists " + std::to_string(n) +
                                  " stages: at most " + std::to_string(kMaxMpcStages));
    long total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = p.block_times[i];
      const std::string entry =
          "[mpc] block_times entry " + std::to_string(i + 1) + " (" + number(t) + ")";
      if (!(t > 0.0) || !std::isfinite(t))
        throw std::invalid_argument(entry + " must be a positive time, s");
      const double periods = std::round(t / sample_time);
      if (periods < 1.0)
        throw std::invalid_argument(entry + " is shorter than half a control period (" +
                                    number(sample_time) + " s)");
      if (periods > kMaxMpcHorizonPeriods)
        throw std::invalid_argument(entry + " is longer than " +
                                    std::to_string(kMaxMpcHorizonPeriods) + " control periods");
      l.stage_periods.push_back(static_cast<int>(periods));
      total += static_cast<long>(periods);
    }
    if (total > kMaxMpcHorizonPeriods)
      throw std::invalid_argument("[mpc] block_times sum to " + std::to_string(total) +
                                  " control periods: at most " +
                                  std::to_string(kMaxMpcHorizonPeriods));
    l.block_periods = l.stage_periods.front();
    l.stages = static_cast<int>(n);
    l.horizon_periods = static_cast<int>(total);
    return l;
  }
  // Whole control periods, to the nearest (a block of 0.05 s is 5 periods at 100 Hz, 50 at
  // 1 kHz, 17 at 333 Hz); the stages cover the horizon to the nearest stage.
  const double block = std::max(1.0, std::round(p.block_time / sample_time));
  const double stages = std::round(p.horizon_time / (block * sample_time));
  if (stages < 2.0)
    throw std::invalid_argument("[mpc] horizon_time " + number(p.horizon_time) +
                                " s must cover at least 2 stages of block_time (" +
                                number(block * sample_time) + " s, " +
                                std::to_string(static_cast<long>(block)) + " control periods)");
  if (stages > kMaxMpcStages || stages * block > kMaxMpcHorizonPeriods)
    throw std::invalid_argument(
        "[mpc] horizon_time " + number(p.horizon_time) + " s with block_time " +
        number(p.block_time) + " s gives " + std::to_string(static_cast<long>(stages)) +
        " QP stages of " + std::to_string(static_cast<long>(block)) + " control periods: at most " +
        std::to_string(kMaxMpcStages) + " stages and " + std::to_string(kMaxMpcHorizonPeriods) +
        " periods (raise block_time)");
  l.block_periods = static_cast<int>(block);
  l.stages = static_cast<int>(stages);
  l.horizon_periods = l.stages * l.block_periods;
  l.stage_periods.assign(static_cast<std::size_t>(l.stages), l.block_periods);
  return l;
}

namespace {

// A SISO vestibular model as the MPC predicts the *reference's* perception with it. Run over
// the whole horizon every tick, so its few states are plain arrays (Eigen's dynamic-size
// products cost more in call overhead than the arithmetic here: measured 4.5 % of the tick).
struct PerceptionPredictor {
  static constexpr int kMaxOrder = 6;
  int n = 0;
  std::array<double, kMaxOrder * kMaxOrder> Ad{};  // row-major
  std::array<double, kMaxOrder> Bd{}, C{};
  double D = 0.0;
  std::array<double, kMaxOrder> x{};  // the reference's perception state now

  PerceptionPredictor() = default;
  PerceptionPredictor(const ContinuousStateSpace& sys, double T) {
    const DiscreteStateSpace d = discretize_zoh(sys, T);
    n = static_cast<int>(d.Ad.rows());
    if (n > kMaxOrder) throw std::invalid_argument("mpc: vestibular model order above 6");
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) Ad[static_cast<std::size_t>(i * n + j)] = d.Ad(i, j);
      Bd[static_cast<std::size_t>(i)] = d.Bd(i, 0);
      C[static_cast<std::size_t>(i)] = d.C(0, i);
    }
    D = d.D(0, 0);
  }
  [[nodiscard]] double output(const std::array<double, kMaxOrder>& state, double u) const noexcept {
    double y = D * u;
    for (int i = 0; i < n; ++i)
      y += C[static_cast<std::size_t>(i)] * state[static_cast<std::size_t>(i)];
    return y;
  }
  void advance(std::array<double, kMaxOrder>& state, double u) const noexcept {
    std::array<double, kMaxOrder> next{};
    for (int i = 0; i < n; ++i) {
      double v = Bd[static_cast<std::size_t>(i)] * u;
      for (int j = 0; j < n; ++j)
        v += Ad[static_cast<std::size_t>(i * n + j)] * state[static_cast<std::size_t>(j)];
      next[static_cast<std::size_t>(i)] = v;
    }
    state = next;
  }
};

// Infinite-horizon cost-to-go of (A, B, Q, R) by Riccati iteration (set-up only).
Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  Eigen::MatrixXd P = Q;
  for (int i = 0; i < 100000; ++i) {
    const Eigen::MatrixXd BtP = B.transpose() * P;
    const Eigen::MatrixXd K = (R + BtP * B).ldlt().solve(BtP * A);
    Eigen::MatrixXd next = Q + A.transpose() * P * A - A.transpose() * P * B * K;
    next = 0.5 * (next + next.transpose());
    const double change = (next - P).norm();
    P = next;
    if (change <= 1e-11 * std::max(1.0, P.norm())) break;
  }
  return P;
}

std::string weights_section(MpcSubsystemKind kind) {
  switch (kind) {
    case MpcSubsystemKind::kLongitudinalPitch:
      return "longitudinal";
    case MpcSubsystemKind::kLateralRoll:
      return "lateral";
    case MpcSubsystemKind::kVertical:
      return "vertical";
    case MpcSubsystemKind::kYaw:
      return "yaw";
  }
  return "?";
}

}  // namespace

struct MpcCueing::Subsystem {
  MpcSubsystemModel model;
  // The QP for a known future and, where its weights differ, the one for a guessed future
  // (MpcParameters::guess_longitudinal ...); `guessed` says which one this tick plans with (set
  // only where guess_qp exists). Both read the same stage data (bounds, and linear terms
  // written with the active weights).
  MpcWeights weights, guess_weights;
  solver::LqProblemData data, guess_data;
  std::optional<solver::QpSolver> known_qp, guess_qp;
  bool guessed = false;
  solver::QpSolver& qp() noexcept { return guessed ? *guess_qp : *known_qp; }
  [[nodiscard]] const solver::QpSolver& qp() const noexcept {
    return guessed ? *guess_qp : *known_qp;
  }
  [[nodiscard]] const MpcWeights& active_weights() const noexcept {
    return guessed ? guess_weights : weights;
  }
  [[nodiscard]] const solver::LqProblemData& active_data() const noexcept {
    return guessed ? guess_data : data;
  }
  solver::StageData stage;
  // State bounds to retry with when the QP's own cannot all hold (step()): the platform's
  // limits without the margin, then those limits widened to what the hardest braking from the
  // current state reaches (write_braking_bounds). Swapped into `stage` for the retry (no
  // allocation). full_lbx/full_ubx: the unmargined limits.
  solver::StageVectors lbx_unmargined, ubx_unmargined, lbx_braking, ubx_braking;
  Eigen::VectorXd full_lbx, full_ubx;
  // The retry's bounds swapped into `stage` (null: its own). They stay there until the next
  // tick, so that last_qp() shows the bounds the QP was solved with (--dump-qp).
  solver::StageVectors *swapped_lower = nullptr, *swapped_upper = nullptr;
  void restore_bounds() noexcept {
    if (!swapped_lower) return;
    stage.lbx.swap(*swapped_lower);
    stage.ubx.swap(*swapped_upper);
    swapped_lower = swapped_upper = nullptr;
  }
  solver::Solution solution;
  Eigen::VectorXd x, x_next, u, x0;  // x0: the initial state of the last QP
  std::optional<PerceptionPredictor> otolith, canal;
  std::vector<double> force_reference, rate_reference;  // perceived, per period, k = 0..horizon
  std::vector<Eigen::VectorXd> plan;                    // last solved inputs, one per stage
  int plan_offset = 0;                                  // control periods since the plan
  int periods_since_shift = 0;                          // warm start: shift once per stage
  bool has_plan = false;
  bool solved_once = false;
  // Where the position and angle bounds sit in the state bounds (-1: none); each one's rate
  // bound follows it (mpc_subsystem_bounds' order).
  int bound_position = -1, bound_angle = -1;
};

MpcSubsystemBounds mpc_subsystem_bounds(const MpcSubsystemModel& m, const PlatformLimits& limits,
                                        const MpcParameters& p) {
  const double keep = 1.0 - p.limit_margin;
  MpcSubsystemBounds out;
  for (int idx : {m.position, m.velocity, m.angle, m.rate})
    if (idx >= 0) out.idxbx.push_back(idx);
  const auto nbx = static_cast<Eigen::Index>(out.idxbx.size());
  out.lbx.resize(nbx);
  out.ubx.resize(nbx);
  int b = 0;
  if (m.position >= 0) {
    const AxisLimits& l = limits[m.linear_axis];
    out.lbx(b) = keep * l.min_position;
    out.ubx(b++) = keep * l.max_position;
    out.lbx(b) = -keep * l.max_velocity;
    out.ubx(b++) = keep * l.max_velocity;
  }
  if (m.angle >= 0) {
    const AxisLimits& l = limits[m.angular_axis];
    out.lbx(b) = keep * l.min_position;
    out.ubx(b++) = keep * l.max_position;
    const double rate = m.kind == MpcSubsystemKind::kYaw
                            ? l.max_velocity
                            : std::min(p.max_tilt_rate, l.max_velocity);
    out.lbx(b) = -keep * rate;
    out.ubx(b++) = keep * rate;
  }
  out.lbu.resize(m.inputs());
  out.ubu.resize(m.inputs());
  if (m.linear_input >= 0) {
    out.lbu(m.linear_input) = -keep * limits[m.linear_axis].max_acceleration;
    out.ubu(m.linear_input) = keep * limits[m.linear_axis].max_acceleration;
  }
  if (m.angular_input >= 0) {
    out.lbu(m.angular_input) = -keep * limits[m.angular_axis].max_acceleration;
    out.ubu(m.angular_input) = keep * limits[m.angular_axis].max_acceleration;
  }
  return out;
}

MpcCueing::MpcCueing(const MpcParameters& p, const PlatformLimits& limits, double sample_time,
                     const HexapodGeometry* hexapod)
    : parameters_(p), sample_time_(sample_time) {
  if (p.workspace != "legs" && p.workspace != "box")
    throw std::invalid_argument("[mpc] workspace must be \"legs\" or \"box\" (got \"" +
                                p.workspace + "\")");
  layout_ = mpc_stage_layout(p, sample_time);
  if (!(p.decay_time > 0.0)) throw std::invalid_argument("mpc: decay_time must be positive");
  if (!(p.oracle_foresight >= 0.0))
    throw std::invalid_argument("mpc: oracle_foresight must be non-negative");
  if (p.live_guess != "linear" && p.live_guess != "decay")
    throw std::invalid_argument("[mpc] live_guess must be \"linear\" or \"decay\" (got \"" +
                                p.live_guess + "\")");
  // With the decay live guess, the track preview's is this MPC's own `decay`.
  parameters_.track_preview.fallback_decay_time = p.decay_time;
  if (p.prediction == ReferencePrediction::kTrack) validate(parameters_.track_preview);
  if (!(p.transient_time >= 0.0)) throw std::invalid_argument("mpc: transient_time must be >= 0");
  if (!(p.limit_margin >= 0.0 && p.limit_margin < 0.5))
    throw std::invalid_argument("mpc: limit_margin must be in [0, 0.5)");
  if (!(p.max_tilt_rate > 0.0)) throw std::invalid_argument("mpc: max_tilt_rate must be positive");
  if (p.max_iterations < 1) throw std::invalid_argument("mpc: max_iterations must be >= 1");
  if (p.max_working_set_changes < 0)
    throw std::invalid_argument("mpc: max_working_set_changes must be >= 0");
  if (p.correctors < 0 || p.correctors > 10)
    throw std::invalid_argument("mpc: correctors must be in [0, 10]");
  if (p.warm_restart_iterations < 0)
    throw std::invalid_argument("mpc: warm_restart_iterations must be >= 0");
  if (!(p.tolerance > 0.0)) throw std::invalid_argument("mpc: tolerance must be positive");
  if (!(p.terminal_scale >= 0.0)) throw std::invalid_argument("mpc: terminal_scale must be >= 0");
  const VestibularParameters vestibular = VestibularParameters::from_name(p.vestibular_model);
  const int N = layout_.stages;
  const int horizon = layout_.horizon_periods;  // control periods
  const double stage_time = sample_time * layout_.block_periods;
  const bool uniform = layout_.uniform();
  uniform_ = uniform;
  const std::vector<int>& lengths = layout_.stage_periods;

  // The stage grid. Stage k starts at period start[k]; its cost stands for its duration, so it
  // is weighted by its length over the mean stage length (the objective approximates the time
  // integral, in the units of today's uniform stages: uniform stages weigh exactly 1). The
  // perceived reference at stage time k is averaged over the periods from half the previous
  // stage before to half this stage after it (uniform: +-block/2, as before).
  std::vector<int> start(static_cast<std::size_t>(N) + 1, 0);
  for (int k = 0; k < N; ++k)
    start[static_cast<std::size_t>(k) + 1] =
        start[static_cast<std::size_t>(k)] + lengths[static_cast<std::size_t>(k)];
  const auto weight_of = [&](int periods) {
    return static_cast<double>(periods * N) / static_cast<double>(horizon);
  };
  window_first_.assign(static_cast<std::size_t>(N) + 1, 0);
  window_last_.assign(static_cast<std::size_t>(N) + 1, 0);
  stage_weight_.assign(static_cast<std::size_t>(N) + 1, 1.0);
  for (int k = 0; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const int before = k > 0 ? lengths[ku - 1] / 2 : 0;
    const int after = lengths[std::min(ku, static_cast<std::size_t>(N) - 1)] / 2;
    window_first_[ku] = std::max(0, start[ku] - before);
    window_last_[ku] = std::min(horizon, start[ku] + after);
    // The terminal linear term goes with the last stage's weight (as the terminal cost does).
    stage_weight_[ku] = weight_of(lengths[std::min(ku, static_cast<std::size_t>(N) - 1)]);
  }
  stage_of_period_.assign(static_cast<std::size_t>(horizon), 0);
  for (int k = 0; k < N; ++k)
    for (int j = start[static_cast<std::size_t>(k)]; j < start[static_cast<std::size_t>(k) + 1];
         ++j)
      stage_of_period_[static_cast<std::size_t>(j)] = k;
  decay_factor_.assign(static_cast<std::size_t>(horizon) + 1, 1.0);
  for (int k = 0; k <= horizon; ++k)
    decay_factor_[static_cast<std::size_t>(k)] =
        std::exp(-static_cast<double>(k) * sample_time / p.decay_time);
  oracle_known_ = static_cast<std::size_t>(
      std::min(static_cast<double>(horizon), std::floor(p.oracle_foresight / sample_time + 1e-9)));
  // The distinct stage lengths (non-uniform only): one discretisation and cost each.
  std::vector<int> distinct;
  if (!uniform) {
    distinct = lengths;
    std::sort(distinct.begin(), distinct.end());
    distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  }

  const solver::Settings settings = mpc_solver_settings(p);

  subsystems_.reserve(kMpcSubsystems);
  for (int s = 0; s < kMpcSubsystems; ++s) {
    const auto kind = static_cast<MpcSubsystemKind>(s);
    Subsystem sub;
    sub.model = make_mpc_subsystem(kind, vestibular, sample_time);
    const MpcSubsystemModel& m = sub.model;
    // The QP's model: the same continuous system, inputs held over a stage (move blocking).
    const MpcSubsystemModel staged =
        layout_.block_periods == 1 ? m : make_mpc_subsystem(kind, vestibular, stage_time);
    // Non-uniform: each distinct stage length discretised exactly (zero-order hold at its
    // duration), stage k using the one of its length.
    std::vector<MpcSubsystemModel> per_length;
    for (int periods : distinct)
      per_length.push_back(
          periods == 1 ? m : make_mpc_subsystem(kind, vestibular, periods * sample_time));
    const auto pick = [kind](const MpcWeights& longitudinal, const MpcWeights& lateral,
                             const MpcWeights& vertical, const MpcWeights& yaw) {
      return kind == MpcSubsystemKind::kLongitudinalPitch ? longitudinal
             : kind == MpcSubsystemKind::kLateralRoll     ? lateral
             : kind == MpcSubsystemKind::kVertical        ? vertical
                                                          : yaw;
    };
    sub.weights = pick(p.longitudinal, p.lateral, p.vertical, p.yaw);
    sub.guess_weights = pick(p.guess_longitudinal, p.guess_lateral, p.guess_vertical, p.guess_yaw);
    const int n = m.states();
    const int nu = m.inputs();

    // The QP's data for one set of weights (`section` names them in errors): stage cost, the
    // tracking of the perceived signals, the washout of the platform states and the effort; the
    // terminal cost.
    const auto lq_problem = [&](const MpcWeights& w, const std::string& section) {
      for (double v : {w.perceived_force, w.perceived_rate, w.position, w.velocity, w.angle, w.rate,
                       w.linear_input, w.angular_input})
        if (!(v >= 0.0) || !std::isfinite(v))
          throw std::invalid_argument(section + " must be finite and >= 0");
      Eigen::MatrixXd Q = w.perceived_force * m.perceived_force.transpose() * m.perceived_force +
                          w.perceived_rate * m.perceived_rate.transpose() * m.perceived_rate;
      if (m.position >= 0) Q(m.position, m.position) += w.position;
      if (m.velocity >= 0) Q(m.velocity, m.velocity) += w.velocity;
      if (m.angle >= 0) Q(m.angle, m.angle) += w.angle;
      if (m.rate >= 0) Q(m.rate, m.rate) += w.rate;
      Eigen::MatrixXd R = Eigen::MatrixXd::Zero(nu, nu);
      if (m.linear_input >= 0) R(m.linear_input, m.linear_input) = std::max(w.linear_input, 1e-9);
      if (m.angular_input >= 0)
        R(m.angular_input, m.angular_input) = std::max(w.angular_input, 1e-9);

      solver::LqProblemData data;
      data.A = staged.Ad;
      data.B = staged.Bd;
      data.c = Eigen::VectorXd::Zero(n);
      data.Q = Q;
      data.S = Eigen::MatrixXd::Zero(n, nu);
      data.R = R;
      if (uniform) {
        data.P = p.terminal_scale * solve_dare(staged.Ad, staged.Bd, Q, R);
      } else {
        for (std::size_t i = 0; i < distinct.size(); ++i) {
          const double weight = weight_of(distinct[i]);
          data.stage_models.push_back({per_length[i].Ad, per_length[i].Bd, weight * Q,
                                       Eigen::MatrixXd::Zero(n, nu), weight * R});
        }
        for (int periods : lengths)
          data.stage_model.push_back(static_cast<int>(
              std::lower_bound(distinct.begin(), distinct.end(), periods) - distinct.begin()));
        // The shared matrices (unused by the stages) as the first stage's; the terminal cost the
        // infinite-horizon cost-to-go of stages like the last one.
        const solver::LqStageModel first = data.at(0), last = data.at(N - 1);
        data.A = first.A;
        data.B = first.B;
        data.Q = first.Q;
        data.R = first.R;
        data.P = p.terminal_scale * solve_dare(last.A, last.B, last.Q, last.R);
      }
      if (!data.P.allFinite())
        throw std::invalid_argument(section +
                                    " give no finite terminal cost (keep the weights "
                                    "within 0..1e12, plausible <= 1e4)");
      return data;
    };
    const std::string weights = "[mpc." + weights_section(kind) + "] weights";
    const std::string guess_weights = "[mpc.guess." + weights_section(kind) + "] weights";
    sub.data = lq_problem(sub.weights, weights);
    const bool own_guess = sub.guess_weights != sub.weights;
    if (own_guess) sub.guess_data = lq_problem(sub.guess_weights, guess_weights);
    const MpcSubsystemBounds bounds = mpc_subsystem_bounds(m, limits, p);
    MpcParameters unmargined = p;
    unmargined.limit_margin = 0.0;
    const MpcSubsystemBounds full = mpc_subsystem_bounds(m, limits, unmargined);
    // The Cartesian room the legs' boxes are cut from, per axis, with and without the margin.
    // The bound of a state, by its index in the model, from the bounds' own order.
    const auto bound_of = [&](int state) {
      return static_cast<int>(std::find(bounds.idxbx.begin(), bounds.idxbx.end(), state) -
                              bounds.idxbx.begin());
    };
    const auto room = [&](Axis axis, int bound) {
      const auto a = static_cast<int>(axis);
      for (auto [limits_of, rooms] :
           {std::pair{&bounds, &leg_room_}, std::pair{&full, &leg_room_full_}}) {
        rooms->pose.lower[a] = limits_of->lbx(bound);
        rooms->pose.upper[a] = limits_of->ubx(bound);
        rooms->rate.lower[a] = limits_of->lbx(bound + 1);
        rooms->rate.upper[a] = limits_of->ubx(bound + 1);
      }
    };
    if (m.position >= 0) room(m.linear_axis, sub.bound_position = bound_of(m.position));
    if (m.angle >= 0) room(m.angular_axis, sub.bound_angle = bound_of(m.angle));
    for (auto [data, qp, section] : {std::tuple{&sub.data, &sub.known_qp, &weights},
                                     std::tuple{&sub.guess_data, &sub.guess_qp, &guess_weights}}) {
      if (qp == &sub.guess_qp && !own_guess) break;
      data->idxbx = bounds.idxbx;
      data->Cg = Eigen::MatrixXd::Zero(0, n);
      data->Dg = Eigen::MatrixXd::Zero(0, nu);
      try {
        qp->emplace(*data, N, settings);
      } catch (const std::invalid_argument& e) {
        // The solver's own words ("Riccati recursion broke down") do not say which setting.
        throw std::invalid_argument(*section + " make the QP ill-posed (keep them within " +
                                    "0..1e12, plausible <= 1e4): " + e.what());
      }
    }
    sub.stage = solver::make_stage_data(sub.data, N);
    sub.solution = solver::make_solution(sub.data, N);

    // Hard constraints from the platform limits (shrunk by the margin).
    for (int k = 0; k <= N; ++k) {
      sub.stage.lbx[static_cast<std::size_t>(k)] = bounds.lbx;
      sub.stage.ubx[static_cast<std::size_t>(k)] = bounds.ubx;
      if (k < N) {
        sub.stage.lbu[static_cast<std::size_t>(k)] = bounds.lbu;
        sub.stage.ubu[static_cast<std::size_t>(k)] = bounds.ubu;
      }
    }
    const Eigen::Index stage_count = N + 1;
    sub.lbx_unmargined = solver::StageVectors::repeat(stage_count, full.lbx);
    sub.ubx_unmargined = solver::StageVectors::repeat(stage_count, full.ubx);
    sub.lbx_braking = solver::StageVectors::repeat(stage_count, full.lbx);
    sub.ubx_braking = solver::StageVectors::repeat(stage_count, full.ubx);
    sub.full_lbx = full.lbx;
    sub.full_ubx = full.ubx;

    if (m.has_force)
      sub.otolith.emplace(otolith_state_space(vestibular, m.force_channel), sample_time);
    if (m.has_rate)
      sub.canal.emplace(semicircular_canal_state_space(vestibular, m.rate_channel), sample_time);
    sub.force_reference.assign(static_cast<std::size_t>(horizon) + 1, 0.0);
    sub.rate_reference.assign(static_cast<std::size_t>(horizon) + 1, 0.0);
    sub.plan.assign(static_cast<std::size_t>(N), Eigen::VectorXd::Zero(nu));
    sub.x = Eigen::VectorXd::Zero(n);
    sub.x_next = sub.x;
    sub.x0 = sub.x;
    sub.u = Eigen::VectorXd::Zero(nu);
    subsystems_.push_back(std::move(sub));
  }
  reference_.assign(static_cast<std::size_t>(horizon) + 1, Eigen::Matrix<double, 6, 1>::Zero());
  if (hexapod && p.workspace == "legs") {
    legs_.emplace(*hexapod, p.limit_margin);
    legs_full_.emplace(*hexapod, 0.0);
    leg_at_.resize(static_cast<std::size_t>(N) + 1);
    leg_pose_.assign(static_cast<std::size_t>(N) + 1, PoseVector::Zero());
    leg_rate_.assign(static_cast<std::size_t>(N) + 1, PoseVector::Zero());
    leg_pose_reblocked_ = leg_pose_;
    leg_rate_reblocked_ = leg_rate_;
    // The new plan's stage end k is one control period later in the last plan (which started a
    // period ago): in its stage leg_from_stage_[k], leg_from_time_[k] seconds after that
    // stage's start (past the last stage's end for the final one: the last input continues).
    leg_from_stage_.assign(static_cast<std::size_t>(N) + 1, N - 1);
    leg_from_time_.assign(static_cast<std::size_t>(N) + 1, 0.0);
    for (int k = 0; k <= N; ++k) {
      const int later = start[static_cast<std::size_t>(k)] + 1;
      const int from = later < horizon ? stage_of_period_[static_cast<std::size_t>(later)] : N - 1;
      leg_from_stage_[static_cast<std::size_t>(k)] = from;
      leg_from_time_[static_cast<std::size_t>(k)] =
          (later - start[static_cast<std::size_t>(from)]) * sample_time;
    }
  }
  reset();
}

MpcCueing::~MpcCueing() = default;

void MpcCueing::reset() noexcept {
  for (Subsystem& s : subsystems_) {
    s.restore_bounds();
    s.x.setZero();
    s.x_next.setZero();
    s.u.setZero();
    if (s.otolith) s.otolith->x.fill(0.0);
    if (s.canal) s.canal->x.fill(0.0);
    s.known_qp->reset_warm_start();
    if (s.guess_qp) s.guess_qp->reset_warm_start();
    s.guessed = false;
    s.has_plan = false;
    s.solved_once = false;
    s.plan_offset = 0;
    s.periods_since_shift = 0;
  }
  last_ = MpcTickStatistics{};
  counters_ = MpcCounters{};
}

void MpcCueing::predict_reference(const CueingReference& now) noexcept {
  const auto as_vector = [](const CueingReference& r) {
    return r.paused ? Eigen::Matrix<double, 6, 1>::Zero().eval() : finite_channels(r);
  };
  const std::size_t n = reference_.size();
  reference_[0] = as_vector(now);
  for (std::size_t k = 1; k < n; ++k) {
    switch (parameters_.prediction) {
      case ReferencePrediction::kHold:
        reference_[k] = reference_[0];
        break;
      case ReferencePrediction::kDecay:
        reference_[k] = reference_[0] * decay_factor_[k];
        break;
      case ReferencePrediction::kOracle:
        // Known as far as oracle_foresight; beyond, the last known reference decays (the decay
        // factors compose: from the foresight 0, this is kDecay exactly).
        if (k > oracle_known_) {
          reference_[k] = reference_[oracle_known_] * decay_factor_[k - oracle_known_];
          break;
        }
        [[fallthrough]];
      case ReferencePrediction::kVehicle:
      case ReferencePrediction::kTrack:
      case ReferencePrediction::kLinear:
        // The previewed future (true or predicted) where it is known, then held.
        reference_[k] = k - 1 < preview_.size() ? as_vector(preview_[k - 1]) : reference_[k - 1];
        break;
    }
  }
}

PlatformCommand MpcCueing::step(const CueingReference& reference) noexcept {
  const auto start = std::chrono::steady_clock::now();
  predict_reference(reference);
  const int horizon = layout_.horizon_periods;  // control periods
  const int block = layout_.block_periods;
  const int N = layout_.stages;
  PlatformCommand cmd;
  ++counters_.ticks;
  // The future this tick plans on: known (the true future; the lap memory where it previews)
  // or guessed, planned with the guess weights.
  const ReferencePrediction prediction = parameters_.prediction;
  const bool guessed =
      prediction != ReferencePrediction::kOracle &&
      (prediction == ReferencePrediction::kHold || prediction == ReferencePrediction::kDecay ||
       foresight_ == Foresight::kGuessed);
  if (guessed) ++counters_.guessed_ticks;
  for (Subsystem& s : subsystems_) {
    s.restore_bounds();
    // The other QP's warm start is a plan of ticks ago: it starts cold.
    if (s.guess_qp && s.guessed != guessed) {
      s.guessed = guessed;
      s.qp().reset_warm_start();
      s.periods_since_shift = 0;
    }
  }
  if (legs_) {
    predict_leg_trajectories();
    linearise_legs(leg_pose_, leg_rate_);
    write_leg_bounds(*legs_, leg_room_, false);
  }
  bool legs_unmargined_written = false;
  std::array<solver::Status, kMpcSubsystems> statuses{};

  for (std::size_t si = 0; si < subsystems_.size(); ++si) {
    Subsystem& s = subsystems_[si];
    const MpcSubsystemModel& m = s.model;
    // The reference's perception over the horizon, from the reference otolith/canal states.
    for (auto [predictor, channel, out] :
         {std::tuple{s.otolith ? &*s.otolith : nullptr, m.force_channel, &s.force_reference},
          std::tuple{s.canal ? &*s.canal : nullptr, 3 + m.rate_channel, &s.rate_reference}}) {
      if (!predictor) continue;
      std::array<double, PerceptionPredictor::kMaxOrder> state = predictor->x;
      for (int k = 0; k <= horizon; ++k) {
        const double u = reference_[static_cast<std::size_t>(k)](channel);
        (*out)[static_cast<std::size_t>(k)] = predictor->output(state, u);
        predictor->advance(state, u);
      }
      // Advance the reference's own perception by this tick's input.
      predictor->advance(predictor->x, reference_[0](channel));
    }
    // Linear terms of the tracking cost at the stage times: -(w_f f_ref C_f' + w_r w_ref C_r'),
    // with the perceived reference averaged over the periods around each stage time (a point
    // sample every `block` periods aliases a rough reference: measured on the TORCS lap with
    // the oracle, f_y 0.68 x the washout's sampled against 0.4x averaged), times the stage's
    // weight (1 for uniform stages).
    for (int k = 0; k <= N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      Eigen::Map<Eigen::VectorXd> q = s.stage.state_linear_term(ku);
      const int first = window_first_[ku], last = window_last_[ku];
      double force = 0.0, rate = 0.0;
      for (int j = first; j <= last; ++j) {
        force += s.force_reference[static_cast<std::size_t>(j)];
        rate += s.rate_reference[static_cast<std::size_t>(j)];
      }
      const double share = 1.0 / static_cast<double>(last - first + 1);
      const double wf = stage_weight_[ku] * s.active_weights().perceived_force;
      const double wr = stage_weight_[ku] * s.active_weights().perceived_rate;
      q.setZero();
      if (m.has_force) q.noalias() -= (wf * force * share) * m.perceived_force.transpose();
      if (m.has_rate) q.noalias() -= (wr * rate * share) * m.perceived_rate.transpose();
    }

    // The previous solution is the warm start; once a whole stage has passed, shift it. Not
    // with stages of unequal length: stage k+1 of the last plan is later than the new stage k
    // (up to its own length), while the unshifted plan is one period off (measured at 3 s:
    // 2.6 against 3.4 iterations per QP on double-s, tick median 139 against 157 us).
    if (uniform_ && s.solved_once && ++s.periods_since_shift >= block) {
      s.qp().shift_warm_start();
      s.periods_since_shift = 0;
    }
    s.x0 = s.x;
    statuses[si] = s.qp().solve(s.x, s.stage, s.solution);
  }
  // On a hexapod a QP the boxes about the last plan make infeasible (the last plan, sampled at
  // the new stage ends, is one its blocking cannot follow, and an axis between two legs at
  // opposite strokes has no room either side of it) is the linearisation's fault, not the
  // limits': linearise about the last plan re-blocked onto the new stages, which every QP can
  // follow, and solve all four again (the boxes guarantee the legs only together). Measured on
  // the ten training drives: dim-hexapod's relaxed QPs 6667 -> 317 and the envelope's
  // alterations 2608 -> 577 ticks of 163,676; generic-hexapod's 1384 -> 0 and 1004 -> 648.
  if (legs_ &&
      std::find(statuses.begin(), statuses.end(), solver::Status::kInfeasible) != statuses.end()) {
    ++counters_.leg_relinearisations;
    linearise_legs(leg_pose_reblocked_, leg_rate_reblocked_);
    write_leg_bounds(*legs_, leg_room_, false);
    for (std::size_t si = 0; si < subsystems_.size(); ++si) {
      Subsystem& s = subsystems_[si];
      statuses[si] = s.qp().solve(s.x, s.stage, s.solution);
    }
  }

  for (std::size_t si = 0; si < subsystems_.size(); ++si) {
    Subsystem& s = subsystems_[si];
    const MpcSubsystemModel& m = s.model;
    solver::Status status = statuses[si];
    // The state bounds hold only at the stage ends, and with stages of unequal length the last
    // plan's stage ends are not the new plan's: the platform can reach a bound with a speed it
    // cannot brake from inside the margin (measured: 1-8 QPs per training drive at 3 s). Such a
    // QP is infeasible, not the tick: solve it again with the bounds at the platform's limits
    // (the margin is there for this), and if that cannot hold either, with each bound widened
    // just enough for the hardest braking from here (always feasible: the plan brakes and comes
    // back inside as soon as it can; dropping the state bounds instead let a plan run away from
    // the limits, measured on random and spiky references). The final limiter keeps the
    // command within the platform's limits in every case.
    last_.relaxed[si] = false;
    for (auto [lower, upper] : {std::pair{&s.lbx_unmargined, &s.ubx_unmargined},
                                std::pair{&s.lbx_braking, &s.ubx_braking}}) {
      if (status != solver::Status::kInfeasible) break;
      if (lower == &s.lbx_braking) write_braking_bounds(s);
      // On a hexapod the platform's limits are the legs' strokes, linearised as the margined
      // ones were (once a tick, for every subsystem still to solve).
      if (legs_ && !legs_unmargined_written && lower == &s.lbx_unmargined) {
        write_leg_bounds(*legs_full_, leg_room_full_, true);
        legs_unmargined_written = true;
      }
      s.restore_bounds();
      s.stage.lbx.swap(*lower);
      s.stage.ubx.swap(*upper);
      s.swapped_lower = lower;
      s.swapped_upper = upper;
      status = s.qp().solve(s.x, s.stage, s.solution);
      last_.relaxed[si] = status == solver::Status::kSolved;
    }
    if (last_.relaxed[si]) ++counters_.relaxed_solves;
    s.solved_once = true;
    last_.status[si] = status;
    last_.iterations[si] = s.qp().info().iterations;
    if (status == solver::Status::kMaxIterations) ++counters_.iteration_limit_hits;
    if (status == solver::Status::kTimeLimit) ++counters_.time_limit_hits;
    last_.fallback[si] = status != solver::Status::kSolved;
    if (status == solver::Status::kSolved) {
      for (int k = 0; k < N; ++k)
        s.plan[static_cast<std::size_t>(k)] = s.solution.u[static_cast<std::size_t>(k)];
      s.plan_offset = 0;
      s.has_plan = true;
      s.u = s.plan[0];
    } else {
      ++counters_.fallbacks;
      if (s.has_plan && s.plan_offset + 1 < horizon) {
        // The shifted previous plan: the input of the stage this control period falls in.
        s.u = s.plan[static_cast<std::size_t>(
            stage_of_period_[static_cast<std::size_t>(++s.plan_offset)])];
      } else {
        // Brake to rest: the acceleration that stops each platform state within a tick.
        ++counters_.braking_fallbacks;
        s.has_plan = false;
        if (m.linear_input >= 0) s.u(m.linear_input) = -s.x(m.velocity) / sample_time_;
        if (m.angular_input >= 0) s.u(m.angular_input) = -s.x(m.rate) / sample_time_;
      }
      // The braking or shifted input within the input bounds.
      s.u = s.u.cwiseMax(s.stage.lbu[0]).cwiseMin(s.stage.ubu[0]);
    }
    if (m.position >= 0)
      cmd[m.linear_axis] = AxisState{s.x(m.position), s.x(m.velocity), s.u(m.linear_input)};
    if (m.angle >= 0)
      cmd[m.angular_axis] = AxisState{s.x(m.angle), s.x(m.rate), s.u(m.angular_input)};
    s.x_next.noalias() = m.Ad * s.x;
    s.x_next.noalias() += m.Bd * s.u;
    s.x = s.x_next;
  }
  if (legs_) measure_leg_linearisation();
  last_.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return cmd;
}

void MpcCueing::write_braking_bounds(Subsystem& s) noexcept {
  const MpcSubsystemModel& m = s.model;
  const int N = layout_.stages;
  // Per axis, the stage-end states of a plan that brakes as hard as the input bounds allow and
  // returns inside the limits (each stage's input the one that stops within the stage, or
  // outside the limits the one that reaches them, clamped): the QP's own dynamics with inputs
  // held over a stage, so that this plan meets the bounds exactly and the QP is feasible.
  const auto widen = [&](int position, int velocity, int input, int position_bound,
                         int velocity_bound) {
    double p = s.x(position), v = s.x(velocity);
    const double lo = s.full_lbx(position_bound), hi = s.full_ubx(position_bound);
    for (int k = 1; k <= N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const double dt = sample_time_ * layout_.stage_periods[ku - 1];
      const double inside = std::clamp(p, lo, hi);
      const double wanted = inside == p ? -v / dt : 2.0 * (inside - p - v * dt) / (dt * dt);
      const double a = std::clamp(wanted, s.stage.lbu[ku - 1](input), s.stage.ubu[ku - 1](input));
      p += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      // Room for the solver's tolerances (it declares infeasible what it meets only to 1e-9).
      const double slack_p = 1e-7 * (1.0 + std::abs(p)), slack_v = 1e-7 * (1.0 + std::abs(v));
      s.lbx_braking[ku](position_bound) = std::min(s.full_lbx(position_bound), p - slack_p);
      s.ubx_braking[ku](position_bound) = std::max(s.full_ubx(position_bound), p + slack_p);
      s.lbx_braking[ku](velocity_bound) = std::min(s.full_lbx(velocity_bound), v - slack_v);
      s.ubx_braking[ku](velocity_bound) = std::max(s.full_ubx(velocity_bound), v + slack_v);
    }
  };
  if (m.position >= 0)
    widen(m.position, m.velocity, m.linear_input, s.bound_position, s.bound_position + 1);
  if (m.angle >= 0) widen(m.angle, m.rate, m.angular_input, s.bound_angle, s.bound_angle + 1);
}

void MpcCueing::predict_leg_trajectories() noexcept {
  // Two trajectories from the last plan, per stage end k = 1..N (a subsystem without a plan
  // solved last tick holds its current state in both):
  // - leg_pose_: the last plan itself at the new stage ends, its piecewise-constant
  //   accelerations integrated exactly from its stage end before (it started a period ago, its
  //   final input continuing past its end). The linearisation of every tick.
  // - leg_pose_reblocked_: the last plan re-blocked onto the new stages, each new stage's input
  //   the one that gives the last plan's velocity at the new stage's end (an average of its
  //   inputs, so within their bounds), integrated from the current state: a trajectory the new
  //   QP can follow exactly (the platform's states are double integrators of its inputs, the
  //   perception states only read them). The linearisation of a tick whose QPs the first one
  //   makes infeasible (step()). Not every tick's: it is not the plan the QP will choose, and
  //   linearised about it the legs' MPC tracked worse and had the envelope alter 568 and 657 of
  //   double-s's 1001 ticks (generic-, dim-hexapod) where the last plan's linearisation has it
  //   alter none.
  for (Subsystem& s : subsystems_) {
    const MpcSubsystemModel& m = s.model;
    const bool planned = s.has_plan && s.plan_offset == 0;
    const auto predict = [&](Axis axis, int position, int velocity, int input) {
      const auto a = static_cast<int>(axis);
      if (!planned) {
        for (int k = 1; k <= layout_.stages; ++k) {
          const auto ku = static_cast<std::size_t>(k);
          leg_pose_[ku][a] = leg_pose_reblocked_[ku][a] = s.x(position);
          leg_rate_[ku][a] = leg_rate_reblocked_[ku][a] = 0.0;
        }
        return;
      }
      double p = s.x(position), v = s.x(velocity);  // the re-blocked plan, from now
      for (int k = 1; k <= layout_.stages; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        const auto from = static_cast<std::size_t>(leg_from_stage_[ku]);
        const double t = leg_from_time_[ku];
        const auto x = s.solution.x[from];  // a view: no copy in the tick
        const double acceleration = s.solution.u[from](input);
        leg_pose_[ku][a] = x(position) + x(velocity) * t + 0.5 * acceleration * t * t;
        leg_rate_[ku][a] = x(velocity) + acceleration * t;
        const double dt = sample_time_ * layout_.stage_periods[ku - 1];
        const double held = std::clamp((leg_rate_[ku][a] - v) / dt, s.stage.lbu[ku - 1](input),
                                       s.stage.ubu[ku - 1](input));
        p += v * dt + 0.5 * held * dt * dt;
        v += held * dt;
        leg_pose_reblocked_[ku][a] = p;
        leg_rate_reblocked_[ku][a] = v;
      }
    };
    if (m.position >= 0) predict(m.linear_axis, m.position, m.velocity, m.linear_input);
    if (m.angle >= 0) predict(m.angular_axis, m.angle, m.rate, m.angular_input);
  }
}

void MpcCueing::linearise_legs(const std::vector<PoseVector>& poses,
                               const std::vector<PoseVector>& rates) noexcept {
  linearised_rates_ = &rates;
  for (int k = 1; k <= layout_.stages; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    legs_->linearise(poses[ku], leg_room_.pose, leg_at_[ku]);
  }
}

void MpcCueing::write_leg_bounds(const LegConstraints& legs, const LegRoom& room,
                                 bool unmargined) noexcept {
  for (int k = 1; k <= layout_.stages; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const PoseBox poses = legs.pose_box(leg_at_[ku], room.pose);
    const PoseBox rates = legs.rate_box(leg_at_[ku], (*linearised_rates_)[ku], room.rate);
    for (Subsystem& s : subsystems_) {
      const MpcSubsystemModel& m = s.model;
      auto lower = unmargined ? s.lbx_unmargined[ku] : s.stage.lbx[ku];  // views
      auto upper = unmargined ? s.ubx_unmargined[ku] : s.stage.ubx[ku];
      const auto bound = [&](Axis axis, int pose_bound, int rate_bound) {
        const auto a = static_cast<int>(axis);
        lower(pose_bound) = poses.lower[a];
        upper(pose_bound) = poses.upper[a];
        lower(rate_bound) = rates.lower[a];
        upper(rate_bound) = rates.upper[a];
      };
      if (m.position >= 0) bound(m.linear_axis, s.bound_position, s.bound_position + 1);
      if (m.angle >= 0) bound(m.angular_axis, s.bound_angle, s.bound_angle + 1);
    }
  }
}

void MpcCueing::measure_leg_linearisation() noexcept {
  for (const Subsystem& s : subsystems_)
    if (last_.status[static_cast<std::size_t>(s.model.kind)] != solver::Status::kSolved) return;
  MpcCounters::LegLinearisation& e = counters_.leg_linearisation;
  for (int k = 1; k <= layout_.stages; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    PoseVector pose = PoseVector::Zero();
    for (const Subsystem& s : subsystems_) {
      const MpcSubsystemModel& m = s.model;
      if (m.position >= 0) pose[static_cast<int>(m.linear_axis)] = s.solution.x[ku](m.position);
      if (m.angle >= 0) pose[static_cast<int>(m.angular_axis)] = s.solution.x[ku](m.angle);
    }
    const LegVector error =
        legs_->predicted_lengths(leg_at_[ku], pose) - legs_->kinematics().leg_lengths(pose);
    e.squared_sum += error.squaredNorm();
    e.samples += kLegs;
    e.max = std::max(e.max, error.cwiseAbs().maxCoeff());
  }
}

void MpcCueing::track_actual(const PlatformCommand& command) noexcept {
  // The platform states of the model follow the command really sent: the same discrete double
  // integrator as the final limiter, p+ = p + v T + a T^2/2, v+ = v + a T.
  const double T = sample_time_;
  for (Subsystem& s : subsystems_) {
    const MpcSubsystemModel& m = s.model;
    const auto follow = [&](Axis axis, int pos, int vel) {
      const AxisState& a = command[axis];
      if (!std::isfinite(a.position) || !std::isfinite(a.velocity) ||
          !std::isfinite(a.acceleration))
        return;
      s.x(pos) = a.position + a.velocity * T + 0.5 * a.acceleration * T * T;
      s.x(vel) = a.velocity + a.acceleration * T;
    };
    if (m.position >= 0) follow(m.linear_axis, m.position, m.velocity);
    if (m.angle >= 0) follow(m.angular_axis, m.angle, m.rate);
  }
}

void MpcCueing::set_warm_start(bool on) noexcept {
  for (Subsystem& s : subsystems_) {
    s.known_qp->settings().warm_start = on;
    if (s.guess_qp) s.guess_qp->settings().warm_start = on;
  }
}

MpcCueing::QpView MpcCueing::last_qp(MpcSubsystemKind kind) const noexcept {
  const Subsystem& s = subsystems_[static_cast<std::size_t>(kind)];
  return {stages(), &s.model, &s.active_data(), &s.x0, &s.stage, &s.solution, &s.qp().info()};
}

}  // namespace mpcue
