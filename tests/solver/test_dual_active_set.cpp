// Tests of the dual active-set method against independent truth: the KKT conditions of its
// solutions (exact complementarity), the interior point at tight tolerances on the same QPs, a
// dense Cholesky of the working set's Gram block, status codes, allocation freedom and the warm
// start on a receding-horizon sequence. (The comparison with Octave's exact active-set `qp` is in
// test_oracle.cpp, the fixed-size against the generic core in test_core_shapes.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../../src/solver/working_set.hpp"
#include "kkt_check.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "no_allocation.hpp"
#include "random_qp.hpp"

namespace mpcue::solver {
namespace {

using testing::BoundMix;
using testing::make_random_qp;
using testing::RandomQpShape;
using testing::rel_diff;
constexpr double kInf = std::numeric_limits<double>::infinity();

Settings active_set() {
  Settings s;
  s.method = Method::kDualActiveSet;
  s.tol_violation = 1e-9;
  s.warm_start = false;
  return s;
}

Settings tight_interior_point() {
  Settings s;
  s.tol_primal = s.tol_dual = 1e-10;
  s.tol_comp = 1e-12;
  s.acceptable_factor = 1e3;
  s.max_iterations = 80;
  s.warm_start = false;
  return s;
}

TEST(DualActiveSet, SolutionsSatisfyKktExactlyAndMatchTheInteriorPoint) {
  std::mt19937 rng(41);
  const BoundMix mixes[] = {BoundMix::kNone,   BoundMix::kWide,  BoundMix::kInputs,
                            BoundMix::kStates, BoundMix::kMixed, BoundMix::kGeneral};
  for (int trial = 0; trial < 60; ++trial) {
    const RandomQpShape shape{3 + static_cast<int>(rng() % 6), 1 + static_cast<int>(rng() % 2),
                              10 + static_cast<int>(rng() % 91), mixes[trial % 6]};
    const QpDump qp = make_random_qp(rng, shape);
    QpSolver das(qp.data, qp.horizon, active_set());
    RiccatiQpSolver ipm(qp.data, qp.horizon, tight_interior_point());
    EXPECT_EQ(das.method(), Method::kDualActiveSet);
    EXPECT_EQ(ipm.method(), Method::kInteriorPoint);
    Solution a = make_solution(qp.data, qp.horizon), b = a;
    ASSERT_EQ(das.solve(qp.x0, qp.stage, a), Status::kSolved) << qp.name;
    ASSERT_EQ(ipm.solve(qp.x0, qp.stage, b), Status::kSolved) << qp.name;
    const auto kkt = testing::check_kkt(qp, a);
    EXPECT_LT(kkt.stationarity, 1e-9 * kkt.gradient_scale) << qp.name;
    EXPECT_LT(kkt.dynamics, 1e-10) << qp.name;
    EXPECT_LT(kkt.bound_violation, 1e-8) << qp.name;
    // An active set's multipliers sit on rows held exactly at their bounds.
    EXPECT_LT(kkt.complementarity, 1e-9) << qp.name;
    EXPECT_GE(kkt.min_multiplier, 0.0) << qp.name;
    EXPECT_LT(rel_diff(a.u, b.u), 1e-6) << qp.name << " " << testing::to_string(shape.mix);
    EXPECT_LE(a.objective, b.objective + 1e-9 * std::max(1.0, std::abs(b.objective))) << qp.name;
    if (shape.mix == BoundMix::kNone) {
      EXPECT_EQ(das.info().iterations, 0) << "no working-set change without active rows";
    }
  }
}

// Settings::costates off (the MPC's choice): the same x, u, multipliers and objective to the
// last bit, pi zero. On the fixed-size cores (8x2, 4x1) at 20 stages, where the final solution
// comes from the response columns, at 100, where it comes from a second pass, and on the generic
// core.
TEST(DualActiveSet, WithoutCostatesEverythingElseIsTheSameAndPiIsZero) {
  std::mt19937 rng(43);
  int with_rows = 0;
  for (int trial = 0; trial < 36; ++trial) {
    const int nx = trial % 3 == 0 ? 8 : trial % 3 == 1 ? 4 : 5, nu = nx == 8 ? 2 : 1;
    const RandomQpShape shape{nx, nu, trial % 2 == 0 ? 20 : 100,
                              trial % 4 < 2 ? BoundMix::kStates : BoundMix::kMixed};
    const QpDump qp = make_random_qp(rng, shape);
    Settings without = active_set();
    without.costates = false;
    QpSolver full(qp.data, qp.horizon, active_set()), lean(qp.data, qp.horizon, without);
    Solution a = make_solution(qp.data, qp.horizon), b = a;
    b.pi.set_constant(1.0);  // must come back zero
    ASSERT_EQ(full.solve(qp.x0, qp.stage, a), Status::kSolved) << qp.name;
    ASSERT_EQ(lean.solve(qp.x0, qp.stage, b), Status::kSolved) << qp.name;
    EXPECT_EQ(rel_diff(a.x, b.x), 0.0) << qp.name;
    EXPECT_EQ(rel_diff(a.u, b.u), 0.0) << qp.name;
    EXPECT_EQ(rel_diff(a.lam_lbx, b.lam_lbx) + rel_diff(a.lam_ubx, b.lam_ubx), 0.0) << qp.name;
    EXPECT_EQ(rel_diff(a.lam_lbu, b.lam_lbu) + rel_diff(a.lam_ubu, b.lam_ubu), 0.0) << qp.name;
    EXPECT_EQ(a.objective, b.objective) << qp.name;
    EXPECT_EQ(b.pi.flat().cwiseAbs().maxCoeff(), 0.0) << qp.name;
    EXPECT_GT(a.pi.flat().cwiseAbs().maxCoeff(), 0.0) << qp.name;
    const double largest_multiplier =
        std::max({a.lam_lbx.flat().maxCoeff(), a.lam_ubx.flat().maxCoeff(),
                  a.lam_lbu.flat().maxCoeff(), a.lam_ubu.flat().maxCoeff()});
    with_rows += static_cast<int>(largest_multiplier > 0.0);
  }
  EXPECT_GT(with_rows, 18);  // most QPs end with rows in the working set: the paths above ran
}

TEST(DualActiveSet, StageModelsSolveAsTheSharedOnes) {
  std::mt19937 rng(42);
  const QpDump qp = make_random_qp(rng, {8, 2, 40, BoundMix::kMixed});
  QpDump staged = qp;
  staged.data.stage_models = {qp.data.at(0), qp.data.at(0)};
  staged.data.stage_model.assign(40, 0);
  for (int k = 20; k < 40; ++k) staged.data.stage_model[static_cast<std::size_t>(k)] = 1;
  QpSolver a(qp.data, qp.horizon, active_set()), b(staged.data, staged.horizon, active_set());
  Solution sa = make_solution(qp.data, qp.horizon), sb = sa;
  ASSERT_EQ(a.solve(qp.x0, qp.stage, sa), Status::kSolved);
  ASSERT_EQ(b.solve(staged.x0, staged.stage, sb), Status::kSolved);
  EXPECT_LT(rel_diff(sa.u, sb.u), 1e-12);
}

// The same problem solved cold and warm-started, each into its own solution.
struct ColdAndWarm {
  QpSolver cold, warm;
  Solution sc, sw;
  ColdAndWarm(const LqProblemData& d, int N)
      : cold(d, N, active_set()),
        warm(d, N, warm_started()),
        sc(make_solution(d, N)),
        sw(make_solution(d, N)) {}
  static Settings warm_started() {
    Settings s = active_set();
    s.warm_start = true;
    return s;
  }
};

// Stages [first, first + N) of one long problem as a window: inputs within +-2, the first bounded
// state within +-position and the others within +-rate, the terminal weight 5 q.
void fill_window(StageData& window, const QpDump& longqp, int first, double position, double rate) {
  const int N = static_cast<int>(window.q.size());
  for (int k = 0; k < N; ++k) {
    window.q[k] = longqp.stage.q[first + k];
    window.r[k] = longqp.stage.r[first + k];
    window.lbu[k].setConstant(-2.0);
    window.ubu[k].setConstant(2.0);
  }
  for (int k = 1; k <= N; ++k) {
    for (int i = 0; i < longqp.data.nbx(); ++i) {
      window.lbx[k](i) = i == 0 ? -position : -rate;
      window.ubx[k](i) = i == 0 ? position : rate;
    }
  }
  window.p = longqp.stage.q[first + N] * 5.0;
}

// One long problem, a window of N stages sliding by one per tick; the plant is the model.
TEST(DualActiveSet, WarmStartIsExactAndNeedsFewerChanges) {
  std::mt19937 rng(43);
  const int N = 40, ticks = 120;
  const QpDump longqp = make_random_qp(rng, {8, 2, N + ticks + 1, BoundMix::kStates});
  StageData window = make_stage_data(longqp.data, N);
  const auto fill = [&](int tick) { fill_window(window, longqp, tick, 0.3, 1.0); };
  ColdAndWarm both(longqp.data, N);
  auto& [cold, warm, sc, sw] = both;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(longqp.data.nx());
  long changes_cold = 0, changes_warm = 0;
  int active = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    fill(tick);
    warm.shift_warm_start();
    ASSERT_EQ(cold.solve(x0, window, sc), Status::kSolved) << "tick " << tick;
    ASSERT_EQ(warm.solve(x0, window, sw), Status::kSolved) << "tick " << tick;
    EXPECT_LT(rel_diff(sw.u, sc.u), 1e-9) << "tick " << tick;
    changes_cold += cold.info().iterations;
    changes_warm += warm.info().iterations;
    active += cold.info().iterations > 0 ? 1 : 0;
    x0 = sc.x[1];
  }
  std::printf("receding horizon: mean working-set changes cold %.2f, warm %.2f (%d of %d active)\n",
              static_cast<double>(changes_cold) / ticks, static_cast<double>(changes_warm) / ticks,
              active, ticks);
  EXPECT_GT(active, ticks / 4) << "the sequence must exercise the constraints";
  EXPECT_LT(changes_warm * 2, changes_cold);
}

// The MPC's pattern with move blocking: the stage data shift once a block, and in between the
// solves start from the working set the last one ended on, its factor kept (docs/solver.md,
// "Warm start"). x0 moves within a block, and on some ticks the state bounds are lifted right
// after a solve that ended with one active, so a kept row's bound turns infinite. (The answer
// would come out exact even without the rebuild the solver does then: the infinite bound gives
// the row a multiplier of the wrong sign and the start drops it. The check is exactness.)
TEST(DualActiveSet, KeptFactorBetweenShiftsIsExact) {
  std::mt19937 rng(44);
  const int N = 20, block = 5, ticks = 150;
  const QpDump longqp = make_random_qp(rng, {8, 2, N + ticks / block + 1, BoundMix::kStates});
  StageData window = make_stage_data(longqp.data, N);
  const auto fill = [&](int stage, bool lifted) {
    fill_window(window, longqp, stage, lifted ? kInf : 0.1, lifted ? kInf : 0.4);
  };
  ColdAndWarm both(longqp.data, N);
  auto& [cold, warm, sc, sw] = both;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(longqp.data.nx());
  int kept_with_rows = 0;  // ticks between shifts with rows active (the cold solve needs changes)
  int lifts = 0, last_lift = -100;
  bool state_rows_active = false;
  for (int tick = 0; tick < ticks; ++tick) {
    // Lifted right after a solve that ended with a state bound active, between shifts.
    const bool lifted = tick % block != 0 && state_rows_active && tick - last_lift > 15;
    if (lifted) ++lifts, last_lift = tick;
    fill(tick / block, lifted);
    if (tick > 0 && tick % block == 0) warm.shift_warm_start();
    ASSERT_EQ(cold.solve(x0, window, sc), Status::kSolved) << "tick " << tick;
    ASSERT_EQ(warm.solve(x0, window, sw), Status::kSolved) << "tick " << tick;
    EXPECT_LT(rel_diff(sw.u, sc.u), 1e-9) << "tick " << tick;
    EXPECT_LT(rel_diff(sw.x, sc.x), 1e-9) << "tick " << tick;
    kept_with_rows += tick % block != 0 && !lifted && cold.info().iterations > 0 ? 1 : 0;
    state_rows_active = false;
    for (int k = 1; k <= N; ++k)
      state_rows_active |= sc.lam_lbx[k].cwiseMax(sc.lam_ubx[k]).maxCoeff() > 0.0;
    if (!lifted) x0 += 0.2 * (sc.x[1] - x0);  // a fifth of a stage
  }
  EXPECT_GT(kept_with_rows, ticks / 3) << "the sequence must keep active rows between shifts";
  EXPECT_GE(lifts, 4) << "kept rows must lose their bounds on some ticks; lifts " << lifts
                      << " kept " << kept_with_rows;
}

TEST(DualActiveSet, SolveDoesNotAllocate) {
  std::mt19937 rng(44);
  for (BoundMix mix : {BoundMix::kNone, BoundMix::kMixed, BoundMix::kGeneral}) {
    const QpDump qp = make_random_qp(rng, {8, 2, 60, mix});
    const testing::SolveAllocations r = testing::allocations_in_solve(qp, active_set());
    EXPECT_EQ(r.cold, Status::kSolved);
    EXPECT_EQ(r.warm, Status::kSolved);
    EXPECT_EQ(r.allocations, 0) << "allocations in solve() for mix " << testing::to_string(mix);
  }
}

TEST(DualActiveSet, CapOnWorkingSetChangesIsReportedAndLeavesNoWarmStart) {
  std::mt19937 rng(45);
  const QpDump qp = make_random_qp(rng, {6, 1, 50, BoundMix::kStates});
  Settings s = active_set();
  QpSolver free_run(qp.data, qp.horizon, s);
  Solution sol = make_solution(qp.data, qp.horizon);
  ASSERT_EQ(free_run.solve(qp.x0, qp.stage, sol), Status::kSolved);
  const int needed = free_run.info().iterations;
  ASSERT_GE(needed, 2) << "the test needs a QP with several active rows";
  s.max_working_set_changes = needed - 1;
  s.warm_start = true;
  QpSolver capped(qp.data, qp.horizon, s);
  EXPECT_EQ(capped.solve(qp.x0, qp.stage, sol), Status::kMaxIterations);
  EXPECT_EQ(capped.info().iterations, needed - 1);
  for (const auto& xk : sol.x) EXPECT_TRUE(xk.allFinite());
  // Unsolved: the next solve starts cold and, uncapped, takes the full count again.
  capped.settings().max_working_set_changes = 0;
  EXPECT_EQ(capped.solve(qp.x0, qp.stage, sol), Status::kSolved);
  EXPECT_EQ(capped.info().iterations, needed);
}

TEST(DualActiveSet, TimeBudgetIsReported) {
  std::mt19937 rng(46);
  const QpDump qp = make_random_qp(rng, {8, 2, 100, BoundMix::kStates});
  Settings s = active_set();
  s.time_limit_s = 1e-12;
  QpSolver solver(qp.data, qp.horizon, s);
  Solution sol = make_solution(qp.data, qp.horizon);
  EXPECT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kTimeLimit);
}

TEST(DualActiveSet, BadInputsAndContradictoryBounds) {
  std::mt19937 rng(47);
  const QpDump qp = make_random_qp(rng, {4, 1, 20, BoundMix::kStates});
  QpSolver solver(qp.data, qp.horizon, active_set());
  Solution sol = make_solution(qp.data, qp.horizon);
  Eigen::VectorXd bad_x0 = qp.x0;
  bad_x0(0) = std::nan("");
  EXPECT_EQ(solver.solve(bad_x0, qp.stage, sol), Status::kInvalidInput);
  StageData crossed = qp.stage;
  crossed.lbu[3](0) = 1.0;
  crossed.ubu[3](0) = -1.0;
  EXPECT_EQ(solver.solve(qp.x0, crossed, sol), Status::kInfeasible);
  // Reachable only by violating another bound: position pinned above what the input allows.
  StageData unreachable = make_stage_data(qp.data, qp.horizon);
  unreachable.lbu.set_constant(-1e-3);
  unreachable.ubu.set_constant(1e-3);
  unreachable.lbx[1](0) = 10.0;
  EXPECT_EQ(solver.solve(Eigen::VectorXd::Zero(qp.data.nx()), unreachable, sol),
            Status::kInfeasible);
}

TEST(DualActiveSet, EqualBoundsFixTheInput) {
  std::mt19937 rng(48);
  QpDump qp = make_random_qp(rng, {6, 1, 30, BoundMix::kNone});
  for (int k = 10; k < 20; ++k) qp.stage.lbu[k](0) = qp.stage.ubu[k](0) = 0.0;
  QpSolver solver(qp.data, qp.horizon, active_set());
  Solution sol = make_solution(qp.data, qp.horizon);
  ASSERT_EQ(solver.solve(qp.x0, qp.stage, sol), Status::kSolved);
  for (int k = 10; k < 20; ++k) EXPECT_NEAR(sol.u[k](0), 0.0, 1e-12);
  EXPECT_LT(testing::check_kkt(qp, sol).stationarity, 1e-9 * 1e3);
}

TEST(QpSolver, AutoChoosesTheDualActiveSetUnlessTheGramMatrixIsTooLarge) {
  std::mt19937 rng(49);
  const QpDump qp = make_random_qp(rng, {8, 2, 20, BoundMix::kStates});
  EXPECT_EQ(resolve_method(qp.data, 20, Method::kAuto), Method::kDualActiveSet);
  const int rows_per_stage = qp.data.nu() + qp.data.ng() + qp.data.nbx();
  const int too_long = static_cast<int>(kAutoMaxGramRows / rows_per_stage) + 1;
  EXPECT_EQ(resolve_method(qp.data, too_long, Method::kAuto), Method::kInteriorPoint);
  EXPECT_EQ(resolve_method(qp.data, too_long, Method::kDualActiveSet), Method::kDualActiveSet);
  EXPECT_STREQ(to_string(Method::kDualActiveSet), "dual_active_set");
}

// rows x dim standard normal entries.
Eigen::MatrixXd random_matrix(int rows, int dim, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(rows, dim);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dim; ++j) A(i, j) = g(rng);
  return A;
}

// Solves G_WW y = b for a random b through the working set's factor and compares with a dense
// solve of the same block.
void expect_factor_solves(const detail::WorkingSet& ws, const Eigen::MatrixXd& G, std::mt19937& rng,
                          const std::string& what) {
  std::normal_distribution<double> g(0.0, 1.0);
  const int q = ws.size();
  std::vector<double> b(static_cast<std::size_t>(q)), l(b), y(b);
  Eigen::MatrixXd Gw(q, q);
  Eigen::VectorXd bw(q);
  for (int p = 0; p < q; ++p) {
    EXPECT_EQ(ws.position(ws.row(p)), p) << what;
    bw(p) = b[static_cast<std::size_t>(p)] = g(rng);
    for (int r = 0; r < q; ++r) Gw(p, r) = G(ws.row(p), ws.row(r));
  }
  ws.forward_substitute(b.data(), l.data());
  ws.back_substitute(l.data(), y.data());
  const Eigen::VectorXd truth = Gw.llt().solve(bw);
  for (int p = 0; p < q; ++p)
    EXPECT_NEAR(y[static_cast<std::size_t>(p)], truth(p), 1e-8 * (1.0 + truth.norm())) << what;
}

// The working set's factor against a dense Cholesky of the same Gram block, through a random
// sequence of appends and removals.
TEST(WorkingSet, AppendAndRemoveKeepTheCholeskyFactorOfTheGramBlock) {
  std::mt19937 rng(50);
  std::normal_distribution<double> g(0.0, 1.0);
  const int rows = 30, dim = 12;
  const Eigen::MatrixXd A = random_matrix(rows, dim, rng);
  const Eigen::MatrixXd G = A * A.transpose();
  detail::WorkingSet ws(rows, dim);
  std::vector<double> l(dim), b(dim);
  for (int step = 0; step < 200; ++step) {
    const bool remove = ws.size() > 0 && (ws.full() || rng() % 3 == 0);
    if (remove) {
      // With a right-hand side rotated along: its forward substitution for the smaller set.
      const int q = ws.size(), p = static_cast<int>(rng() % static_cast<unsigned>(q));
      std::vector<double> rotated(dim), fresh(dim), kept;
      for (int i = 0; i < q; ++i) b[static_cast<std::size_t>(i)] = g(rng);
      for (int i = 0; i < q; ++i)
        if (i != p) kept.push_back(b[static_cast<std::size_t>(i)]);
      ws.forward_substitute(b.data(), rotated.data());
      ws.remove(p, rotated.data());
      ws.forward_substitute(kept.data(), fresh.data());
      for (int i = 0; i + 1 < q; ++i) {
        EXPECT_NEAR(rotated[static_cast<std::size_t>(i)], fresh[static_cast<std::size_t>(i)],
                    1e-9 * (1.0 + std::abs(fresh[static_cast<std::size_t>(i)])))
            << "step " << step;
      }
    } else {
      int j = static_cast<int>(rng() % rows);
      while (ws.position(j) >= 0) j = (j + 1) % rows;
      const double z = ws.project(G.col(j).data(), j, l.data());
      ws.append(j, 1, l.data(), z);
    }
    expect_factor_solves(ws, G, rng, "step " + std::to_string(step));
  }
}

// A whole set factorised at once (the warm start's path) against a dense Cholesky and the
// row-by-row appends; a row that depends on the others is refused with the set left empty, and
// the factor goes on taking appends and removals.
TEST(WorkingSet, FactoriseAtOnceMatchesDenseCholeskyAndRefusesADependentRow) {
  std::mt19937 rng(51);
  const int rows = 60, dim = 41;
  Eigen::MatrixXd A = random_matrix(rows, dim, rng);
  A.row(7) = 0.5 * A.row(3) - 2.0 * A.row(12);  // row 7 depends on rows 3 and 12
  const Eigen::MatrixXd G = A * A.transpose();
  std::vector<double> l(dim);
  // Every set size a panel of 4 can leave: 1..4 columns in the last panel.
  for (int count : {1, 2, 3, 4, 5, 9, 22, 37, 40}) {
    std::vector<int> set, sides;
    for (int r = 0; static_cast<int>(set.size()) < count; r = (r + 7) % rows) {
      if (r == 7 || std::find(set.begin(), set.end(), r) != set.end()) continue;
      set.push_back(r);
      sides.push_back(r % 2 == 0 ? 1 : -1);
    }
    detail::WorkingSet at_once(rows, dim), by_rows(rows, dim);
    ASSERT_TRUE(at_once.factorise(G, set.data(), sides.data(), count, 1e-12)) << count;
    for (int p = 0; p < count; ++p) {
      const int r = set[static_cast<std::size_t>(p)];
      const double z = by_rows.project(G.col(r).data(), r, l.data());
      by_rows.append(r, sides[static_cast<std::size_t>(p)], l.data(), z);
    }
    ASSERT_EQ(at_once.size(), count);
    for (int p = 0; p < count; ++p) {
      EXPECT_EQ(at_once.row(p), set[static_cast<std::size_t>(p)]);
      EXPECT_EQ(at_once.side(p), sides[static_cast<std::size_t>(p)]);
    }
    expect_factor_solves(at_once, G, rng, "factorised");
    // The same projection of a new row through both factors.
    std::vector<double> l2(dim);
    const double z1 = at_once.project(G.col(59).data(), 59, l.data());
    const double z2 = by_rows.project(G.col(59).data(), 59, l2.data());
    EXPECT_NEAR(z1, z2, 1e-9 * G(59, 59)) << count;
    if (count > 2) {
      at_once.remove(1);
      expect_factor_solves(at_once, G, rng, "after a removal");
    }
  }
  // Row 7 after rows 3 and 12: refused, the set empty; without them it factorises.
  const std::vector<int> dependent{3, 12, 20, 7, 30}, sides(5, 1);
  detail::WorkingSet ws(rows, dim);
  EXPECT_FALSE(ws.factorise(G, dependent.data(), sides.data(), 5, 1e-12));
  EXPECT_EQ(ws.size(), 0);
  EXPECT_EQ(ws.position(3), -1);
  const std::vector<int> independent{20, 7, 30};
  EXPECT_TRUE(ws.factorise(G, independent.data(), sides.data(), 3, 1e-12));
  expect_factor_solves(ws, G, rng, "without the rows it depends on");
  // More rows than the capacity: refused.
  std::vector<int> many(dim + 1);
  for (int i = 0; i <= dim; ++i) many[static_cast<std::size_t>(i)] = i + 8;
  const std::vector<int> many_sides(dim + 1, 1);
  EXPECT_FALSE(ws.factorise(G, many.data(), many_sides.data(), dim + 1, 1e-12));
  EXPECT_EQ(ws.size(), 0);
}

}  // namespace
}  // namespace mpcue::solver
