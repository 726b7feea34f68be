// How well can any cueing algorithm track the perceived lateral specific force of a drive inside
// the platform's limits? One QP over the whole drive (one stage per tick, the true future, block 1,
// the MPC's lateral/roll model and limits, washout and input weights ~0) gives the least tracking
// error of the linear model: the bound that no causal algorithm can beat. The MPC's own model
// error against that bound (same model, same reference) must be at least the bound, and the
// bound tells which of issue 3's targets are reachable at all (docs/mpc.md). This QP is built
// here on its own, as a check of the product's channel_bound() (docs/bound.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/cueing/preprocessing.hpp"
#include "mpcue/evaluation/achievable_bound.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/perception/vestibular.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/signals/lti.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "mpcue/vehicle/scenarios.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

struct LateralReference {
  std::vector<CueingReference> references;
  std::vector<double> perceived_force;  // the reference's perceived f_y, per tick
};

LateralReference lateral_reference(const std::vector<VehicleSample>& drive) {
  Preprocessor pre(PreprocessingParameters::side_slip(), kDt);
  const DiscreteStateSpace otolith =
      discretize_zoh(otolith_state_space(VestibularParameters::telban_cardullo(), 1), kDt);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(otolith.Ad.rows());
  LateralReference out;
  for (const VehicleSample& s : drive) {
    const CueingReference r = pre.step(s);
    const double u = r.specific_force.y();
    out.references.push_back(r);
    out.perceived_force.push_back((otolith.C * x)(0) + otolith.D(0, 0) * u);
    x = otolith.Ad * x + otolith.Bd * u;
  }
  return out;
}

// RMS of (perceived platform f_y - perceived reference f_y) of a lateral/roll input sequence
// (a Solution's StageVectors or a std::vector of inputs).
template <typename Inputs>
double model_rmse(const MpcSubsystemModel& m, const Inputs& inputs,
                  const std::vector<double>& perceived_reference) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(m.states());
  double sum = 0.0;
  for (std::size_t k = 0; k < perceived_reference.size(); ++k) {
    const double e = m.perceived_force.dot(x) - perceived_reference[k];
    sum += e * e;
    if (k < inputs.size()) x = m.Ad * x + m.Bd * inputs[k];
  }
  return std::sqrt(sum / static_cast<double>(perceived_reference.size()));
}

void expect_bounded(const std::string& name, const std::vector<VehicleSample>& drive) {
  const LateralReference ref = lateral_reference(drive);
  const int N = static_cast<int>(ref.perceived_force.size()) - 1;
  const PlatformLimits limits = platform_preset("generic-mid");
  const MpcParameters defaults;
  const MpcSubsystemModel m = make_mpc_subsystem(MpcSubsystemKind::kLateralRoll,
                                                 VestibularParameters::telban_cardullo(), kDt);

  solver::LqProblemData data;
  data.A = m.Ad;
  data.B = m.Bd;
  data.c = Eigen::VectorXd::Zero(m.states());
  const double eps = 1e-6;  // washout and input weights ~0: tracking only
  data.Q = m.perceived_force.transpose() * m.perceived_force +
           eps * Eigen::MatrixXd::Identity(m.states(), m.states());
  data.S = Eigen::MatrixXd::Zero(m.states(), m.inputs());
  data.R = eps * Eigen::MatrixXd::Identity(m.inputs(), m.inputs());
  data.P = data.Q;
  data.idxbx = {m.position, m.velocity, m.angle, m.rate};
  data.Cg = Eigen::MatrixXd::Zero(0, m.states());
  data.Dg = Eigen::MatrixXd::Zero(0, m.inputs());
  solver::StageData stage = solver::make_stage_data(data, N);
  const double keep = 1.0 - defaults.limit_margin;
  const AxisLimits& sway = limits[Axis::kSway];
  const AxisLimits& roll = limits[Axis::kRoll];
  for (int k = 0; k <= N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    stage.state_linear_term(i) = -ref.perceived_force[i] * m.perceived_force.transpose();
    stage.lbx[i] << keep * sway.min_position, -keep * sway.max_velocity, keep * roll.min_position,
        -keep * defaults.max_tilt_rate;
    stage.ubx[i] << keep * sway.max_position, keep * sway.max_velocity, keep * roll.max_position,
        keep * defaults.max_tilt_rate;
    if (k < N) {
      stage.lbu[i] << -keep * sway.max_acceleration, -keep * roll.max_acceleration;
      stage.ubu[i] << keep * sway.max_acceleration, keep * roll.max_acceleration;
    }
  }
  solver::Settings settings;
  settings.max_iterations = 100;
  settings.tol_primal = settings.tol_dual = 1e-8;
  settings.tol_comp = 1e-9;
  settings.warm_start = false;
  solver::RiccatiQpSolver qp(data, N, settings);
  solver::Solution best = solver::make_solution(data, N);
  ASSERT_EQ(qp.solve(Eigen::VectorXd::Zero(m.states()), stage, best), solver::Status::kSolved)
      << name;
  const double bound = model_rmse(m, best.u, ref.perceived_force);
  // The product's bound (evaluation/achievable_bound.hpp) builds the same QP on its own: the
  // same optimum.
  BoundSettings bound_settings;
  bound_settings.sample_time = kDt;
  bound_settings.platform = limits;
  const ChannelBound product = channel_bound(1, ref.perceived_force, bound_settings);
  EXPECT_NEAR(product.bound_rmse, bound, 1e-6 * bound) << name;

  // Doing nothing scores the reference's own RMS; the bound must be below it.
  const double nothing = model_rmse(m, std::vector<Eigen::VectorXd>{}, ref.perceived_force);

  // The live MPC (decay prediction) and the oracle, measured the same way: their planned
  // lateral inputs replayed through the same model. Both >= the bound.
  const auto mpc_rmse = [&](ReferencePrediction prediction, int block) {
    MpcParameters p;
    p.block_times.clear();  // uniform stages of `block` periods
    p.prediction = prediction;
    p.block_time = block * kDt;
    MpcCueing mpc(p, limits, kDt);
    std::vector<Eigen::VectorXd> inputs;
    for (std::size_t k = 0; k < ref.references.size(); ++k) {
      mpc.preview(std::span<const CueingReference>(ref.references).subspan(k + 1),
                  Foresight::kKnown);
      const PlatformCommand cmd = mpc.step(ref.references[k]);
      Eigen::VectorXd u(2);
      u << cmd[Axis::kSway].acceleration, cmd[Axis::kRoll].acceleration;
      inputs.push_back(u);
    }
    return model_rmse(m, inputs, ref.perceived_force);
  };
  const int default_block = mpc_stage_layout(defaults, kDt).block_periods;
  const double live = mpc_rmse(ReferencePrediction::kDecay, default_block);
  const double oracle = mpc_rmse(ReferencePrediction::kOracle, 1);
  std::printf(
      "%s perceived f_y RMSE (linear model): nothing %.3f, whole-drive optimum %.3f, "
      "oracle MPC (block 1) %.3f, live MPC (decay, block %d) %.3f\n",
      name.c_str(), nothing, bound, oracle, default_block, live);
  EXPECT_LT(bound, nothing) << name;
  EXPECT_GE(oracle, bound * (1.0 - 1e-6)) << name;
  EXPECT_GE(live, bound * (1.0 - 1e-6)) << name;
  EXPECT_LT(live, nothing) << name;
}

TEST(MpcBound, WholeDriveOptimumBoundsTheLateralTrackingOnDoubleS) {
  expect_bounded("double-s", run_scenario("double-s", kDt));
}

TEST(MpcBound, WholeDriveOptimumBoundsTheLateralTrackingOnTheTorcsLap) {
  const std::filesystem::path log =
      std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(std::filesystem::exists(log)) << "the repository's TORCS lap is missing: " << log;
  expect_bounded("torcs", read_vehicle_log(log).samples);
}

}  // namespace
}  // namespace mpcue
