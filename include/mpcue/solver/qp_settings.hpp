#pragma once
// What a solve may do (Settings), how it ended (Status) and what it measured (Info).
// Status table: what the Solution holds on return, and whether the next solve starts warm from
// it (a solve that ends unsolved stores no warm start: the next one starts cold).
//
//   status           cause                                          Solution holds    next start
//   kSolved          all residuals within tolerance, or the best    the optimum       warm
//                    iterate within acceptable_factor of them
//   kMaxIterations   max_iterations Newton steps, not converged     the last iterate  cold
//   kInfeasible      lb > ub (found before iterating), or           lb > ub: nothing  cold
//                    multipliers / states beyond                    written; else the
//                    divergence_threshold                           last iterate
//   kTimeLimit       time_limit_s exceeded (checked between         the last iterate  cold
//                    iterations)
//   kInvalidInput    wrong sizes, NaN, infinite linear term or x0   nothing written   cold
//   kNumericalError  Riccati breakdown or residuals growing at      the best iterate  cold
//                    the accuracy limit, best iterate not within    (the last one if
//                    acceptable_factor of the tolerances            none was finite)
//
// The MPC layer uses a solution only on kSolved; anything else is a fallback (docs/mpc.md).

namespace mpcue::solver {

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

}  // namespace mpcue::solver
