// Tests of the Riccati interior-point QP solver against independent truth: a dense KKT solve
// for the unconstrained problem, KKT conditions of the constrained solutions, status codes,
// allocation freedom, and the warm start on a receding-horizon sequence.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "kkt_check.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "no_allocation.hpp"
#include "random_qp.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue::solver {
namespace {

using testing::BoundMix;
using testing::make_random_qp;
using testing::RandomQpShape;
using testing::rel_diff;
constexpr double kInf = std::numeric_limits<double>::infinity();

Settings tight() {
  Settings s;
  s.tol_primal = 1e-9;
  s.tol_dual = 1e-9;
  s.tol_comp = 1e-8;
  s.max_iterations = 60;
  s.warm_start = false;
  return s;
}

TEST(RiccatiQp, UnconstrainedEqualsDenseKktSolution) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    RandomQpShape shape{3 + trial % 6, 1 + trial % 2, 10 + 4 * trial, BoundMix::kNone};
    const QpDump qp = make_random_qp(rng, shape);
    RiccatiQpSolver solver(qp.data, qp.horizon, tight());
    Solution sol = make_solution(qp.data, qp.horizon);
    ASSERT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
    EXPECT_EQ(solver.info().iterations, 1);
    StageVectors x, u;
    testing::dense_unconstrained(qp, x, u);
    EXPECT_LT(rel_diff(sol.u, u), 1e-9) << qp.name;
    EXPECT_LT(rel_diff(sol.x, x), 1e-9) << qp.name;
    const double J = evaluate_objective(qp.data, qp.stage, x, u);
    EXPECT_NEAR(sol.objective, J, 1e-9 * std::max(1.0, std::abs(J)));
    const auto kkt = testing::check_kkt(qp, sol);
    EXPECT_LT(kkt.stationarity, 1e-8 * kkt.gradient_scale);
  }
}

TEST(RiccatiQp, InactiveBoundsGiveUnconstrainedSolutionInOneStep) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    RandomQpShape shape{4 + trial % 4, 1 + trial % 2, 40, BoundMix::kNone};
    QpDump qp = make_random_qp(rng, shape);
    StageVectors x, u;
    testing::dense_unconstrained(qp, x, u);
    // Finite bounds just outside the unconstrained optimum: inactive but present.
    for (int k = 0; k < qp.horizon; ++k) {
      qp.stage.lbu[k] = u[k].array() - 0.1;
      qp.stage.ubu[k] = u[k].array() + 0.1;
    }
    RiccatiQpSolver solver(qp.data, qp.horizon, tight());
    Solution sol = make_solution(qp.data, qp.horizon);
    ASSERT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
    EXPECT_EQ(solver.info().iterations, 1);
    EXPECT_LT(rel_diff(sol.u, u), 1e-9);
    // Without the shortcut the interior-point iterations reach the same point.
    Settings s = tight();
    s.unconstrained_shortcut = false;
    RiccatiQpSolver ipm(qp.data, qp.horizon, s);
    ASSERT_EQ(ipm.solve(qp.x0, qp.stage, sol), Status::kSolved);
    EXPECT_LT(rel_diff(sol.u, u), 1e-7);
  }
}

TEST(RiccatiQp, ConstrainedSolutionsSatisfyKkt) {
  std::mt19937 rng(13);
  const BoundMix mixes[] = {BoundMix::kInputs, BoundMix::kStates, BoundMix::kMixed,
                            BoundMix::kGeneral, BoundMix::kWide};
  int total_iterations = 0, count = 0;
  for (int trial = 0; trial < 100; ++trial) {
    RandomQpShape shape{3 + static_cast<int>(rng() % 6), 1 + static_cast<int>(rng() % 2),
                        20 + static_cast<int>(rng() % 81), mixes[trial % 5]};
    const QpDump qp = make_random_qp(rng, shape);
    RiccatiQpSolver solver(qp.data, qp.horizon, tight());
    Solution sol = make_solution(qp.data, qp.horizon);
    const Status status = solver.solve(qp.x0, qp.stage, sol);
    ASSERT_EQ(status, Status::kSolved) << qp.name << " trial " << trial << ": " << to_string(status)
                                       << " after " << solver.info().iterations << " iterations";
    total_iterations += solver.info().iterations;
    ++count;
    const auto kkt = testing::check_kkt(qp, sol);
    EXPECT_LT(kkt.stationarity, 1e-8 * kkt.gradient_scale) << qp.name;
    EXPECT_LT(kkt.dynamics, 1e-9) << qp.name;
    EXPECT_LT(kkt.bound_violation, 1e-8) << qp.name;
    EXPECT_LT(kkt.complementarity, 1e-7) << qp.name;
    EXPECT_GE(kkt.min_multiplier, 0.0) << qp.name;
  }
  std::printf("mean IPM iterations (cold): %.2f over %d QPs\n",
              static_cast<double>(total_iterations) / count, count);
}

TEST(RiccatiQp, StageModelsEqualToTheSharedOnesSolveIdentically) {
  // The stage-varying path (LqProblemData::stage_models) with every stage on a copy of the
  // shared matrices, spread over two identical models, computes what the time-invariant one
  // does, to the bit; stage models out of range or of the wrong count are refused.
  std::mt19937 rng(29);
  const BoundMix mixes[] = {BoundMix::kInputs, BoundMix::kStates, BoundMix::kMixed,
                            BoundMix::kGeneral};
  int solved = 0;
  for (int trial = 0; trial < 20; ++trial) {
    RandomQpShape shape{3 + static_cast<int>(rng() % 6), 1 + static_cast<int>(rng() % 2),
                        10 + static_cast<int>(rng() % 41), mixes[trial % 4]};
    const QpDump qp = make_random_qp(rng, shape);
    LqProblemData varying = qp.data;
    const LqStageModel shared{qp.data.A, qp.data.B, qp.data.Q, qp.data.S, qp.data.R};
    varying.stage_models = {shared, shared};
    for (int k = 0; k < qp.horizon; ++k) varying.stage_model.push_back(k % 2);
    RiccatiQpSolver a(qp.data, qp.horizon, tight()), b(varying, qp.horizon, tight());
    Solution sa = make_solution(qp.data, qp.horizon), sb = make_solution(varying, qp.horizon);
    // Whatever the time-invariant solve ends with (a few hit tight()'s iteration cap), the
    // stage-varying one ends the same way at the same iterate.
    const Status status = a.solve(qp.x0, qp.stage, sa);
    EXPECT_EQ(b.solve(qp.x0, qp.stage, sb), status) << qp.name;
    solved += status == Status::kSolved ? 1 : 0;
    EXPECT_EQ(a.info().iterations, b.info().iterations) << qp.name;
    for (int k = 0; k < qp.horizon; ++k)
      EXPECT_EQ((sa.u[k] - sb.u[k]).cwiseAbs().maxCoeff(), 0.0) << qp.name << " stage " << k;
    EXPECT_EQ(sa.objective, sb.objective) << qp.name;
  }
  EXPECT_GE(solved, 15);
  const QpDump qp = make_random_qp(rng, RandomQpShape{});
  LqProblemData bad = qp.data;
  bad.stage_models = {{qp.data.A, qp.data.B, qp.data.Q, qp.data.S, qp.data.R}};
  bad.stage_model.assign(static_cast<std::size_t>(qp.horizon), 1);  // no model 1
  EXPECT_THROW(RiccatiQpSolver(bad, qp.horizon), std::invalid_argument);
  bad.stage_model.assign(static_cast<std::size_t>(qp.horizon) - 1, 0);  // one entry short
  EXPECT_THROW(RiccatiQpSolver(bad, qp.horizon), std::invalid_argument);
  bad.stage_model.assign(static_cast<std::size_t>(qp.horizon), 0);
  bad.stage_models[0].R = -bad.stage_models[0].R;  // not positive definite
  EXPECT_THROW(RiccatiQpSolver(bad, qp.horizon), std::invalid_argument);
}

TEST(RiccatiQp, SolveDoesNotAllocate) {
  std::mt19937 rng(14);
  for (BoundMix mix : {BoundMix::kNone, BoundMix::kMixed, BoundMix::kGeneral}) {
    const QpDump qp = make_random_qp(rng, {8, 2, 60, mix});
    Settings s = tight();
    s.method = Method::kInteriorPoint;
    const testing::SolveAllocations r = testing::allocations_in_solve(qp, s);
    EXPECT_EQ(r.cold, Status::kSolved);
    EXPECT_EQ(r.warm, Status::kSolved);
    EXPECT_EQ(r.allocations, 0) << "allocations in solve() for mix " << testing::to_string(mix);
  }
  // The counter itself works.
  const long before = mpcue::test_support::allocations();
  auto* p = new std::vector<double>(10);
  delete p;
  EXPECT_GT(mpcue::test_support::allocations(), before);
}

TEST(RiccatiQp, StatusMaxIterations) {
  std::mt19937 rng(15);
  const QpDump qp = make_random_qp(rng, {6, 1, 50, BoundMix::kStates});
  Settings s = tight();
  s.max_iterations = 1;
  RiccatiQpSolver solver(qp.data, qp.horizon, s);
  Solution sol = make_solution(qp.data, qp.horizon);
  EXPECT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kMaxIterations);
  EXPECT_EQ(solver.info().iterations, 1);
  for (const auto& xk : sol.x) EXPECT_TRUE(xk.allFinite());
}

TEST(RiccatiQp, StatusTimeLimit) {
  std::mt19937 rng(16);
  const QpDump qp = make_random_qp(rng, {8, 2, 100, BoundMix::kMixed});
  Settings s = tight();
  s.time_limit_s = 1e-9;
  RiccatiQpSolver solver(qp.data, qp.horizon, s);
  Solution sol = make_solution(qp.data, qp.horizon);
  EXPECT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kTimeLimit);
  EXPECT_LE(solver.info().iterations, 2);
}

TEST(RiccatiQp, NonFiniteDataIsInvalidInput) {
  std::mt19937 rng(17);
  QpDump qp = make_random_qp(rng, {5, 1, 30, BoundMix::kStates});
  RiccatiQpSolver solver(qp.data, qp.horizon, tight());
  Solution sol = make_solution(qp.data, qp.horizon);
  QpDump bad = qp;
  bad.stage.q[7](2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad.x0, bad.stage, sol), Status::kInvalidInput);
  bad = qp;
  bad.stage.lbx[3](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(bad.x0, bad.stage, sol), Status::kInvalidInput);
  bad = qp;
  bad.x0(1) = kInf;
  EXPECT_EQ(solver.solve(bad.x0, bad.stage, sol), Status::kInvalidInput);
  bad = qp;
  bad.stage.q = StageVectors(qp.horizon - 1, qp.data.nx());  // a stage missing
  EXPECT_EQ(solver.solve(bad.x0, bad.stage, sol), Status::kInvalidInput);
  // The solver recovers on good data afterwards.
  EXPECT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
  // Set-up rejects non-finite or inconsistent time-invariant data.
  LqProblemData d = qp.data;
  d.A(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RiccatiQpSolver(d, 10), std::invalid_argument);
  d = qp.data;
  d.R(0, 0) = -1.0;
  EXPECT_THROW(RiccatiQpSolver(d, 10), std::invalid_argument);
}

TEST(RiccatiQp, InfeasibleBoundsAreReported) {
  std::mt19937 rng(18);
  QpDump qp = make_random_qp(rng, {5, 1, 30, BoundMix::kStates});
  RiccatiQpSolver solver(qp.data, qp.horizon, tight());
  Solution sol = make_solution(qp.data, qp.horizon);
  QpDump bad = qp;
  bad.stage.lbu[4](0) = 1.0;
  bad.stage.ubu[4](0) = -1.0;  // lb > ub
  EXPECT_EQ(solver.solve(bad.x0, bad.stage, sol), Status::kInfeasible);

  // Dynamically infeasible: the platform moves at 1 m/s towards a position limit 1 mm ahead
  // and the acceleration is limited to 0.1 m/s^2: it cannot stop in time.
  bad = qp;
  bad.x0.setZero();
  bad.x0(1) = 1.0;
  for (int k = 0; k < bad.horizon; ++k) {
    bad.stage.lbu[k].setConstant(-0.1);
    bad.stage.ubu[k].setConstant(0.1);
  }
  for (int k = 1; k <= bad.horizon; ++k) {
    bad.stage.lbx[k].setConstant(-kInf);
    bad.stage.ubx[k].setConstant(kInf);
    bad.stage.ubx[k](0) = 0.001;
  }
  const Status st = solver.solve(bad.x0, bad.stage, sol);
  EXPECT_EQ(st, Status::kInfeasible) << to_string(st) << " after " << solver.info().iterations;
}

TEST(RiccatiQp, InitialStateOutsideStateBoundsIsAllowed) {
  // State bounds apply at k = 1..N only: x0 beyond the position limit, with enough input
  // authority to come back inside by k = 1, is feasible and solved.
  std::mt19937 rng(19);
  QpDump qp = make_random_qp(rng, {4, 1, 40, BoundMix::kStates});
  qp.x0.setZero();
  qp.x0(0) = 0.2;    // outside [.., ~0.05]
  qp.x0(1) = -20.0;  // moving back fast enough to be inside at k = 1 for any dt
  for (int k = 0; k < qp.horizon; ++k) {
    qp.stage.lbu[k].setConstant(-kInf);
    qp.stage.ubu[k].setConstant(kInf);
  }
  for (int k = 1; k <= qp.horizon; ++k) {
    qp.stage.lbx[k].setConstant(-kInf);
    qp.stage.ubx[k].setConstant(kInf);
    qp.stage.lbx[k](0) = -0.05;
    qp.stage.ubx[k](0) = 0.05;
  }
  RiccatiQpSolver solver(qp.data, qp.horizon, tight());
  Solution sol = make_solution(qp.data, qp.horizon);
  ASSERT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
  const auto kkt = testing::check_kkt(qp, sol);
  EXPECT_LT(kkt.bound_violation, 1e-8);
  EXPECT_LT(kkt.stationarity, 1e-8 * kkt.gradient_scale);
}

TEST(RiccatiQp, EqualBoundsFixTheInput) {
  std::mt19937 rng(20);
  QpDump qp = make_random_qp(rng, {6, 2, 50, BoundMix::kMixed});
  for (int k = 10; k < 20; ++k) {
    qp.stage.lbu[k](0) = 0.0;
    qp.stage.ubu[k](0) = 0.0;
  }
  RiccatiQpSolver solver(qp.data, qp.horizon, tight());
  Solution sol = make_solution(qp.data, qp.horizon);
  const Status st = solver.solve(qp.x0, qp.stage, sol);
  ASSERT_EQ(st, Status::kSolved) << to_string(st);
  for (int k = 10; k < 20; ++k) EXPECT_NEAR(sol.u[k](0), 0.0, 1e-8);
  const auto kkt = testing::check_kkt(qp, sol);
  EXPECT_LT(kkt.stationarity, 1e-8 * kkt.gradient_scale);
}

// A receding-horizon sequence: one long problem, a window of N stages sliding by one per tick,
// the plant being the model (x0 of the next tick is x1 of this plan).
struct Receding {
  QpDump longqp;
  int N;
  StageData window;
  void fill(int tick) {
    for (int k = 0; k < N; ++k) {
      window.q[k] = longqp.stage.q[tick + k];
      window.r[k] = longqp.stage.r[tick + k];
      window.lbu[k] = longqp.stage.lbu[tick + k];
      window.ubu[k] = longqp.stage.ubu[tick + k];
      window.lg[k] = longqp.stage.lg[tick + k];
      window.ug[k] = longqp.stage.ug[tick + k];
    }
    for (int k = 1; k <= N; ++k) {
      window.lbx[k] = longqp.stage.lbx[std::max(1, tick + k)];
      window.ubx[k] = longqp.stage.ubx[std::max(1, tick + k)];
    }
    window.p = longqp.stage.q[tick + N] * 5.0;
  }
};

TEST(RiccatiQp, WarmStartReducesIterationsOnRecedingHorizon) {
  std::mt19937 rng(21);
  const int N = 60, ticks = 80;
  Receding seq{make_random_qp(rng, {6, 1, N + ticks + 1, BoundMix::kStates}), N, {}};
  // Constant limits over the whole run, around rest (recursively feasible in practice):
  // acceleration +-2, position +-0.3, velocity (if bounded) +-1.
  StageData& st = seq.longqp.stage;
  for (int k = 0; k < seq.longqp.horizon; ++k) {
    st.lbu[k].setConstant(-2.0);
    st.ubu[k].setConstant(2.0);
  }
  for (int k = 1; k <= seq.longqp.horizon; ++k) {
    for (int i = 0; i < seq.longqp.data.nbx(); ++i) {
      st.lbx[k](i) = i == 0 ? -0.3 : -1.0;
      st.ubx[k](i) = i == 0 ? 0.3 : 1.0;
    }
  }
  seq.window = make_stage_data(seq.longqp.data, N);
  Settings s = tight();
  s.tol_primal = s.tol_dual = 1e-7;
  s.tol_comp = 1e-8;
  RiccatiQpSolver cold(seq.longqp.data, N, s);
  s.warm_start = true;
  RiccatiQpSolver warm(seq.longqp.data, N, s);
  Solution sc = make_solution(seq.longqp.data, N), sw = sc;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(seq.longqp.data.nx());
  long it_cold = 0, it_warm = 0;
  int solved = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    seq.fill(tick);
    const Status a = cold.solve(x0, seq.window, sc);
    warm.shift_warm_start();
    const Status b = warm.solve(x0, seq.window, sw);
    ASSERT_EQ(a, Status::kSolved) << "tick " << tick;
    ASSERT_EQ(b, Status::kSolved) << "tick " << tick;
    EXPECT_LT(rel_diff(sw.u, sc.u), 1e-4) << "tick " << tick;
    it_cold += cold.info().iterations;
    it_warm += warm.info().iterations;
    ++solved;
    x0 = sc.x[1];
  }
  std::printf("receding horizon: mean iterations cold %.2f, warm %.2f\n",
              static_cast<double>(it_cold) / solved, static_cast<double>(it_warm) / solved);
  EXPECT_LT(it_warm, it_cold);
}

TEST(RiccatiQp, StalledWarmStartRestartsColdAndStillSolves) {
  // A warm start from the solution of a very different QP (linear terms of the opposite sign,
  // 50 times larger) with a restart after 3 iterations: the solve restarts cold and reaches
  // the same KKT point as a cold solve.
  std::mt19937 rng(31);
  for (int trial = 0; trial < 10; ++trial) {
    QpDump qp = make_random_qp(rng, {6 + trial % 3, 1 + trial % 2, 40, BoundMix::kMixed});
    StageData other = qp.stage;
    other.q.flat() *= -50.0;
    other.r.flat() *= -50.0;
    other.p *= -50.0;
    Settings s = tight();
    RiccatiQpSolver cold(qp.data, qp.horizon, s);
    s.warm_start = true;
    s.warm_restart_iterations = 3;
    RiccatiQpSolver warm(qp.data, qp.horizon, s);
    Solution sc = make_solution(qp.data, qp.horizon), sw = sc;
    ASSERT_EQ(cold.solve(qp.x0, qp.stage, sc), Status::kSolved);
    // Solved, so that it leaves its warm start (an unsolved QP leaves none, and the next solve
    // would start cold anyway).
    ASSERT_EQ(warm.solve(qp.x0, other, sw), Status::kSolved) << trial;
    ASSERT_EQ(warm.solve(qp.x0, qp.stage, sw), Status::kSolved) << trial;
    EXPECT_LT(rel_diff(sw.u, sc.u), 1e-6) << trial;
    const auto kkt = testing::check_kkt(qp, sw);
    EXPECT_LT(kkt.bound_violation, 1e-8);
    EXPECT_GE(kkt.min_multiplier, 0.0);
  }
}

TEST(RiccatiQp, AnUnsolvedQpLeavesNoWarmStart) {
  // After a solve stopped at the iteration cap, the next solve starts cold: the same iterations
  // as a fresh solver (the unconverged iterate is a poor start, measured on the MCA's QPs).
  std::mt19937 rng(32);
  const QpDump qp = make_random_qp(rng, {6, 1, 50, BoundMix::kStates});
  Settings s = tight();
  RiccatiQpSolver fresh(qp.data, qp.horizon, s);
  Solution sol = make_solution(qp.data, qp.horizon);
  ASSERT_EQ(fresh.solve(qp.x0, qp.stage, sol), Status::kSolved);
  ASSERT_GT(fresh.info().iterations, 3);
  s.warm_start = true;
  s.max_iterations = 2;
  RiccatiQpSolver capped(qp.data, qp.horizon, s);
  ASSERT_EQ(capped.solve(qp.x0, qp.stage, sol), Status::kMaxIterations);
  capped.settings().max_iterations = 60;
  ASSERT_EQ(capped.solve(qp.x0, qp.stage, sol), Status::kSolved);
  EXPECT_EQ(capped.info().iterations, fresh.info().iterations);
}

TEST(QpDump, RoundTripIsExact) {
  std::mt19937 rng(22);
  for (BoundMix mix : {BoundMix::kNone, BoundMix::kMixed, BoundMix::kGeneral}) {
    QpDump qp = make_random_qp(rng, {7, 2, 25, mix});
    RiccatiQpSolver solver(qp.data, qp.horizon, tight());
    Solution sol = make_solution(qp.data, qp.horizon);
    ASSERT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
    qp.solution = sol;
    std::stringstream ss;
    write_qp_dump(ss, qp);
    const QpDump back = read_qp_dump(ss);
    EXPECT_EQ(back.horizon, qp.horizon);
    EXPECT_EQ(back.data.A, qp.data.A);
    EXPECT_EQ(back.data.B, qp.data.B);
    EXPECT_EQ(back.data.Q, qp.data.Q);
    EXPECT_EQ(back.data.S, qp.data.S);
    EXPECT_EQ(back.data.idxbx, qp.data.idxbx);
    EXPECT_EQ(back.data.ng(), qp.data.ng());
    EXPECT_EQ(back.x0, qp.x0);
    for (int k = 0; k < qp.horizon; ++k) {
      EXPECT_EQ(back.stage.q[k], qp.stage.q[k]);
      EXPECT_EQ(back.stage.lbu[k], qp.stage.lbu[k]);
      EXPECT_EQ(back.stage.ubx[k + 1], qp.stage.ubx[k + 1]);
      EXPECT_EQ(back.stage.lg[k], qp.stage.lg[k]);
    }
    ASSERT_TRUE(back.solution.has_value());
    EXPECT_EQ(back.solution->objective, sol.objective);
    EXPECT_EQ(back.solution->u[3], sol.u[3]);
    // Re-solving the read problem gives the same answer bit for bit.
    RiccatiQpSolver again(back.data, back.horizon, tight());
    Solution sol2 = make_solution(back.data, back.horizon);
    ASSERT_EQ(again.solve(back.x0, back.stage, sol2), Status::kSolved);
    EXPECT_EQ(sol2.objective, sol.objective);
  }
  std::stringstream broken("mpcue_qp 1\nnx 2\nnu 1\nN 3\n");
  EXPECT_THROW(read_qp_dump(broken), std::runtime_error);
}

}  // namespace
}  // namespace mpcue::solver
