#include "mpcue/evaluation/achievable_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/evaluation/metrics.hpp"
#include "mpcue/evaluation/run_metrics.hpp"

namespace mpcue {
namespace {

struct ChannelModel {
  MpcSubsystemKind kind;
  bool force;  // the channel is the subsystem's perceived force (else its perceived rate)
};

ChannelModel channel_model(int channel) {
  switch (channel) {
    case 0:
      return {MpcSubsystemKind::kLongitudinalPitch, true};
    case 1:
      return {MpcSubsystemKind::kLateralRoll, true};
    case 2:
      return {MpcSubsystemKind::kVertical, true};
    case 3:
      return {MpcSubsystemKind::kLateralRoll, false};
    case 4:
      return {MpcSubsystemKind::kLongitudinalPitch, false};
    case 5:
      return {MpcSubsystemKind::kYaw, false};
    default:
      throw std::invalid_argument("bound: channel " + std::to_string(channel) +
                                  " is not one of 0..5 (f_x f_y f_z omega_x omega_y omega_z)");
  }
}

void validate(const BoundSettings& s) {
  if (!(s.sample_time > 0.0) || !std::isfinite(s.sample_time))
    throw std::invalid_argument("bound: the sample time must be positive");
  if (!(s.mpc.limit_margin >= 0.0 && s.mpc.limit_margin < 0.5))
    throw std::invalid_argument("bound: mpc limit_margin must be in [0, 0.5)");
  if (!(s.mpc.max_tilt_rate > 0.0))
    throw std::invalid_argument("bound: mpc max_tilt_rate must be positive");
  if (!(s.regularisation > 0.0) || !(s.tolerance > 0.0) || s.max_iterations < 1)
    throw std::invalid_argument("bound: regularisation, tolerance and max_iterations must be > 0");
  if (!(s.loosest_tolerance >= s.tolerance) || !std::isfinite(s.loosest_tolerance))
    throw std::invalid_argument("bound: loosest_tolerance must be at least tolerance");
}

void validate_target(std::span<const double> target) {
  if (target.size() < 2) throw std::invalid_argument("bound: a drive needs at least 2 ticks");
  for (double v : target)
    if (!std::isfinite(v)) throw std::invalid_argument("bound: the target has non-finite values");
}

// The model's state at a tick: the platform part from the motion, the rest carried on.
void set_platform_states(const MpcSubsystemModel& m, const PlatformCommand& c, Eigen::VectorXd& x) {
  if (m.position >= 0) {
    x(m.position) = c[m.linear_axis].position;
    x(m.velocity) = c[m.linear_axis].velocity;
  }
  if (m.angle >= 0) {
    x(m.angle) = c[m.angular_axis].position;
    x(m.rate) = c[m.angular_axis].velocity;
  }
}

Eigen::VectorXd inputs_of(const MpcSubsystemModel& m, const PlatformCommand& c) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.inputs());
  if (m.linear_input >= 0) u(m.linear_input) = c[m.linear_axis].acceleration;
  if (m.angular_input >= 0) u(m.angular_input) = c[m.angular_axis].acceleration;
  return u;
}

double rms(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

}  // namespace

std::string_view to_string(BoundTarget target) noexcept {
  return target == BoundTarget::kTracking ? "tracking" : "fidelity";
}

namespace {

// One output of a bound's cost: weight (C x - y)^2 per tick.
struct TrackedOutput {
  Eigen::RowVectorXd C;
  std::span<const double> target;
  double weight = 1.0;
};

// The whole-drive QP of one subsystem tracking the given outputs (the channel bound: one; the
// tilt trade-off: a force and a rate).
ChannelBoundQp tracking_qp(MpcSubsystemModel model, std::span<const TrackedOutput> outputs,
                           const BoundSettings& s) {
  ChannelBoundQp qp;
  qp.model = std::move(model);
  const MpcSubsystemModel& m = qp.model;
  const int n = m.states(), nu = m.inputs();
  const std::size_t ticks = outputs.front().target.size();
  qp.horizon = static_cast<int>(ticks) - 1;
  solver::LqProblemData& d = qp.data;
  d.A = m.Ad;
  d.B = m.Bd;
  d.c = Eigen::VectorXd::Zero(n);
  // Sum of w/2 (C x - y)^2 per tick, the constant dropped: Q = sum w C'C, q = -sum w y C'.
  d.Q = s.regularisation * Eigen::MatrixXd::Identity(n, n);
  for (const TrackedOutput& o : outputs) d.Q += o.weight * o.C.transpose() * o.C;
  d.S = Eigen::MatrixXd::Zero(n, nu);
  d.R = s.regularisation * Eigen::MatrixXd::Identity(nu, nu);
  d.P = d.Q;
  const MpcSubsystemBounds bounds = mpc_subsystem_bounds(m, s.platform, s.mpc);
  d.idxbx = bounds.idxbx;
  d.Cg = Eigen::MatrixXd::Zero(0, n);
  d.Dg = Eigen::MatrixXd::Zero(0, nu);
  qp.stage = solver::make_stage_data(d, qp.horizon);
  for (int k = 0; k <= qp.horizon; ++k) {
    const auto i = static_cast<std::size_t>(k);
    auto q = qp.stage.state_linear_term(i);
    q.setZero();
    for (const TrackedOutput& o : outputs) q -= o.weight * o.target[i] * o.C.transpose();
    qp.stage.lbx[i] = bounds.lbx;
    qp.stage.ubx[i] = bounds.ubx;
    if (k < qp.horizon) {
      qp.stage.lbu[i] = bounds.lbu;
      qp.stage.ubu[i] = bounds.ubu;
    }
  }
  return qp;
}

struct SolvedMotion {
  std::vector<PlatformCommand> trajectory;
  solver::Status status = solver::Status::kSolved;
  int iterations = 0;
  double tolerance = 0.0;
};

// Solves a bound's QP from rest; the optimum as platform motion (the subsystem's axes).
SolvedMotion solve_motion(const ChannelBoundQp& qp, const BoundSettings& s, const char* what) {
  const MpcSubsystemModel& m = qp.model;
  SolvedMotion out;
  solver::Solution solution = solver::make_solution(qp.data, qp.horizon);
  // A long drive's QP can stall short of 1e-9 at double precision's accuracy limit (measured: a
  // three-lap dirt-1 log, 10^4 stages, whose f_z starts with a -71 m/s^2 glitch, ends with a
  // dual residual of 1.4e-5): solved again, each time 100x looser, up to loosest_tolerance.
  for (double tolerance = s.tolerance;; tolerance *= 100.0) {
    solver::Settings settings;
    settings.max_iterations = s.max_iterations;
    settings.tol_primal = settings.tol_dual = tolerance;
    settings.tol_comp = 0.1 * tolerance;
    settings.warm_start = false;
    solver::RiccatiQpSolver solver(qp.data, qp.horizon, settings);
    out.status = solver.solve(Eigen::VectorXd::Zero(m.states()), qp.stage, solution);
    out.iterations = solver.info().iterations;
    out.tolerance = tolerance;
    if (out.status == solver::Status::kSolved) break;
    if (tolerance * 100.0 > s.loosest_tolerance * (1.0 + 1e-9)) {
      const solver::Info& info = solver.info();
      char message[240];
      std::snprintf(message, sizeof message,
                    "bound: the whole-drive QP of %s was not solved (%s at tolerance %g after %d "
                    "iterations; residuals primal %.2g, dual %.2g, complementarity %.2g)",
                    what, std::string(solver::to_string(out.status)).c_str(), tolerance,
                    info.iterations, info.res_primal, info.res_dual, info.res_comp);
      throw std::runtime_error(message);
    }
  }
  out.trajectory.assign(static_cast<std::size_t>(qp.horizon) + 1, PlatformCommand{});
  for (std::size_t k = 0; k < out.trajectory.size(); ++k) {
    const auto x = solution.x[k];
    PlatformCommand& c = out.trajectory[k];
    const bool has_input = k < solution.u.size();
    if (m.position >= 0)
      c[m.linear_axis] = {x(m.position), x(m.velocity),
                          has_input ? solution.u[k](m.linear_input) : 0.0};
    if (m.angle >= 0)
      c[m.angular_axis] = {x(m.angle), x(m.rate), has_input ? solution.u[k](m.angular_input) : 0.0};
  }
  return out;
}

const Eigen::RowVectorXd& output_row(const MpcSubsystemModel& m, const ChannelModel& cm) {
  return cm.force ? m.perceived_force : m.perceived_rate;
}

}  // namespace

ChannelBoundQp channel_bound_qp(int channel, std::span<const double> target,
                                const BoundSettings& s) {
  validate(s);
  validate_target(target);
  const ChannelModel cm = channel_model(channel);
  MpcSubsystemModel model = make_mpc_subsystem(cm.kind, s.vestibular, s.sample_time);
  const TrackedOutput output{.C = output_row(model, cm), .target = target};
  return tracking_qp(std::move(model), std::span(&output, 1), s);
}

ChannelBound channel_bound(int channel, std::span<const double> target, const BoundSettings& s) {
  const ChannelBoundQp qp = channel_bound_qp(channel, target, s);
  SolvedMotion solved = solve_motion(qp, s, kChannelNames[static_cast<std::size_t>(channel)]);
  ChannelBound out;
  out.status = solved.status;
  out.iterations = solved.iterations;
  out.tolerance = solved.tolerance;
  out.trajectory = std::move(solved.trajectory);
  out.bound_rmse = linear_model_rmse(channel, out.trajectory, target, s);
  out.nothing_rmse = rms(target);
  return out;
}

int tilt_rate_channel(int force_channel) {
  if (force_channel == 0) return 4;
  if (force_channel == 1) return 3;
  throw std::invalid_argument(
      "bound: the tilt trade-off's force channel is 0 (f_x) or 1 (f_y), not " +
      std::to_string(force_channel));
}

std::vector<TiltTradeOffPoint> tilt_trade_off(int force_channel,
                                              std::span<const double> force_target,
                                              std::span<const double> rate_target,
                                              std::span<const double> weights,
                                              const BoundSettings& s) {
  const int rate_channel = tilt_rate_channel(force_channel);
  validate(s);
  validate_target(force_target);
  validate_target(rate_target);
  if (rate_target.size() != force_target.size())
    throw std::invalid_argument("bound: the tilt trade-off's targets differ in length");
  for (double w : weights)
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("bound: a tilt trade-off weight must be finite and >= 0");
  // Each error normalised by its target's RMS, so that lambda is a pure number: lambda = 1
  // weighs a rate error of the rate's RMS as a force error of the force's RMS.
  const double force_scale = std::max(rms(force_target), 1e-12);
  const double rate_scale = std::max(rms(rate_target), 1e-12);
  const ChannelModel fm = channel_model(force_channel), rm = channel_model(rate_channel);
  const MpcSubsystemModel model = make_mpc_subsystem(fm.kind, s.vestibular, s.sample_time);
  const std::string what = std::string("the tilt trade-off of ") +
                           kChannelNames[static_cast<std::size_t>(force_channel)];
  std::vector<TiltTradeOffPoint> front;
  front.reserve(weights.size());
  for (double lambda : weights) {
    const std::array<TrackedOutput, 2> outputs{
        TrackedOutput{.C = output_row(model, fm),
                      .target = force_target,
                      .weight = 1.0 / (force_scale * force_scale)},
        TrackedOutput{.C = output_row(model, rm),
                      .target = rate_target,
                      .weight = lambda / (rate_scale * rate_scale)}};
    const ChannelBoundQp qp = tracking_qp(model, outputs, s);
    const SolvedMotion solved = solve_motion(qp, s, what.c_str());
    front.push_back(
        {.weight = lambda,
         .force_rmse = linear_model_rmse(force_channel, solved.trajectory, force_target, s),
         .rate_rmse = linear_model_rmse(rate_channel, solved.trajectory, rate_target, s)});
  }
  return front;
}

double AchievableBound::tolerance_met() const noexcept {
  double loosest = 0.0;
  for (const auto& target : channels)
    for (const ChannelBound& c : target) loosest = std::max(loosest, c.tolerance);
  return loosest;
}

std::vector<double> linear_model_errors(int channel, std::span<const PlatformCommand> motion,
                                        std::span<const double> target, const BoundSettings& s) {
  if (motion.size() != target.size())
    throw std::invalid_argument("bound: the motion and the target differ in length");
  const ChannelModel cm = channel_model(channel);
  const MpcSubsystemModel m = make_mpc_subsystem(cm.kind, s.vestibular, s.sample_time);
  const Eigen::RowVectorXd& C = cm.force ? m.perceived_force : m.perceived_rate;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.states());
  std::vector<double> errors(motion.size());
  for (std::size_t k = 0; k < motion.size(); ++k) {
    set_platform_states(m, motion[k], x);
    errors[k] = C.dot(x) - target[k];
    x = m.Ad * x + m.Bd * inputs_of(m, motion[k]);
  }
  return errors;
}

double linear_model_rmse(int channel, std::span<const PlatformCommand> motion,
                         std::span<const double> target, const BoundSettings& s) {
  return rms(linear_model_errors(channel, motion, target, s));
}

double gap_closed(double nothing_rmse, double bound_rmse, double run_rmse) noexcept {
  const double gap = nothing_rmse - bound_rmse;
  if (!(gap > 1e-9 * nothing_rmse) || !std::isfinite(run_rmse)) return std::nan("");
  return (nothing_rmse - run_rmse) / gap;
}

AchievableBound achievable_bound(const std::array<PerceivedSeries, kBoundTargets>& targets,
                                 const BoundSettings& settings,
                                 const std::optional<HexapodGeometry>& hexapod,
                                 const BoundProgress& progress) {
  validate(settings);
  const std::size_t ticks = targets[0][0].size();
  for (const PerceivedSeries& t : targets)
    for (const std::vector<double>& series : t)
      if (series.size() != ticks)
        throw std::invalid_argument("bound: the target series differ in length");
  AchievableBound out;
  out.settings = settings;
  const auto start = std::chrono::steady_clock::now();
  int done = 0;
  constexpr int total = kBoundTargets * kBoundChannels;
  for (int t = 0; t < kBoundTargets; ++t)
    for (int c = 0; c < kBoundChannels; ++c) {
      out.channels[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)] = channel_bound(
          c, targets[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)], settings);
      if (progress) progress(++done, total);
    }
  if (!settings.trade_off_weights.empty())
    for (int force = 0; force < 2; ++force)
      out.tilt_trade_off[static_cast<std::size_t>(force)] =
          tilt_trade_off(force, targets[0][static_cast<std::size_t>(force)],
                         targets[1][static_cast<std::size_t>(tilt_rate_channel(force))],
                         settings.trade_off_weights, settings);
  out.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::optional<HexapodKinematics> kinematics;
  if (hexapod) kinematics.emplace(*hexapod);
  for (int t = 0; t < kBoundTargets; ++t) {
    const auto& ch = out.channels[static_cast<std::size_t>(t)];
    std::vector<PlatformCommand>& joint = out.joint[static_cast<std::size_t>(t)];
    joint.assign(ticks, PlatformCommand{});
    for (std::size_t k = 0; k < ticks; ++k) {
      PlatformCommand& j = joint[k];
      j[Axis::kSurge] = ch[0].trajectory[k][Axis::kSurge];
      j[Axis::kPitch] = ch[0].trajectory[k][Axis::kPitch];
      j[Axis::kSway] = ch[1].trajectory[k][Axis::kSway];
      j[Axis::kRoll] = ch[1].trajectory[k][Axis::kRoll];
      j[Axis::kHeave] = ch[2].trajectory[k][Axis::kHeave];
      j[Axis::kYaw] = ch[5].trajectory[k][Axis::kYaw];
    }
    // The joint motion through the evaluation's own chain (full kinematics, the vestibular
    // system), as a run's platform is measured.
    VestibularSystem perception(settings.vestibular, settings.sample_time);
    std::array<std::vector<double>, kBoundChannels> perceived;
    for (auto& p : perceived) p.reserve(ticks);
    std::size_t outside = 0;
    for (const PlatformCommand& j : joint) {
      const HeadMotion head = platform_motion_at_head(j);
      const PerceivedMotion p = perception.step(head.specific_force, head.angular_velocity);
      for (int c = 0; c < 3; ++c) {
        perceived[static_cast<std::size_t>(c)].push_back(p.specific_force[c]);
        perceived[static_cast<std::size_t>(3 + c)].push_back(p.angular_velocity[c]);
      }
      if (kinematics) {
        const LegStates legs = kinematics->legs(j);
        for (int i = 0; i < kLegs; ++i) {
          const ActuatorLimits& a = hexapod->actuators[static_cast<std::size_t>(i)];
          const LegState& l = legs[static_cast<std::size_t>(i)];
          constexpr double kTolerance = 1e-9;
          if (!(l.length >= a.min_length - kTolerance && l.length <= a.max_length + kTolerance &&
                std::abs(l.velocity) <= a.max_velocity + kTolerance &&
                std::abs(l.acceleration) <= a.max_acceleration + kTolerance)) {
            ++outside;
            break;
          }
        }
      }
    }
    for (int c = 0; c < kBoundChannels; ++c)
      out.joint_rmse[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)] =
          rmse(perceived[static_cast<std::size_t>(c)],
               targets[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)]);
    if (kinematics) out.joint_ticks_outside_legs[static_cast<std::size_t>(t)] = outside;
  }
  return out;
}

}  // namespace mpcue
