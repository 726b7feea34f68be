#pragma once
// What a solve may do (Settings), how it ended (Status) and what it measured (Info).
// Status table: what the Solution holds on return, and whether the next solve starts warm from
// it (a solve that ends unsolved stores no warm start: the next one starts cold).
//
//   status           cause                                          Solution holds    next start
//   kSolved          all residuals within tolerance, or the best    the optimum       warm
//                    iterate within acceptable_factor of them
//   kMaxIterations   interior point: max_iterations Newton steps;   the last iterate  cold
//                    dual active set: max_working_set_changes
//   kInfeasible      lb > ub (found before iterating); interior     lb > ub: nothing  cold
//                    point: multipliers / states beyond             written; else the
//                    divergence_threshold; dual active set: a       last iterate
//                    violated row no multiplier step can satisfy
//   kTimeLimit       time_limit_s exceeded (checked between         the last iterate  cold
//                    iterations / working-set changes)
//   kInvalidInput    wrong sizes, NaN, infinite linear term or x0   nothing written   cold
//   kNumericalError  interior point: Riccati breakdown or           the best iterate  cold
//                    residuals growing at the accuracy limit,       (the last one if
//                    best iterate not within acceptable_factor      none was finite)
//                    of the tolerances; dual active set: a final
//                    violation above acceptable_factor tol_violation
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

/// The method a QpSolver uses (docs/solver.md, "Choosing the method"). Both solve the same QP
/// with the same statuses; kAuto is the dual active set unless its constraint Gram matrix would
/// exceed kAutoMaxGramRows rows (memory: 8 rows^2 bytes), then the interior point.
enum class Method {
  kAuto,
  kDualActiveSet,  ///< Goldfarb-Idnani on the condensed QP, exact; iterations = working-set changes
  kInteriorPoint,  ///< Mehrotra predictor-corrector on the Riccati recursion; iterations = Newton
                   ///< steps
};
inline constexpr long long kAutoMaxGramRows = 2048;  // 32 MiB of Gram matrix per QP

const char* to_string(Method method);

/// OSQP-like settings. Tolerances are absolute, in the problem's own units (see docs/solver.md).
/// The dual active set uses method, max_working_set_changes, tol_primal (a row violated by more
/// joins the working set), acceptable_factor, time_limit_s and warm_start; the rest is the
/// interior point's.
struct Settings {
  Method method = Method::kAuto;
  /// Dual active set: cap on working-set changes (additions and removals) per solve; at the cap
  /// the status is kMaxIterations. 0: 10 N nu + 100 (N nu: the number of decision variables; a
  /// cold start far from feasible needs several changes per variable, a warm one a few in all).
  int max_working_set_changes = 0;
  /// Dual active set: a row violated by more than this (absolute, the row's units) joins the
  /// working set. Far below the interior point's tolerances: a position bound's violation
  /// enters the inputs divided by a stage's squared length (1e-6 m at 50 ms stages: 8e-4 m/s^2).
  double tol_violation = 1e-9;
  /// Dual active set: compute the costates (Solution::pi). Off, pi is returned as zeros and
  /// the solve skips one nx x nx product per stage (about 7 % of an MCA tick at 20 stages);
  /// x, u, the multipliers and the objective are the same. The interior point always fills pi.
  bool costates = true;
  /// Interior point: cap on Newton steps.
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
