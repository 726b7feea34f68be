// Non-uniform move blocking ([mpc] block_times, docs/mpc.md): uniform lists plan exactly as
// uniform blocking, each stage's model is the continuous model's exact solution over the stage
// (checked against an independent numerical integration of the ODE), one non-uniform QP against
// GNU Octave's active-set qp, and the limits as a property on the repository's drives with a
// 3 s horizon.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/cueing/preprocessing.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "mpcue/vehicle/scenarios.hpp"
#include "support/allocation_counter.hpp"
#include "support/octave_oracle.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

// 20 stages over 3 s, short first (the list docs/mpc.md measures).
std::vector<double> three_seconds() {
  return {0.01, 0.02, 0.03, 0.04, 0.05, 0.05, 0.05, 0.05, 0.1, 0.1,
          0.1,  0.15, 0.15, 0.2,  0.2,  0.25, 0.3,  0.35, 0.4, 0.4};
}

// A reference that moves every channel, with sustained parts that reach the limits.
CueingReference reference_at(int k) {
  CueingReference r;
  const double t = k * kDt;
  r.specific_force = {2.5 * std::sin(0.9 * t) + (k % 400 < 150 ? 2.0 : 0.0),
                      3.0 * std::sin(1.3 * t + 0.4) + (k % 300 < 120 ? -2.5 : 0.0),
                      0.8 * std::sin(2.1 * t)};
  r.angular_velocity = {0.1 * std::sin(1.7 * t), 0.1 * std::cos(1.1 * t),
                        0.4 * std::sin(0.7 * t) + (k % 250 < 60 ? 0.3 : 0.0)};
  return r;
}

void expect_same_plans(const MpcParameters& a, const MpcParameters& b, int ticks) {
  const PlatformLimits limits = platform_preset("generic-mid");
  MpcCueing x(a, limits, kDt), y(b, limits, kDt);
  ASSERT_EQ(x.stages(), y.stages());
  ASSERT_EQ(x.layout().horizon_periods, y.layout().horizon_periods);
  for (int k = 0; k < ticks; ++k) {
    const PlatformCommand cx = x.step(reference_at(k)), cy = y.step(reference_at(k));
    for (int i = 0; i < kAxes; ++i) {
      ASSERT_EQ(cx.axes[i].position, cy.axes[i].position) << kAxisNames[i] << " tick " << k;
      ASSERT_EQ(cx.axes[i].velocity, cy.axes[i].velocity) << kAxisNames[i] << " tick " << k;
      ASSERT_EQ(cx.axes[i].acceleration, cy.axes[i].acceleration) << kAxisNames[i] << " tick " << k;
    }
  }
  for (int s = 0; s < kMpcSubsystems; ++s) {
    const auto kind = static_cast<MpcSubsystemKind>(s);
    const solver::Solution& ux = *x.last_qp(kind).solution;
    const solver::Solution& uy = *y.last_qp(kind).solution;
    for (std::size_t k = 0; k < ux.u.size(); ++k)
      EXPECT_EQ((ux.u[k] - uy.u[k]).cwiseAbs().maxCoeff(), 0.0) << to_string(kind) << " " << k;
  }
}

TEST(MpcBlocking, UniformListsPlanExactlyAsUniformBlocking) {
  // Today's default (20 stages of 50 ms) written as a list, and no blocking (40 x 10 ms).
  MpcParameters uniform;
  uniform.block_times.clear();
  MpcParameters listed;
  listed.block_times.assign(20, 0.05);
  EXPECT_TRUE(mpc_stage_layout(listed, kDt).uniform());
  expect_same_plans(uniform, listed, 900);
  MpcParameters every;
  every.block_times.clear();
  every.horizon_time = 0.4;
  every.block_time = 0.0;
  MpcParameters ones;
  ones.block_times.assign(40, 0.01);
  expect_same_plans(every, ones, 600);
}

TEST(MpcBlocking, LayoutRoundsEachStageAndRefusesBadLists) {
  MpcParameters p;
  p.block_times = three_seconds();
  const MpcStageLayout l = mpc_stage_layout(p, kDt);
  EXPECT_EQ(l.stages, 20);
  EXPECT_EQ(l.horizon_periods, 300);
  EXPECT_EQ(l.stage_periods.front(), 1);
  EXPECT_EQ(l.stage_periods.back(), 40);
  EXPECT_FALSE(l.uniform());
  const auto refused = [](std::vector<double> list, const std::string& fragment) {
    MpcParameters q;
    q.block_times = std::move(list);
    try {
      (void)mpc_stage_layout(q, kDt);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("[mpc] block_times"), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  };
  refused({0.05}, "at least 2 stages");
  refused({0.05, -0.1}, "entry 2");
  refused({0.05, 0.0}, "positive");
  refused({0.05, NAN}, "positive");
  refused({0.05, 0.004}, "half a control period");
  refused(std::vector<double>(kMaxMpcStages + 1, 0.01), "at most");
  refused(std::vector<double>(100, 5.0), "control periods");
}

// x' = A x + B u with u held, integrated by classical Runge-Kutta in fine steps: independent of
// the product's matrix-exponential discretisation.
Eigen::VectorXd integrate(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, Eigen::VectorXd x,
                          const Eigen::VectorXd& u, double duration) {
  const int steps = static_cast<int>(std::ceil(duration / 2e-4));
  const double h = duration / steps;
  const auto f = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return A * v + B * u; };
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                          k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(MpcBlocking, StageModelsAreTheContinuousSolutionAtTheStageEnds) {
  MpcParameters p;
  p.block_times = three_seconds();
  const PlatformLimits limits = platform_preset("generic-mid");
  MpcCueing mpc(p, limits, kDt);
  for (int k = 0; k < 300; ++k) (void)mpc.step(reference_at(k));
  const std::vector<int>& periods = mpc.layout().stage_periods;
  for (int s = 0; s < kMpcSubsystems; ++s) {
    const auto kind = static_cast<MpcSubsystemKind>(s);
    const MpcQpView v = mpc.last_qp(kind);
    const MpcSubsystemModel& m = *v.model;
    ASSERT_TRUE(v.data->time_varying());
    // The planned trajectory, replayed through the continuous model with each stage's input
    // held for the stage's duration, passes through every planned stage-end state.
    Eigen::VectorXd x = *v.x0;
    double err = 0.0, size = 0.0;
    for (int k = 0; k < v.stages; ++k) {
      const double duration = periods[static_cast<std::size_t>(k)] * kDt;
      x = integrate(m.A, m.B, x, v.solution->u[static_cast<std::size_t>(k)], duration);
      const auto planned = v.solution->x[static_cast<std::size_t>(k) + 1];
      err = std::max(err, (x - planned).cwiseAbs().maxCoeff());
      size = std::max(size, planned.cwiseAbs().maxCoeff());
      x = planned;  // each stage from the planned state: the per-stage error, not its growth
      // The stage cost stands for the stage's duration: Q_k and R_k in proportion to it.
      const solver::LqStageModel sm = v.data->at(k), first = v.data->at(0);
      const double ratio = duration / (periods.front() * kDt);
      EXPECT_LE((sm.Q - ratio * first.Q).norm(), 1e-12 * sm.Q.norm()) << k;
      EXPECT_LE((sm.R - ratio * first.R).norm(), 1e-12 * sm.R.norm()) << k;
    }
    EXPECT_GT(size, 1e-3) << to_string(kind);
    EXPECT_LT(err, 1e-9 * std::max(1.0, size)) << to_string(kind);
  }
}

TEST(MpcBlocking, NonUniformQpAgreesWithOctave) {
  namespace fs = std::filesystem;
  MpcParameters p;
  p.block_times = three_seconds();
  p.prediction = ReferencePrediction::kHold;  // a sustained demand: the limits bind
  const PlatformLimits limits = platform_preset("generic-mid");
  MpcCueing mpc(p, limits, kDt);
  CueingReference ref;
  ref.specific_force = {0.0, 3.0, 0.0};
  ref.angular_velocity = {0.0, 0.0, 0.3};
  for (int k = 0; k < 120; ++k) (void)mpc.step(ref);
  const fs::path dir =
      fs::temp_directory_path() / ("mpcue_blocking_oracle_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<solver::Solution> ours;
  std::vector<solver::QpDump> dumps;
  std::vector<std::string> names;
  for (MpcSubsystemKind kind : {MpcSubsystemKind::kLateralRoll, MpcSubsystemKind::kYaw}) {
    const MpcQpView v = mpc.last_qp(kind);
    solver::QpDump dump{*v.data,  v.stages,     *v.x0,
                        *v.stage, std::nullopt, std::string(to_string(kind))};
    const std::string path = (dir / (std::string(to_string(kind)) + ".qp")).string();
    solver::write_qp_dump_file(path, dump);
    // The dump reads back as the same stage-varying problem: the same solution.
    const solver::QpDump back = solver::read_qp_dump_file(path);
    ASSERT_TRUE(back.data.time_varying());
    solver::Settings tight;
    tight.tol_primal = tight.tol_dual = 1e-10;
    tight.tol_comp = 1e-12;
    tight.max_iterations = 200;
    tight.acceptable_factor = 1e3;
    tight.warm_start = false;
    solver::RiccatiQpSolver qp(back.data, back.horizon, tight);
    solver::Solution sol = solver::make_solution(back.data, back.horizon);
    ASSERT_EQ(qp.solve(back.x0, back.stage, sol), solver::Status::kSolved) << to_string(kind);
    EXPECT_GT(qp.info().n_constraints, 0);
    ours.push_back(sol);
    dumps.push_back(back);
    names.emplace_back(to_string(kind));
  }
  // The limits bind in the lateral QP (else this compares unconstrained solutions only).
  int active = 0;
  for (const auto l : ours[0].lam_ubx) active += (l.array() > 1e-6).count();
  for (const auto l : ours[0].lam_lbx) active += (l.array() > 1e-6).count();
  for (const auto l : ours[0].lam_ubu) active += (l.array() > 1e-6).count();
  for (const auto l : ours[0].lam_lbu) active += (l.array() > 1e-6).count();
  EXPECT_GT(active, 0);

  const test_support::OracleRun oracle = test_support::run_octave_oracle(dir);
  if (oracle.outcome == test_support::OracleRun::Outcome::kUnavailable)
    GTEST_SKIP() << "oracle unavailable (python3 with numpy/scipy and octave needed): "
                 << oracle.log;
  ASSERT_EQ(oracle.outcome, test_support::OracleRun::Outcome::kSolved) << oracle.log;
  for (std::size_t i = 0; i < dumps.size(); ++i) {
    const solver::QpDump& d = dumps[i];
    const std::string& name = names[i];
    const test_support::OracleResult r =
        test_support::read_oracle(dir / (name + ".qp.oracle"), d.data.nx(), d.data.nu(), d.horizon);
    ASSERT_EQ(r.status, 0) << name;
    double du = 0.0, scale = 1.0;
    for (int k = 0; k < d.horizon; ++k) {
      du = std::max(du, (r.u[k] - ours[i].u[k]).cwiseAbs().maxCoeff());
      scale = std::max(scale, ours[i].u[k].cwiseAbs().maxCoeff());
    }
    std::printf(
        "%s: non-uniform QP vs Octave: max |du| / max(1, |u|) %.2g, objective %.12g vs %.12g\n",
        name.c_str(), du / scale, ours[i].objective, r.objective);
    EXPECT_LT(du / scale, 1e-6) << name;
    EXPECT_NEAR(r.objective, ours[i].objective, 1e-6 * std::max(1.0, std::abs(r.objective)))
        << name;
  }
  fs::remove_all(dir);
}

void expect_inside_limits(const std::string& name, const std::vector<VehicleSample>& drive) {
  const PlatformLimits limits = platform_preset("generic-mid");
  for (ReferencePrediction prediction :
       {ReferencePrediction::kDecay, ReferencePrediction::kOracle}) {
    MpcParameters p;
    p.block_times = three_seconds();
    p.prediction = prediction;
    MpcCueing mpc(p, limits, kDt);
    Preprocessor pre(PreprocessingParameters{}, kDt);
    std::vector<CueingReference> refs;
    for (const VehicleSample& s : drive) refs.push_back(pre.step(s));
    for (std::size_t k = 0; k < refs.size(); ++k) {
      mpc.preview(std::span<const CueingReference>(refs).subspan(k + 1), Foresight::kKnown);
      const PlatformCommand cmd = mpc.step(refs[k]);
      for (int i = 0; i < kAxes; ++i)
        ASSERT_TRUE(std::isfinite(cmd.axes[i].position) && std::isfinite(cmd.axes[i].velocity) &&
                    std::isfinite(cmd.axes[i].acceleration))
            << name << " tick " << k;
      ASSERT_TRUE(contains(limits, cmd, 1e-6))
          << name << " " << to_string(prediction) << " tick " << k;
    }
    // Fallbacks are allowed (today's 1 s default has one on the TORCS lap): the property is
    // the limits, fallback or not.
    std::printf("%s %s, 3 s non-uniform: %llu fallbacks\n", name.c_str(),
                std::string(to_string(prediction)).c_str(),
                static_cast<unsigned long long>(mpc.counters().fallbacks));
  }
}

TEST(MpcBlocking, ThreeSecondHorizonStaysInsideTheLimitsOnDoubleS) {
  expect_inside_limits("double-s", run_scenario("double-s", kDt));
}

TEST(MpcBlocking, ThreeSecondHorizonStaysInsideTheLimitsOnTheTorcsLap) {
  const std::filesystem::path log =
      std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(std::filesystem::exists(log)) << log;
  expect_inside_limits("torcs", read_vehicle_log(log).samples);
}

TEST(MpcBlocking, NonUniformTickDoesNotAllocate) {
  MpcParameters p;
  p.block_times = three_seconds();
  MpcCueing mpc(p, platform_preset("generic-mid"), kDt);
  (void)mpc.step(reference_at(0));
  const long before = test_support::allocations();
  for (int k = 1; k < 300; ++k) (void)mpc.step(reference_at(k));
  EXPECT_EQ(test_support::allocations(), before);
}

}  // namespace
}  // namespace mpcue
