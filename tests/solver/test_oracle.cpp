// Correctness against an independent solver: random MCA-shaped QPs are written in the dump
// format, solved here by each method (one Octave run serves both) and by GNU Octave's exact
// active-set `qp` on a condensed formulation (tests/solver/oracle_qp.py, run through
// /usr/bin/python3), and compared.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <random>

#include "kkt_check.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "random_qp.hpp"
#include "support/octave_oracle.hpp"

namespace mpcue::solver {
namespace {

namespace fs = std::filesystem;
using testing::BoundMix;
using testing::rel_diff;

using test_support::OracleResult;
using test_support::OracleRun;
using test_support::read_oracle;

TEST(SolverOracle, BothMethodsMatchOctaveActiveSet) {
  const fs::path dir =
      fs::temp_directory_path() / ("mpcue_solver_oracle_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::mt19937 rng(2024);
  const BoundMix mixes[] = {BoundMix::kStates,  BoundMix::kMixed, BoundMix::kInputs,
                            BoundMix::kGeneral, BoundMix::kWide,  BoundMix::kStates,
                            BoundMix::kMixed,   BoundMix::kNone};
  constexpr int kCount = 120;
  std::vector<QpDump> qps;
  std::vector<Solution> active_set;  // the dual active set's (the dumps hold the interior point's)
  Settings exact;
  exact.method = Method::kDualActiveSet;
  exact.tol_violation = 1e-9;
  exact.warm_start = false;
  Settings s;
  s.tol_primal = 1e-9;
  s.tol_dual = 1e-9;
  // Aim far below what double precision reaches on some problems, and accept the best iterate
  // within 1000x of that: the solutions then are as accurate as the method gets (degenerate
  // bounds, with lam and slack both ~0, need mu ~ 1e-12 for 1e-6 in u).
  s.tol_comp = 1e-12;
  s.acceptable_factor = 1e3;
  s.max_iterations = 60;
  s.warm_start = false;
  s.method = Method::kInteriorPoint;
  for (int i = 0; i < kCount; ++i) {
    testing::RandomQpShape shape{3 + static_cast<int>(rng() % 6), 1 + static_cast<int>(rng() % 2),
                                 20 + static_cast<int>(rng() % 81), mixes[i % 8]};
    QpDump qp = testing::make_random_qp(rng, shape);
    QpSolver solver(qp.data, qp.horizon, s);
    Solution sol = make_solution(qp.data, qp.horizon);
    const Status st = solver.solve(qp.x0, qp.stage, sol);
    ASSERT_EQ(st, Status::kSolved) << qp.name << ": " << to_string(st);
    const auto kkt = testing::check_kkt(qp, sol);
    EXPECT_LT(kkt.stationarity, 1e-8 * std::max(kkt.gradient_scale, 1.0)) << qp.name;
    EXPECT_LT(kkt.bound_violation, 1e-8) << qp.name;
    EXPECT_LT(kkt.complementarity, 1e-7) << qp.name;
    EXPECT_GE(kkt.min_multiplier, 0.0) << qp.name;
    qp.solution = sol;
    QpSolver das(qp.data, qp.horizon, exact);
    Solution exact_sol = make_solution(qp.data, qp.horizon);
    ASSERT_EQ(das.solve(qp.x0, qp.stage, exact_sol), Status::kSolved) << qp.name;
    active_set.push_back(std::move(exact_sol));
    char name[32];
    std::snprintf(name, sizeof name, "qp%03d.qp", i);
    write_qp_dump_file((dir / name).string(), qp);
    qps.push_back(std::move(qp));
  }
  const OracleRun oracle = test_support::run_octave_oracle(dir);
  if (oracle.outcome == OracleRun::Outcome::kUnavailable) {
    fs::remove_all(dir);
    GTEST_SKIP() << "oracle unavailable (python3 with numpy/scipy and octave needed): "
                 << oracle.log;
  }
  ASSERT_EQ(oracle.outcome, OracleRun::Outcome::kSolved) << "oracle failed: " << oracle.log;
  double max_obj = 0.0, max_u = 0.0, max_x = 0.0, max_u_exact = 0.0, max_x_exact = 0.0;
  int compared = 0;
  for (int i = 0; i < kCount; ++i) {
    const QpDump& qp = qps[i];
    char name[32];
    std::snprintf(name, sizeof name, "qp%03d.qp.oracle", i);
    const OracleResult o = read_oracle(dir / name, qp.data.nx(), qp.data.nu(), qp.horizon);
    ASSERT_EQ(o.status, 0) << qp.name << ": Octave qp status " << o.status;
    const Solution& sol = *qp.solution;
    const double dobj =
        std::abs(sol.objective - o.objective) / std::max(1.0, std::abs(o.objective));
    const double du = rel_diff(sol.u, o.u), dx = rel_diff(sol.x, o.x);
    EXPECT_LT(dobj, 1e-6) << qp.name << " objective " << sol.objective << " vs " << o.objective;
    EXPECT_LT(du, 1e-6) << qp.name << " ours-oracle objective " << sol.objective - o.objective;
    EXPECT_LT(dx, 1e-6) << qp.name;
    // The oracle's optimum is never better than ours beyond round-off (ours is feasible).
    max_obj = std::max(max_obj, dobj);
    max_u = std::max(max_u, du);
    max_x = std::max(max_x, dx);
    // The active set's answer is exact: to Octave's accuracy, far inside the 1e-6 of the issue.
    const double du_exact = rel_diff(active_set[static_cast<std::size_t>(i)].u, o.u);
    const double dx_exact = rel_diff(active_set[static_cast<std::size_t>(i)].x, o.x);
    EXPECT_LT(du_exact, 1e-8) << qp.name << " (dual active set)";
    EXPECT_LT(dx_exact, 1e-8) << qp.name << " (dual active set)";
    max_u_exact = std::max(max_u_exact, du_exact);
    max_x_exact = std::max(max_x_exact, dx_exact);
    ++compared;
  }
  std::printf(
      "oracle: %d QPs compared; max relative difference: interior point objective %.2e, "
      "u %.2e, x %.2e; dual active set u %.2e, x %.2e\n",
      compared, max_obj, max_u, max_x, max_u_exact, max_x_exact);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mpcue::solver
