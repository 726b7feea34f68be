// The solver at its capacities, the coupled hexapod QP's size (24 states, 6 inputs, 12 general
// rows per stage; docs/solver.md): both methods against GNU Octave's exact active-set `qp` (the
// oracle of test_oracle.cpp), the sizes just above the capacities refused at set-up with one
// line, and no allocation in solve() at that size.

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "kkt_check.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "no_allocation.hpp"
#include "random_qp.hpp"
#include "support/octave_oracle.hpp"

namespace mpcue::solver {
namespace {

namespace fs = std::filesystem;
using testing::make_coupled_qp;
using testing::rel_diff;

Settings exact_active_set() {
  Settings s;
  s.method = Method::kDualActiveSet;
  s.warm_start = false;
  return s;
}

// As tight as test_oracle.cpp's: the best iterate the interior point reaches in double precision.
Settings tight_interior_point() {
  Settings s;
  s.method = Method::kInteriorPoint;
  s.tol_primal = s.tol_dual = 1e-9;
  s.tol_comp = 1e-12;
  s.acceptable_factor = 1e3;
  s.max_iterations = 60;
  s.warm_start = false;
  return s;
}

// Rows whose multiplier is nonzero: inputs, general rows, state bounds.
struct Active {
  int inputs = 0, general = 0, states = 0;
};
Active active_rows(const Solution& s) {
  Active a;
  const auto count = [](const StageVectors& lo, const StageVectors& hi) {
    int n = 0;
    for (std::size_t k = 0; k < lo.size(); ++k)
      n += static_cast<int>((lo[k].array() > 0.0).count() + (hi[k].array() > 0.0).count());
    return n;
  };
  a.inputs = count(s.lam_lbu, s.lam_ubu);
  a.general = count(s.lam_lg, s.lam_ug);
  a.states = count(s.lam_lbx, s.lam_ubx);
  return a;
}

TEST(SolverCoupledSize, BothMethodsMatchOctaveAtTheCapacities) {
  const fs::path dir =
      fs::temp_directory_path() / ("mpcue_solver_coupled_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::mt19937 rng(1414);
  const int horizons[] = {10, 15, 20, 20};
  std::vector<QpDump> qps;
  std::vector<Solution> interior;  // the dumps hold the dual active set's
  for (std::size_t i = 0; i < std::size(horizons); ++i) {
    QpDump qp = make_coupled_qp(rng, horizons[i]);
    ASSERT_EQ(qp.data.nx(), kMaxStates);
    ASSERT_EQ(qp.data.nu(), kMaxInputs);
    ASSERT_EQ(qp.data.ng(), kMaxGeneralConstraints);
    char suffix[8];
    std::snprintf(suffix, sizeof suffix, "_%zu", i);  // not string +: GCC 12 -Wrestrict
    qp.name.append(suffix);
    QpSolver das(qp.data, qp.horizon, exact_active_set());
    QpSolver ipm(qp.data, qp.horizon, tight_interior_point());
    Solution a = make_solution(qp.data, qp.horizon), b = make_solution(qp.data, qp.horizon);
    ASSERT_EQ(das.solve(qp.x0, qp.stage, a), Status::kSolved) << qp.name;
    ASSERT_EQ(ipm.solve(qp.x0, qp.stage, b), Status::kSolved)
        << qp.name << " after " << ipm.info().iterations << " iterations";
    for (const Solution* sol : {&a, &b}) {
      const auto kkt = testing::check_kkt(qp, *sol);
      // The interior point's answer may be its best iterate, accepted within acceptable_factor
      // (1e3) of tol_dual (1e-9); the active set's is exact.
      const double stationarity = sol == &a ? 1e-8 : 1e-6;
      EXPECT_LT(kkt.stationarity, stationarity * std::max(kkt.gradient_scale, 1.0)) << qp.name;
      EXPECT_LT(kkt.bound_violation, 1e-8) << qp.name;
      EXPECT_LT(kkt.dynamics, 1e-10) << qp.name;
      EXPECT_GE(kkt.min_multiplier, 0.0) << qp.name;
    }
    // The QP must exercise every kind of row, the general ones most.
    const Active act = active_rows(a);
    std::printf(
        "%s: active rows: %d inputs, %d general, %d states; %d working-set changes, %d "
        "interior-point iterations\n",
        qp.name.c_str(), act.inputs, act.general, act.states, das.info().iterations,
        ipm.info().iterations);
    EXPECT_GT(act.inputs, 0) << qp.name;
    EXPECT_GE(act.general, qp.horizon) << qp.name;
    EXPECT_GT(act.states, 0) << qp.name;
    qp.solution = a;
    write_qp_dump_file((dir / (qp.name + ".qp")).string(), qp);
    interior.push_back(std::move(b));
    qps.push_back(std::move(qp));
  }
  const test_support::OracleRun oracle = test_support::run_octave_oracle(dir);
  if (oracle.outcome == test_support::OracleRun::Outcome::kUnavailable) {
    fs::remove_all(dir);
    GTEST_SKIP() << "oracle unavailable (python3 with numpy/scipy and octave needed): "
                 << oracle.log;
  }
  ASSERT_EQ(oracle.outcome, test_support::OracleRun::Outcome::kSolved)
      << "oracle failed: " << oracle.log;
  for (std::size_t i = 0; i < qps.size(); ++i) {
    const QpDump& qp = qps[i];
    const test_support::OracleResult o = test_support::read_oracle(
        dir / (qp.name + ".qp.oracle"), qp.data.nx(), qp.data.nu(), qp.horizon);
    ASSERT_EQ(o.status, 0) << qp.name << ": Octave qp status " << o.status;
    const double du_das = rel_diff(qp.solution->u, o.u), du_ipm = rel_diff(interior[i].u, o.u);
    const double dx_das = rel_diff(qp.solution->x, o.x), dx_ipm = rel_diff(interior[i].x, o.x);
    std::printf("%s: max relative |du| vs Octave: dual active set %.2e, interior point %.2e\n",
                qp.name.c_str(), du_das, du_ipm);
    EXPECT_LT(du_das, 1e-6) << qp.name << " (dual active set)";
    EXPECT_LT(du_ipm, 1e-6) << qp.name << " (interior point)";
    EXPECT_LT(dx_das, 1e-6) << qp.name << " (dual active set)";
    EXPECT_LT(dx_ipm, 1e-6) << qp.name << " (interior point)";
    EXPECT_NEAR(qp.solution->objective, o.objective, 1e-7 * std::max(1.0, std::abs(o.objective)))
        << qp.name;
  }
  fs::remove_all(dir);
}

// A valid problem of the given size: stable, decoupled, unconstrained but for ng general rows.
LqProblemData sized(int nx, int nu, int ng) {
  LqProblemData d;
  d.A = 0.5 * Eigen::MatrixXd::Identity(nx, nx);
  d.B = Eigen::MatrixXd::Ones(nx, nu);
  d.c = Eigen::VectorXd::Zero(nx);
  d.Q = d.P = Eigen::MatrixXd::Identity(nx, nx);
  d.S = Eigen::MatrixXd::Zero(nx, nu);
  d.R = Eigen::MatrixXd::Identity(nu, nu);
  d.Cg = Eigen::MatrixXd::Ones(ng, nx);
  d.Dg = Eigen::MatrixXd::Ones(ng, nu);
  return d;
}

// The set-up's message for a problem, "" if it is accepted.
std::string refusal(const LqProblemData& d, Method method) {
  Settings s;
  s.method = method;
  try {
    QpSolver solver(d, 10, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SolverCoupledSize, SizesAboveTheCapacitiesAreRefusedWithOneLine) {
  ASSERT_EQ(kMaxStates, 24);
  ASSERT_EQ(kMaxInputs, 6);
  ASSERT_EQ(kMaxGeneralConstraints, 12);
  struct Case {
    int nx, nu, ng;
    const char* says;  // the size given, then the capacity
    const char* capacity;
  };
  const Case too_large[] = {{25, 6, 12, "nx = 25", "1..24"},
                            {24, 7, 12, "nu = 7", "1..6"},
                            {24, 6, 13, "ng = 13", "at most 12"}};
  for (Method method : {Method::kDualActiveSet, Method::kInteriorPoint}) {
    EXPECT_EQ(refusal(sized(24, 6, 12), method), "") << to_string(method);
    for (const Case& c : too_large) {
      const std::string what = refusal(sized(c.nx, c.nu, c.ng), method);
      EXPECT_NE(what.find(c.says), std::string::npos) << what;
      EXPECT_NE(what.find(c.capacity), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_EQ(what.rfind("LqProblemData: ", 0), 0u) << what;
    }
  }
}

TEST(SolverCoupledSize, SolveDoesNotAllocate) {
  std::mt19937 rng(1415);
  const QpDump qp = make_coupled_qp(rng, 20);
  for (Settings s : {exact_active_set(), tight_interior_point()}) {
    const testing::SolveAllocations r = testing::allocations_in_solve(qp, s);
    EXPECT_EQ(r.cold, Status::kSolved) << to_string(s.method);
    EXPECT_EQ(r.warm, Status::kSolved) << to_string(s.method);
    EXPECT_EQ(r.allocations, 0) << "allocations in solve() with " << to_string(s.method);
  }
}

}  // namespace
}  // namespace mpcue::solver
