#pragma once
// Structure-exploiting QP solver for the linear-quadratic optimal control problems of the MPC
// motion cueing algorithm (docs/design.md §3.4; one QP per decoupled subsystem per tick).
//
// The problem (LqProblemData, StageData) is in qp_problem.hpp, the solution in qp_solution.hpp,
// Settings, Status (with the status table) and Info in qp_settings.hpp; this header includes them.
//
// Method: primal-dual interior point (Mehrotra predictor-corrector) whose Newton system is solved
// by a Riccati recursion over the stages, O(N (nx+nu)^3) per iteration; see docs/solver.md.
// Set-up allocates; solve() never allocates, never throws, does no I/O and is bounded by
// Settings::max_iterations (and optionally by a wall-clock budget).

#include <memory>

#include "mpcue/solver/qp_problem.hpp"
#include "mpcue/solver/qp_settings.hpp"
#include "mpcue/solver/qp_solution.hpp"

namespace mpcue::solver {

class RiccatiQpSolver {
 public:
  /// Set-up: validates the data (throws std::invalid_argument), allocates all work space,
  /// precomputes the unconstrained Riccati factorisation.
  RiccatiQpSolver(const LqProblemData& data, int horizon, const Settings& settings = {});
  ~RiccatiQpSolver();
  RiccatiQpSolver(RiccatiQpSolver&&) noexcept;
  RiccatiQpSolver& operator=(RiccatiQpSolver&&) noexcept;
  RiccatiQpSolver(const RiccatiQpSolver&) = delete;
  RiccatiQpSolver& operator=(const RiccatiQpSolver&) = delete;

  /// Solves the QP for initial state x0 and the time-varying data. Never allocates or throws.
  /// `out` must come from make_solution() for the same problem (sizes are checked).
  Status solve(const Eigen::VectorXd& x0, const StageData& stage, Solution& out) noexcept;

  /// Receding horizon: shift the stored primal-dual iterate by one stage (k+1 -> k, the last
  /// stage repeated) so that the next solve starts from it. No-op without a previous solve.
  void shift_warm_start() noexcept;
  /// Forget the previous solution (next solve is cold).
  void reset_warm_start() noexcept;

  [[nodiscard]] const Info& info() const noexcept;
  [[nodiscard]] Settings& settings() noexcept;
  [[nodiscard]] const Settings& settings() const noexcept;
  [[nodiscard]] int horizon() const noexcept;
  [[nodiscard]] const LqProblemData& data() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpcue::solver
