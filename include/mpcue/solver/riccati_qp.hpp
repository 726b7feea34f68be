#pragma once
// Structure-exploiting QP solver for the linear-quadratic optimal control problems of the MPC
// motion cueing algorithm (docs/design.md §3.4; one QP per decoupled subsystem per tick).
//
//   minimise  sum_{k=0}^{N-1} [ 1/2 x_k' Q x_k + x_k' S u_k + 1/2 u_k' R u_k + q_k' x_k + r_k' u_k
//   ]
//             + 1/2 x_N' P x_N + p' x_N
//   s.t.      x_{k+1} = A x_k + B u_k + c,            x_0 given,
//             lbu_k <= u_k <= ubu_k                    k = 0..N-1,
//             lbx_k <= x_k[idxbx] <= ubx_k             k = 1..N   (a chosen subset of states),
//             lg_k  <= Cg x_k + Dg u_k <= ug_k         k = 0..N-1 (a few general rows).
//
// A, B, c, Q, S, R, P, idxbx, Cg, Dg are time invariant (LqProblemData, given at set-up); the
// linear terms and the bounds change every tick (StageData). Absent bounds are +-infinity.
//
// Method: primal-dual interior point (Mehrotra predictor-corrector) whose Newton system is solved
// by a Riccati recursion over the stages, O(N (nx+nu)^3) per iteration; see docs/solver.md.
// Set-up allocates; solve() never allocates, never throws, does no I/O and is bounded by
// Settings::max_iterations (and optionally by a wall-clock budget).

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace mpcue::solver {

/// Capacities of the fixed-size blocks the solver works with (stack-allocated Eigen matrices).
inline constexpr int kMaxStates = 12;
inline constexpr int kMaxInputs = 4;
inline constexpr int kMaxGeneralConstraints = 6;

/// The time-invariant part of the problem. Sizes: A nx*nx, B nx*nu, c nx, Q nx*nx, S nx*nu,
/// R nu*nu, P nx*nx, Cg ng*nx, Dg ng*nu. Q and P symmetric positive semidefinite, R symmetric
/// positive definite (the solver does not check semidefiniteness of Q and P; R is checked).
struct LqProblemData {
  Eigen::MatrixXd A, B;
  Eigen::VectorXd c;
  Eigen::MatrixXd Q, S, R, P;
  /// State components that carry bounds at k = 1..N (0-based, strictly increasing).
  std::vector<int> idxbx;
  /// General stage constraints lg_k <= Cg x_k + Dg u_k <= ug_k, k = 0..N-1 (ng rows, may be 0).
  Eigen::MatrixXd Cg, Dg;

  [[nodiscard]] int nx() const { return static_cast<int>(A.rows()); }
  [[nodiscard]] int nu() const { return static_cast<int>(B.cols()); }
  [[nodiscard]] int nbx() const { return static_cast<int>(idxbx.size()); }
  [[nodiscard]] int ng() const { return static_cast<int>(Cg.rows()); }
  /// Throws std::invalid_argument with a clear message if sizes or values are inconsistent.
  void validate() const;
};

/// The time-varying part, stage-wise arrays. Build it with make_stage_data() (correct sizes, zero
/// linear terms, infinite bounds) and overwrite in place every tick: solve() never resizes.
struct StageData {
  std::vector<Eigen::VectorXd> q;         ///< q_k, k = 0..N-1 (size nx; q_0 is irrelevant)
  std::vector<Eigen::VectorXd> r;         ///< r_k, k = 0..N-1 (size nu)
  Eigen::VectorXd p;                      ///< terminal linear term (size nx)
  std::vector<Eigen::VectorXd> lbu, ubu;  ///< k = 0..N-1 (size nu)
  std::vector<Eigen::VectorXd> lbx, ubx;  ///< k = 0..N (size nbx); entry 0 is ignored (x_0 given)
  std::vector<Eigen::VectorXd> lg, ug;    ///< k = 0..N-1 (size ng)
};

/// Sized StageData for a problem: zero linear terms, all bounds +-infinity.
StageData make_stage_data(const LqProblemData& data, int horizon);

/// Primal-dual solution. Multipliers are >= 0 (lam_lb* for lower, lam_ub* for upper bounds).
/// pi[k] (k = 1..N) multiplies the dynamics x_k = A x_{k-1} + B u_{k-1} + c in the Lagrangian
/// L = J + sum pi_{k+1}' (A x_k + B u_k + c - x_{k+1}) - sum lam' (constraint - bound) ...;
/// pi[0] is unused (zero).
struct Solution {
  std::vector<Eigen::VectorXd> x;  ///< k = 0..N
  std::vector<Eigen::VectorXd> u;  ///< k = 0..N-1
  std::vector<Eigen::VectorXd> pi;
  std::vector<Eigen::VectorXd> lam_lbu, lam_ubu;  ///< k = 0..N-1
  std::vector<Eigen::VectorXd> lam_lbx, lam_ubx;  ///< k = 0..N (entry 0 zero)
  std::vector<Eigen::VectorXd> lam_lg, lam_ug;    ///< k = 0..N-1
  double objective = 0.0;
};

Solution make_solution(const LqProblemData& data, int horizon);

enum class Status {
  kSolved,          ///< all three residuals below tolerance
  kMaxIterations,   ///< iteration cap reached; the solution holds the last iterate
  kInfeasible,      ///< lb > ub, or iterates diverge (primal infeasibility detected)
  kTimeLimit,       ///< Settings::time_limit_s exceeded; the solution holds the last iterate
  kInvalidInput,    ///< non-finite data (NaN, or infinite linear term / x0), or wrong sizes
  kNumericalError,  ///< Riccati breakdown (a reduced input Hessian not positive definite)
};

const char* to_string(Status status);

/// OSQP-like settings. Tolerances are absolute, in the problem's own units (see docs/solver.md).
struct Settings {
  int max_iterations = 30;
  double tol_primal = 1e-8;  ///< inf-norm of bound and dynamics residuals
  /// inf-norm of the Lagrangian gradient, relative to max(1, |q_k|, |r_k|, |p|, |lam|) (inf-norms)
  double tol_dual = 1e-8;
  double tol_comp = 1e-9;  ///< largest complementarity product t_i lam_i
  /// Wall-clock budget for one solve in seconds (checked between iterations); <= 0: none.
  double time_limit_s = 0.0;
  /// Start from the previous solution (shifted by shift_warm_start() if called).
  bool warm_start = true;
  /// A warm-started solve not converged after this many iterations restarts cold (within
  /// max_iterations); 0 never restarts.
  int warm_restart_iterations = 12;
  /// Try the precomputed unconstrained Riccati solution first; if it satisfies every bound
  /// strictly it is the optimum (all multipliers zero) and the solve ends after one step.
  bool unconstrained_shortcut = true;
  double fraction_to_boundary = 0.995;
  /// Slacks and multipliers of a (warm or cold) starting point are pushed up to at least this.
  double start_margin = 1e-2;
  /// When the accuracy limit of double precision is reached before the tolerances (residuals
  /// growing again at tiny mu, or a Riccati breakdown), the best iterate is returned and
  /// accepted as kSolved if no residual exceeds its tolerance by more than this factor;
  /// otherwise the status is kNumericalError. Info holds the true residuals either way.
  double acceptable_factor = 10.0;
  /// Iterates with |multiplier| or |state| above this are declared diverging (kInfeasible).
  double divergence_threshold = 1e12;
  /// Gondzio centrality correctors per iteration (each: one more solve pass on the same
  /// factorisation, kept only if it lengthens the step); 0 gives plain Mehrotra.
  int max_correctors = 2;
  /// Correctors aim at the step alpha + this (Gondzio's delta_alpha).
  double corrector_step_increase = 0.1;
  /// Correctors push the trial complementarity products into [beta_min, beta_max] * sigma mu.
  double corrector_beta_min = 0.1;
  double corrector_beta_max = 10.0;
};

struct Info {
  Status status = Status::kInvalidInput;
  int iterations = 0;  ///< Newton (Riccati) steps taken, the unconstrained one included
  double res_primal = 0.0;
  double res_dual = 0.0;
  double res_comp = 0.0;  ///< largest complementarity product t_i lam_i
  double objective = 0.0;
  double solve_time_s = 0.0;
  int n_constraints = 0;  ///< finite one-sided bounds in this solve
};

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

/// Objective of a trajectory (x: N+1 entries, u: N entries), evaluated directly from the data.
double evaluate_objective(const LqProblemData& data, const StageData& stage,
                          const std::vector<Eigen::VectorXd>& x,
                          const std::vector<Eigen::VectorXd>& u);

}  // namespace mpcue::solver
