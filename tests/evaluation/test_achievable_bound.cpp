// The achievable bound (docs/bound.md) against independent truth: every channel's whole-drive QP
// solved by GNU Octave's exact active-set `qp` on a condensed formulation
// (tests/solver/oracle_qp.py), the limits the MPC respects checked on the optimum directly
// against the platform preset, and the linear-model measure against a plain replay of the
// accelerations through the model.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>

#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/evaluation/achievable_bound.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "support/octave_oracle.hpp"

namespace mpcue {
namespace {

namespace fs = std::filesystem;
constexpr double kDt = 0.01;

// A demanding target for channel c: a sustained step (the workspace cannot hold it) and a
// fast oscillation (the tilt rate cannot follow it), in the channel's units.
std::vector<double> target(int c, int ticks) {
  const double scale = c < 3 ? 2.0 : c < 5 ? 0.15 : 0.6;
  std::vector<double> y(static_cast<std::size_t>(ticks));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    y[static_cast<std::size_t>(k)] =
        scale * ((t > 0.3 ? 1.0 : 0.0) + 0.5 * std::sin(2.0 * std::numbers::pi * 1.3 * t + c));
  }
  return y;
}

BoundSettings settings() {
  BoundSettings s;
  s.sample_time = kDt;
  s.platform = platform_preset("generic-mid");
  return s;
}

// The channel's platform axes from a state and input trajectory (the model's own indices).
std::vector<PlatformCommand> motion(const MpcSubsystemModel& m,
                                    const std::vector<Eigen::VectorXd>& x,
                                    const std::vector<Eigen::VectorXd>& u) {
  std::vector<PlatformCommand> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const bool input = k < u.size();
    if (m.position >= 0)
      out[k][m.linear_axis] = {x[k](m.position), x[k](m.velocity),
                               input ? u[k](m.linear_input) : 0.0};
    if (m.angle >= 0)
      out[k][m.angular_axis] = {x[k](m.angle), x[k](m.rate), input ? u[k](m.angular_input) : 0.0};
  }
  return out;
}

TEST(AchievableBound, EveryChannelMatchesOctaveActiveSetOnAShortDrive) {
  constexpr int kTicks = 80;
  const fs::path dir =
      fs::temp_directory_path() / ("mpcue_bound_oracle_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const BoundSettings s = settings();
  std::vector<ChannelBoundQp> qps;
  std::vector<ChannelBound> bounds;
  for (int c = 0; c < kBoundChannels; ++c) {
    const std::vector<double> y = target(c, kTicks);
    qps.push_back(channel_bound_qp(c, y, s));
    bounds.push_back(channel_bound(c, y, s));
    solver::QpDump dump;
    dump.data = qps.back().data;
    dump.horizon = qps.back().horizon;
    dump.x0 = Eigen::VectorXd::Zero(dump.data.nx());
    dump.stage = qps.back().stage;
    dump.name = "bound channel " + std::to_string(c);
    solver::write_qp_dump_file((dir / ("c" + std::to_string(c) + ".qp")).string(), dump);
  }
  const test_support::OracleRun oracle = test_support::run_octave_oracle(dir);
  if (oracle.outcome == test_support::OracleRun::Outcome::kUnavailable)
    GTEST_SKIP() << "oracle unavailable (python3 with numpy/scipy and octave): " << oracle.log;
  ASSERT_EQ(oracle.outcome, test_support::OracleRun::Outcome::kSolved)
      << "oracle failed: " << oracle.log;
  for (int c = 0; c < kBoundChannels; ++c) {
    const ChannelBoundQp& qp = qps[static_cast<std::size_t>(c)];
    const int N = qp.horizon;
    const test_support::OracleResult o = test_support::read_oracle(
        dir / ("c" + std::to_string(c) + ".qp.oracle"), qp.data.nx(), qp.data.nu(), N);
    const int status = o.status;
    const std::vector<Eigen::VectorXd>& x = o.x;
    const std::vector<Eigen::VectorXd>& u = o.u;
    ASSERT_NE(status, -2) << "channel " << c << ": unreadable oracle output";
    ASSERT_EQ(status, 0) << "channel " << c << ": Octave qp status " << status;
    const std::vector<double> y = target(c, N + 1);
    const double oracle_rmse = linear_model_rmse(c, motion(qp.model, x, u), y, settings());
    const ChannelBound& b = bounds[static_cast<std::size_t>(c)];
    EXPECT_NEAR(b.bound_rmse, oracle_rmse, 1e-6 * std::max(1.0, oracle_rmse)) << "channel " << c;
    // The inputs themselves (the regularised QP is strictly convex: one optimum).
    double du = 0.0, scale = 1.0;
    for (int j = 0; j < N; ++j) {
      const PlatformCommand& p = b.trajectory[static_cast<std::size_t>(j)];
      const Eigen::VectorXd& o = u[static_cast<std::size_t>(j)];
      if (qp.model.linear_input >= 0)
        du =
            std::max(du, std::abs(p[qp.model.linear_axis].acceleration - o(qp.model.linear_input)));
      if (qp.model.angular_input >= 0)
        du = std::max(du,
                      std::abs(p[qp.model.angular_axis].acceleration - o(qp.model.angular_input)));
      scale = std::max(scale, o.cwiseAbs().maxCoeff());
    }
    // To 1e-5: under the 1e-6 regularisation of the inputs the optimum's inputs are determined
    // less sharply than its tracking error (measured: up to 1.3e-6 apart).
    EXPECT_LT(du / scale, 1e-5) << "channel " << c;
    // A real bound: below doing nothing on a target the platform can partly follow.
    EXPECT_LT(b.bound_rmse, 0.9 * b.nothing_rmse) << "channel " << c;
  }
  fs::remove_all(dir);
}

// Asked for far more accuracy than double precision gives (1e-20), each channel's QP stalls (the
// dual residual a long drive reached, 1.4e-5, is the same limit at 10^4 stages); the bound is then
// solved again 100x looser, says the tolerance it met, and is the optimum the default
// tolerance finds (checked against Octave above). With no room to loosen, it fails naming the
// channel and the residuals reached.
TEST(AchievableBound, AStalledSolveIsRetriedLooserAndSaysTheToleranceItMet) {
  BoundSettings strict = settings();
  strict.tolerance = 1e-20;
  for (int c = 0; c < kBoundChannels; ++c) {
    const std::vector<double> y = target(c, 300);
    const ChannelBound b = channel_bound(c, y, strict);
    const ChannelBound reference = channel_bound(c, y, settings());
    EXPECT_GT(b.tolerance, strict.tolerance) << "channel " << c;
    EXPECT_LE(b.tolerance, strict.loosest_tolerance) << "channel " << c;
    EXPECT_NEAR(b.bound_rmse, reference.bound_rmse, 1e-6 * reference.bound_rmse) << "channel " << c;
  }
  BoundSettings no_room = strict;
  no_room.loosest_tolerance = no_room.tolerance;
  try {
    (void)channel_bound(1, target(1, 300), no_room);
    ADD_FAILURE() << "a stalled solve with no room to loosen must fail";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("f_y"), std::string::npos) << what;
    EXPECT_NE(what.find("residuals primal"), std::string::npos) << what;
  }
  BoundSettings inverted = settings();
  inverted.loosest_tolerance = 0.1 * inverted.tolerance;
  EXPECT_THROW((void)channel_bound(0, target(0, 50), inverted), std::invalid_argument);
}

// The tilt trade-off against the per-channel bounds (each checked against Octave above) and
// the properties of a weighted-sum front: weight 0 is the force's own bound, a large weight
// the rate's; neither error falls below its bound; along growing weights the force's error
// grows and the rate's falls; and each point is the best of all the front's motions for its
// own weight (each is a feasible motion, and the point minimises that weighted cost).
TEST(AchievableBound, TheTiltTradeOffRunsFromTheForceBoundToTheRateBound) {
  const BoundSettings s = settings();
  constexpr int kTicks = 300;
  const std::vector<double> weights{0.0, 0.1, 1.0, 10.0, 1e4};
  for (int force = 0; force < 2; ++force) {
    const int rate = tilt_rate_channel(force);
    // The vehicle hardly rotates (a tenth of the demanding target): the force's tilt is what
    // the rate's error is made of.
    const std::vector<double> yf = target(force, kTicks);
    std::vector<double> yr = target(rate, kTicks);
    for (double& v : yr) v *= 0.1;
    const double force_bound = channel_bound(force, yf, s).bound_rmse;
    const double rate_bound = channel_bound(rate, yr, s).bound_rmse;
    const std::vector<TiltTradeOffPoint> front = tilt_trade_off(force, yf, yr, weights, s);
    ASSERT_EQ(front.size(), weights.size());
    EXPECT_NEAR(front.front().force_rmse, force_bound, 1e-4 * force_bound) << force;
    double nf = 0.0, nr = 0.0;
    for (std::size_t k = 0; k < yf.size(); ++k) nf += yf[k] * yf[k], nr += yr[k] * yr[k];
    // Errors compared in units of their target's RMS (the rate's bound is near 0).
    const double force_rms = std::sqrt(nf / kTicks), rate_rms = std::sqrt(nr / kTicks);
    EXPECT_NEAR(front.back().rate_rmse, rate_bound, 1e-2 * rate_rms) << force;
    EXPECT_GT(front.front().rate_rmse, rate_bound + 0.5 * rate_rms)
        << "the channels conflict: " << force;
    const auto cost = [&](double w, const TiltTradeOffPoint& p) {
      return p.force_rmse * p.force_rmse / (nf / kTicks) +
             w * p.rate_rmse * p.rate_rmse / (nr / kTicks);
    };
    for (std::size_t i = 0; i < front.size(); ++i) {
      EXPECT_EQ(front[i].weight, weights[i]);
      EXPECT_GE(front[i].force_rmse, force_bound - 1e-5 * force_rms) << force << " " << i;
      // (to the regularisation: eps = 1e-6 weighs more against the tiny rate target alone)
      EXPECT_GE(front[i].rate_rmse, rate_bound - 1e-3 * rate_rms) << force << " " << i;
      if (i > 0) {
        EXPECT_GE(front[i].force_rmse, front[i - 1].force_rmse - 1e-6 * force_rms) << force << i;
        EXPECT_LE(front[i].rate_rmse, front[i - 1].rate_rmse + 1e-6 * rate_rms) << force << i;
      }
      for (const TiltTradeOffPoint& other : front)
        EXPECT_LE(cost(weights[i], front[i]), cost(weights[i], other) * (1.0 + 1e-5) + 1e-9)
            << force << " " << i;
    }
  }
  const std::vector<double> y = target(1, 50);
  EXPECT_THROW((void)tilt_trade_off(2, y, y, weights, s), std::invalid_argument);
  EXPECT_THROW((void)tilt_trade_off(1, y, target(3, 40), weights, s), std::invalid_argument);
  const std::vector<double> negative{-1.0};
  EXPECT_THROW((void)tilt_trade_off(1, y, y, negative, s), std::invalid_argument);
}

TEST(AchievableBound, TheOptimumStaysInsideTheLimitsTheMpcRespects) {
  const BoundSettings s = settings();
  const PlatformLimits limits = platform_preset("generic-mid");
  const double keep = 1.0 - s.mpc.limit_margin, tol = 1e-7;
  for (int c = 0; c < kBoundChannels; ++c) {
    const ChannelBound b = channel_bound(c, target(c, 400), s);
    bool some_limit_active = false;
    for (const PlatformCommand& cmd : b.trajectory)
      for (int a = 0; a < kAxes; ++a) {
        const AxisLimits& l = limits.axes[static_cast<std::size_t>(a)];
        const AxisState& st = cmd.axes[static_cast<std::size_t>(a)];
        // Roll and pitch rates below the tilt-rate threshold too.
        const double rate =
            (a == 3 || a == 4) ? std::min(l.max_velocity, s.mpc.max_tilt_rate) : l.max_velocity;
        EXPECT_GE(st.position, keep * l.min_position - tol) << c << " axis " << a;
        EXPECT_LE(st.position, keep * l.max_position + tol) << c << " axis " << a;
        EXPECT_LE(std::abs(st.velocity), keep * rate + tol) << c << " axis " << a;
        EXPECT_LE(std::abs(st.acceleration), keep * l.max_acceleration + tol) << c << " axis " << a;
        if (std::abs(st.velocity) > keep * rate - 1e-4 ||
            st.position > keep * l.max_position - 1e-4 ||
            st.position < keep * l.min_position + 1e-4)
          some_limit_active = true;
      }
    // The targets are chosen so that the limits bind: otherwise this test checks nothing.
    EXPECT_TRUE(some_limit_active) << "channel " << c;
  }
}

TEST(AchievableBound, TheLinearMeasureIsTheModelsResponseToADoubleIntegratedMotion) {
  // A motion as the final limiter integrates it (p+ = p + v T + a T^2 / 2, v+ = v + a T): the
  // measure, which takes the platform states from the motion, equals replaying the
  // accelerations alone from rest through the model.
  const BoundSettings s = settings();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr int kTicks = 500;
  std::vector<PlatformCommand> motion(kTicks);
  PlatformCommand state;
  for (int k = 0; k < kTicks; ++k) {
    for (auto& a : state.axes) a.acceleration = noise(rng);
    motion[static_cast<std::size_t>(k)] = state;
    for (auto& a : state.axes) {
      a.position += a.velocity * kDt + 0.5 * a.acceleration * kDt * kDt;
      a.velocity += a.acceleration * kDt;
    }
  }
  for (int c = 0; c < kBoundChannels; ++c) {
    const std::vector<double> y = target(c, kTicks);
    const MpcSubsystemKind kinds[] = {
        MpcSubsystemKind::kLongitudinalPitch, MpcSubsystemKind::kLateralRoll,
        MpcSubsystemKind::kVertical,          MpcSubsystemKind::kLateralRoll,
        MpcSubsystemKind::kLongitudinalPitch, MpcSubsystemKind::kYaw};
    const MpcSubsystemModel m = make_mpc_subsystem(kinds[c], s.vestibular, kDt);
    const Eigen::RowVectorXd& C = c < 3 ? m.perceived_force : m.perceived_rate;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.states());
    double sum = 0.0;
    for (int k = 0; k < kTicks; ++k) {
      const PlatformCommand& p = motion[static_cast<std::size_t>(k)];
      const double e = C.dot(x) - y[static_cast<std::size_t>(k)];
      sum += e * e;
      Eigen::VectorXd u = Eigen::VectorXd::Zero(m.inputs());
      if (m.linear_input >= 0) u(m.linear_input) = p[m.linear_axis].acceleration;
      if (m.angular_input >= 0) u(m.angular_input) = p[m.angular_axis].acceleration;
      x = m.Ad * x + m.Bd * u;
    }
    const double replay = std::sqrt(sum / kTicks);
    EXPECT_NEAR(linear_model_rmse(c, motion, y, s), replay, 1e-9 * std::max(1.0, replay))
        << "channel " << c;
  }
}

TEST(AchievableBound, GapClosedIsZeroForNothingAndOneForTheBound) {
  EXPECT_DOUBLE_EQ(gap_closed(2.0, 1.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(gap_closed(2.0, 1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(gap_closed(2.0, 1.0, 1.5), 0.5);
  EXPECT_TRUE(std::isnan(gap_closed(0.0, 0.0, 0.0)));  // nothing to close
}

TEST(AchievableBound, InvalidInputIsRefusedWithAMessage) {
  const BoundSettings s = settings();
  std::vector<double> y = target(1, 50);
  y[10] = std::nan("");
  EXPECT_THROW((void)channel_bound(1, y, s), std::invalid_argument);
  EXPECT_THROW((void)channel_bound(6, target(1, 50), s), std::invalid_argument);
  std::array<PerceivedSeries, kBoundTargets> targets;
  for (auto& t : targets)
    for (auto& series : t) series = target(0, 50);
  targets[1][3].pop_back();
  EXPECT_THROW((void)achievable_bound(targets, s), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
