#pragma once
// The no-allocation check of the solver tests: the global allocations (counted by
// tests/support/allocation_counter.cpp) during a cold solve, the receding-horizon shift and a
// warm solve, the path a real-time tick takes.

#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue::solver::testing {

struct SolveAllocations {
  Status cold = Status::kInvalidInput, warm = Status::kInvalidInput;
  long allocations = 0;  ///< in the two solve() calls and shift_warm_start()
};

/// Set-up (which may allocate) outside the count; warm start on and a time limit set, so that
/// the clock path runs too.
inline SolveAllocations allocations_in_solve(const QpDump& qp, Settings settings) {
  settings.warm_start = true;
  settings.time_limit_s = 10.0;
  QpSolver solver(qp.data, qp.horizon, settings);
  Solution sol = make_solution(qp.data, qp.horizon);
  SolveAllocations r;
  const long before = mpcue::test_support::allocations();
  r.cold = solver.solve(qp.x0, qp.stage, sol);
  solver.shift_warm_start();
  r.warm = solver.solve(qp.x0, qp.stage, sol);
  r.allocations = mpcue::test_support::allocations() - before;
  return r;
}

}  // namespace mpcue::solver::testing
