#pragma once
// The QP solver for the linear-quadratic optimal control problems of the MPC motion cueing
// algorithm (docs/design.md §3.4; one QP per decoupled subsystem per tick).
//
// The problem (LqProblemData, StageData) is in qp_problem.hpp, the solution in qp_solution.hpp,
// Settings, Method, Status (with the status table) and Info in qp_settings.hpp; this header
// includes them.
//
// Two methods behind one interface, chosen at set-up (Settings::method, docs/solver.md):
//   dual active set   Goldfarb-Idnani on the condensed QP: exact, a few working-set changes per
//                     warm-started solve, O(N nx^2) per Riccati pass plus O(m q) per change;
//                     set-up builds the m x m constraint Gram matrix (m: constraint rows).
//   interior point    Mehrotra predictor-corrector, Newton step by a Riccati recursion,
//                     O(N (nx+nu)^3) per iteration; no Gram matrix.
// Set-up allocates; solve() never allocates, never throws, does no I/O and is bounded by the
// method's cap (Settings::max_working_set_changes / max_iterations) and optionally by a
// wall-clock budget.

#include <memory>

#include "mpcue/solver/qp_problem.hpp"
#include "mpcue/solver/qp_settings.hpp"
#include "mpcue/solver/qp_solution.hpp"

namespace mpcue::solver {

/// The method Settings::method resolves to for this problem (kAuto decided by size).
Method resolve_method(const LqProblemData& data, int horizon, Method method);

class QpSolver {
 public:
  /// Set-up: validates the data (throws std::invalid_argument), allocates all work space,
  /// precomputes the unconstrained Riccati factorisation (and, for the dual active set, the
  /// constraint Gram matrix).
  QpSolver(const LqProblemData& data, int horizon, const Settings& settings = {});
  ~QpSolver();
  QpSolver(QpSolver&&) noexcept;
  QpSolver& operator=(QpSolver&&) noexcept;
  QpSolver(const QpSolver&) = delete;
  QpSolver& operator=(const QpSolver&) = delete;

  /// Solves the QP for initial state x0 and the time-varying data. Never allocates or throws.
  /// `out` must come from make_solution() for the same problem (sizes are checked).
  Status solve(const Eigen::VectorXd& x0, const StageData& stage, Solution& out) noexcept;

  /// Receding horizon: shift the stored warm start by one stage (k+1 -> k) so that the next
  /// solve starts from it. No-op without a previous solve.
  void shift_warm_start() noexcept;
  /// Forget the previous solution (next solve is cold).
  void reset_warm_start() noexcept;

  [[nodiscard]] const Info& info() const noexcept;
  /// The method in use (never kAuto). Changing settings().method after set-up has no effect.
  [[nodiscard]] Method method() const noexcept;
  [[nodiscard]] Settings& settings() noexcept;
  [[nodiscard]] const Settings& settings() const noexcept;
  [[nodiscard]] int horizon() const noexcept;
  [[nodiscard]] const LqProblemData& data() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpcue::solver
