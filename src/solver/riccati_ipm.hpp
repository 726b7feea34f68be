#pragma once
// The interior-point iteration loop of the core: Mehrotra predictor-corrector with Gondzio
// centrality correctors on one factorisation per iteration, the step length, the best iterate
// and the termination (status table: include/mpcue/solver/qp_settings.hpp). See docs/solver.md.

#include "riccati_core_data.hpp"
#include "riccati_kkt.hpp"
#include "riccati_residuals.hpp"
#include "riccati_start.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
Status Core<NX, NU>::solve(const Eigen::VectorXd& x0_in, const StageData& st, Solution& out,
                           const Settings& cfg, Info& info) noexcept {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  info = Info{};
  auto finish = [&](Status status) {
    info.status = status;
    info.solve_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    return status;
  };
  const Status input = check_input(x0_in, st, out);
  if (input != Status::kSolved) {
    have_warm = false;
    return finish(input);
  }
  const VecX x0 = x0_in;

  set_rows(st);
  info.n_constraints = m;
  linear_term_scale(st);
  mu_mean = 0.0;
  dual_scale = 1.0;

  const bool warm = cfg.warm_start && have_warm;
  if (m == 0 || !warm || cfg.unconstrained_shortcut) {
    unconstrained_point(x0, st);
    info.iterations = 1;
    if (m == 0 || (cfg.unconstrained_shortcut && strictly_inside())) {
      accept_unconstrained(x0, st, out, info);
      return finish(Status::kSolved);
    }
  }

  if (warm) {
    start_warm(x0);
  } else {
    start_cold(x0, st, false);
  }
  start_slacks(cfg.start_margin);
  bool restarted = !warm;

  Status status = Status::kMaxIterations;
  // The best iterate so far (merit: the largest residual-to-tolerance ratio) is kept: near the
  // accuracy limit of double precision (barrier weights lam/t ~ 1/mu huge on active rows) a
  // step can make the residuals worse; the solve then ends on the best iterate, accepted if it
  // is within Settings::acceptable_factor of the tolerances.
  best_merit = kInfinity;
  const VecX x0_delta = VecX::Zero(nx);  // dx_0 = 0: x_0 is fixed
  const Eigen::Index nrows = t.size();
  for (;;) {
    residuals(x0, st, info);
    if (!std::isfinite(info.res_primal) || !std::isfinite(info.res_dual) ||
        !std::isfinite(info.res_comp)) {
      status = std::isfinite(best_merit) ? restore_best(cfg, info) : Status::kNumericalError;
      break;
    }
    if (converged(cfg, info)) {
      status = Status::kSolved;
      break;
    }
    const double phi = merit(cfg, info);
    if (phi < best_merit) {
      best_merit = phi;
      save_best(info);
    } else if (phi > 100.0 * best_merit && info.res_comp < cfg.tol_comp) {
      status = restore_best(cfg, info);  // accuracy limit reached: the residuals grow again
      break;
    }
    if (lam.cwiseAbs().maxCoeff() > cfg.divergence_threshold ||
        inf_norm(x.back()) > cfg.divergence_threshold) {
      status = Status::kInfeasible;
      break;
    }
    if (info.iterations >= cfg.max_iterations) {
      status = Status::kMaxIterations;
      break;
    }
    if (!restarted && cfg.warm_restart_iterations > 0 &&
        info.iterations >= cfg.warm_restart_iterations) {
      // A warm start that has not converged by now is stalling (measured: the shifted plan of
      // a QP whose active set changed can jam at the cap where a cold start needs 10-15
      // iterations); start again cold, within the same iteration cap.
      restarted = true;
      start_cold(x0, st, true);
      start_slacks(cfg.start_margin);
      best_merit = kInfinity;
      continue;
    }
    if (cfg.time_limit_s > 0.0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > cfg.time_limit_s) {
      status = Status::kTimeLimit;
      break;
    }
    const double mu = mu_mean;

    // Newton matrix: barrier weights w = lam / t on present rows.
    for (Eigen::Index i = 0; i < nrows; ++i) w(i) = mask(i) * (lam(i) / t(i));
    if (!factorise(&w, fact)) {
      status = restore_best(cfg, info);
      break;
    }
    ++info.iterations;

    const Step step = newton_direction(cfg, mu, x0_delta);
    // Fraction to the boundary, tending to 1 with mu for fast local convergence but never 1
    // (a slack exactly 0 would make w = lam/t infinite).
    const double frac = std::min(std::max(cfg.fraction_to_boundary, 1.0 - mu), 1.0 - 1e-4);
    const double alpha = std::min(1.0, frac * step.alpha_max);
#ifdef MPCUE_SOLVER_TRACE
    std::fprintf(
        stderr, "it %2d  rp %.3e  rd %.3e  mu %.3e  alpha_aff %.3e sigma %.3e alpha %.3e\n",
        info.iterations, info.res_primal, info.res_dual, mu, step.alpha_aff, step.sigma, alpha);
#endif
    take_step(alpha);
  }

  write_solution(st, out);
  info.objective = out.objective;
  // An iterate that did not converge is a poor start for the next QP: that one starts cold.
  if (status == Status::kSolved) {
    store_warm();
  } else {
    have_warm = false;
  }
  return finish(status);
}

// The direction of one iteration on the current factorisation (fact): predictor, Mehrotra
// corrector and up to cfg.max_correctors Gondzio correctors, each one solve pass. Leaves the
// direction in (dx, du, dpi, dt, dlam).
template <int NX, int NU>
typename Core<NX, NU>::Step Core<NX, NU>::newton_direction(const Settings& cfg, double mu,
                                                           const VecX& zero) {
  const Eigen::Index nrows = t.size();
  // Predictor (affine scaling): tau = 0.
  tau.setZero();
  direction(zero);
  const double alpha_aff = max_step(dt, dlam);
  double mu_aff = 0.0;
  for (Eigen::Index i = 0; i < nrows; ++i) {
    mu_aff += mask(i) * (t(i) + alpha_aff * dt(i)) * (lam(i) + alpha_aff * dlam(i));
  }
  mu_aff /= m;
  double sigma = mu > 0.0 ? mu_aff / mu : 0.0;
  sigma = std::clamp(sigma * sigma * sigma, 0.0, 1.0);
  dt_aff = dt;
  dlam_aff = dlam;

  // Mehrotra corrector: centring sigma mu and the second-order term dt_aff .* dlam_aff.
  const double smu = sigma * mu;
  // When the affine step is blocked (alpha_aff < 0.1) the full-step second-order term
  // dt_aff dlam_aff is huge and drives mu up instead of down (measured: mu cycling
  // 2e-4 <-> 8e-4 for 40 iterations on the cold yaw benchmark); it is then scaled to the
  // step that can actually be taken (alpha_aff^2). Measured over the benchmark: fewer
  // iterations cold (-10..-20 %), same warm, and no cycling failures left.
  const double so = alpha_aff < 0.1 ? alpha_aff * alpha_aff : 1.0;
  for (Eigen::Index i = 0; i < nrows; ++i) {
    tau(i) = mask(i) * (smu - so * dt_aff(i) * dlam_aff(i));
  }
  direction(zero);
  double alpha_max = max_step(dt, dlam);

  // Gondzio's multiple centrality correctors (Gondzio 1996; Colombo & Gondzio 2008): aim at
  // a longer step alpha_t and push the complementarity products of the trial point back into
  // [beta_min, beta_max] * sigma mu. This is what breaks the jamming of plain Mehrotra when a
  // slack is squeezed towards 0 while its multiplier is still small (docs/solver.md).
  for (int corr = 0; corr < cfg.max_correctors && alpha_max < 1.0; ++corr) {
    const double alpha_t = std::min(1.0, alpha_max + cfg.corrector_step_increase);
    const double target = std::max(smu, 1e-3 * mu);
    const double lo = cfg.corrector_beta_min * target, hi = cfg.corrector_beta_max * target;
    for (Eigen::Index i = 0; i < nrows; ++i) {
      if (mask(i) == 0.0) continue;
      const double v = (t(i) + alpha_t * dt(i)) * (lam(i) + alpha_t * dlam(i));
      double dv = 0.0;
      if (v < lo) {
        dv = lo - v;
      } else if (v > hi) {
        dv = std::max(hi - v, -hi);
      }
      tau(i) += dv;
    }
    for (int k = 0; k <= N; ++k) dx_keep[k] = dx[k], dpi_keep[k] = dpi[k];
    for (int k = 0; k < N; ++k) du_keep[k] = du[k];
    dt_keep = dt;
    dlam_keep = dlam;
    direction(zero);
    const double alpha_new = max_step(dt, dlam);
    if (alpha_new >= alpha_max + 0.1 * cfg.corrector_step_increase * (1.0 - alpha_max) ||
        alpha_new >= 1.0) {
      alpha_max = alpha_new;
      continue;
    }
    // Not worth it: keep the previous direction.
    for (int k = 0; k <= N; ++k) dx[k] = dx_keep[k], dpi[k] = dpi_keep[k];
    for (int k = 0; k < N; ++k) du[k] = du_keep[k];
    dt = dt_keep;
    dlam = dlam_keep;
    break;
  }
  return Step{alpha_aff, sigma, alpha_max};
}

// Largest alpha in (0, 1] with t + alpha dt >= 0 and lam + alpha dlam >= 0 on present rows.
template <int NX, int NU>
double Core<NX, NU>::max_step(const Eigen::VectorXd& dtv, const Eigen::VectorXd& dlv) const {
  double alpha = 1.0;
  const Eigen::Index n = t.size();
  // Absent rows have dt = dlam = 0 (masked), so they never limit the step.
  for (Eigen::Index i = 0; i < n; ++i) {
    if (dtv(i) < 0.0) alpha = std::min(alpha, -t(i) / dtv(i));
    if (dlv(i) < 0.0) alpha = std::min(alpha, -lam(i) / dlv(i));
  }
  return alpha;
}

// z += alpha dz, t += alpha dt, lam += alpha dlam (absent rows stay at t = 1, lam = 0).
template <int NX, int NU>
void Core<NX, NU>::take_step(double alpha) {
  for (int k = 0; k <= N; ++k) {
    x[k] += alpha * dx[k];
    pi[k] += alpha * dpi[k];
    if (k < N) u[k] += alpha * du[k];
  }
  const Eigen::Index nrows = t.size();
  for (Eigen::Index i = 0; i < nrows; ++i) {
    if (mask(i) == 0.0) {
      t(i) = 1.0, lam(i) = 0.0;
    } else {
      t(i) += alpha * dt(i);
      lam(i) += alpha * dlam(i);
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::save_best(const Info& info) {
  for (int k = 0; k <= N; ++k) bx[k] = x[k], bpi[k] = pi[k];
  for (int k = 0; k < N; ++k) bu[k] = u[k];
  bt = t;
  blam = lam;
  best_info = info;
}

// Back to the best iterate (the iteration count stays): kSolved if it is within
// Settings::acceptable_factor of the tolerances, else kNumericalError.
template <int NX, int NU>
Status Core<NX, NU>::restore_best(const Settings& cfg, Info& info) {
  const int iterations = info.iterations;
  for (int k = 0; k <= N; ++k) x[k] = bx[k], pi[k] = bpi[k];
  for (int k = 0; k < N; ++k) u[k] = bu[k];
  t = bt;
  lam = blam;
  info = best_info;
  info.iterations = iterations;
  return best_merit <= cfg.acceptable_factor ? Status::kSolved : Status::kNumericalError;
}

}  // namespace mpcue::solver::detail
