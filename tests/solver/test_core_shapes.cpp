// The size-specialised cores (nx = 8, nu = 2 and nx = 4, nu = 1, compile-time block sizes) against
// the generic run-time-size core: each random MCA QP of those shapes is embedded in a larger
// problem with one extra, decoupled, stable state (x_extra+ = 0.5 x_extra, x_extra,0 = 0, unit
// weight), which therefore stays 0 and leaves the solution unchanged, but has a shape the solver
// runs on the generic core. Both must agree, and both must satisfy the KKT conditions; for each
// method.

#include <gtest/gtest.h>

#include <random>

#include "kkt_check.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "random_qp.hpp"

namespace mpcue::solver {
namespace {

using testing::BoundMix;
using testing::make_random_qp;
using testing::RandomQpShape;

QpDump with_extra_state(const QpDump& qp) {
  QpDump big = qp;
  const int n = qp.data.nx(), m = qp.data.nu();
  auto grow = [n](const Eigen::MatrixXd& M, int cols, double corner) {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n + 1, cols);
    G.topLeftCorner(n, M.cols()) = M;
    if (cols == n + 1) G(n, n) = corner;
    return G;
  };
  big.data.A = grow(qp.data.A, n + 1, 0.5);
  big.data.B = grow(qp.data.B, m, 0.0);
  big.data.S = grow(qp.data.S, m, 0.0);
  big.data.Q = grow(qp.data.Q, n + 1, 1.0);
  big.data.P = grow(qp.data.P, n + 1, 1.0);
  big.data.c = Eigen::VectorXd::Zero(n + 1);
  big.data.c.head(n) = qp.data.c;
  if (qp.data.ng() > 0) {
    big.data.Cg = Eigen::MatrixXd::Zero(qp.data.ng(), n + 1);
    big.data.Cg.leftCols(n) = qp.data.Cg;
  } else {
    big.data.Cg = Eigen::MatrixXd::Zero(0, n + 1);
  }
  big.x0 = Eigen::VectorXd::Zero(n + 1);
  big.x0.head(n) = qp.x0;
  big.stage.q = StageVectors(qp.horizon, n + 1);  // the extra state's linear term 0
  for (int k = 0; k < qp.horizon; ++k) big.stage.q[k].head(n) = qp.stage.q[k];
  big.stage.p.conservativeResize(n + 1);
  big.stage.p(n) = 0.0;
  return big;
}

void fixed_match_generic(Method method) {
  std::mt19937 rng(31);
  const BoundMix mixes[] = {BoundMix::kNone, BoundMix::kInputs, BoundMix::kStates, BoundMix::kMixed,
                            BoundMix::kGeneral};
  Settings s;
  s.tol_primal = s.tol_dual = 1e-9;
  s.tol_comp = 1e-11;
  s.acceptable_factor = 1e3;
  s.max_iterations = 60;
  s.method = method;
  for (int trial = 0; trial < 30; ++trial) {
    const bool tilt = trial % 2 == 0;
    RandomQpShape shape{tilt ? 8 : 4, tilt ? 2 : 1, 20 + static_cast<int>(rng() % 81),
                        mixes[trial % 5]};
    const QpDump qp = make_random_qp(rng, shape);
    const QpDump big = with_extra_state(qp);
    QpSolver fixed(qp.data, qp.horizon, s), generic(big.data, big.horizon, s);
    Solution a = make_solution(qp.data, qp.horizon), b = make_solution(big.data, big.horizon);
    ASSERT_EQ(fixed.solve(qp.x0, qp.stage, a), Status::kSolved) << qp.name;
    ASSERT_EQ(generic.solve(big.x0, big.stage, b), Status::kSolved) << qp.name;
    const auto kkt = testing::check_kkt(qp, a);
    EXPECT_LT(kkt.stationarity, 1e-8 * kkt.gradient_scale) << qp.name;
    EXPECT_LT(kkt.bound_violation, 1e-8) << qp.name;
    EXPECT_GE(kkt.min_multiplier, 0.0) << qp.name;
    double du = 0.0, dx = 0.0, scale = 1.0;
    for (int k = 0; k < qp.horizon; ++k) {
      du = std::max(du, (a.u[k] - b.u[k]).cwiseAbs().maxCoeff());
      scale = std::max(scale, a.u[k].cwiseAbs().maxCoeff());
    }
    for (int k = 0; k <= qp.horizon; ++k) {
      dx = std::max(dx, (a.x[k] - b.x[k].head(qp.data.nx())).cwiseAbs().maxCoeff());
      EXPECT_LT(std::abs(b.x[k](qp.data.nx())), 1e-12);
    }
    EXPECT_LT(du / scale, 1e-5) << qp.name << " " << testing::to_string(mixes[trial % 5]);
    EXPECT_LT(dx, 1e-6) << qp.name;
    EXPECT_NEAR(a.objective, b.objective, 1e-9 * std::max(1.0, std::abs(a.objective))) << qp.name;
  }
}

TEST(RiccatiQpCores, FixedSizeCoresMatchGenericCore) {
  fixed_match_generic(Method::kInteriorPoint);
}

TEST(DualActiveSetCores, FixedSizeCoresMatchGenericCore) {
  fixed_match_generic(Method::kDualActiveSet);
}

}  // namespace
}  // namespace mpcue::solver
