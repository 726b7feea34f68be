#pragma once
// Residuals of the interior-point core at the current iterate: the bound rows' values and
// residuals, the dynamics residual, the Lagrangian gradient (dual residual), the
// complementarity products; the convergence test and the merit of an iterate built on them.

#include "riccati_core_data.hpp"

namespace mpcue::solver::detail {

// g_i' z for every row (lower rows +value, upper rows -value); absent rows get 0.
template <int NX, int NU>
void Core<NX, NU>::constraint_values(const std::vector<VecX>& xs, const std::vector<VecU>& us,
                                     Eigen::VectorXd& out) const {
  VecG v(ng);
  for (int k = 0; k <= N; ++k) {
    double* o = out.data() + k * nc;
    if (k < N) {
      for (int i = 0; i < nu; ++i) {
        o[off_lu + i] = us[k](i);
        o[off_uu + i] = -us[k](i);
      }
      if (ng > 0) {
        v.noalias() = Cg.lazyProduct(xs[k]);
        v.noalias() += Dg.lazyProduct(us[k]);
        for (int i = 0; i < ng; ++i) {
          o[off_lg + i] = v(i);
          o[off_ug + i] = -v(i);
        }
      }
    } else {
      for (int i = 0; i < 2 * nu; ++i) o[off_lu + i] = 0.0;
      for (int i = 0; i < 2 * ng; ++i) o[off_lg + i] = 0.0;
    }
    for (int i = 0; i < nbx; ++i) {
      const double xi = k > 0 ? xs[k](idxbx[i]) : 0.0;
      o[off_lx + i] = xi;
      o[off_ux + i] = -xi;
    }
  }
}

// r_d = H z + g + E' pi - sum g_i lam_i at the current iterate (x, u, pi, lam), stored stage-wise
// in (rdx, rdu); returns its inf-norm.
template <int NX, int NU>
double Core<NX, NU>::dual_residual(const StageData& st) {
  double res = 0.0;
  VecG dl(ng);
  for (int k = 0; k <= N; ++k) {
    const double* lk = lam.data() + k * nc;
    for (int i = 0; i < ng; ++i) dl(i) = lk[off_lg + i] - lk[off_ug + i];
    if (k < N) {
      VecU& ru = rdu[k];
      ru = st.r[k];
      const StageModel& sm = at(k);
      ru.noalias() += sm.R.lazyProduct(u[k]);
      ru.noalias() += sm.St.lazyProduct(x[k]);
      ru.noalias() += sm.Bt.lazyProduct(pi[k + 1]);
      for (int i = 0; i < nu; ++i) ru(i) -= lk[off_lu + i] - lk[off_uu + i];
      if (ng > 0) ru.noalias() -= Dg.transpose().lazyProduct(dl);
      res = std::max(res, inf_norm(ru));
    }
    VecX& rx = rdx[k];
    if (k == 0) {
      rx.setZero();  // x_0 is not a variable
      continue;
    }
    if (k < N) {
      rx = st.q[k];
      const StageModel& sm = at(k);
      rx.noalias() += sm.Q.lazyProduct(x[k]);
      rx.noalias() += sm.S.lazyProduct(u[k]);
      rx.noalias() += sm.At.lazyProduct(pi[k + 1]);
      if (ng > 0) rx.noalias() -= Cg.transpose().lazyProduct(dl);
    } else {
      rx = st.p;
      rx.noalias() += P.lazyProduct(x[k]);
    }
    rx -= pi[k];
    for (int i = 0; i < nbx; ++i) rx(idxbx[i]) -= lk[off_lx + i] - lk[off_ux + i];
    res = std::max(res, inf_norm(rx));
  }
  return res;
}

// b_k = A x_k + B u_k + c - x_{k+1}, stored in dyn; returns the inf-norm (with x_0 - x0).
template <int NX, int NU>
double Core<NX, NU>::dynamics_residual(const VecX& x0) {
  double res = inf_norm(VecX(x[0] - x0));
  for (int k = 0; k < N; ++k) {
    VecX& e = dyn[k];
    e = c - x[k + 1];
    e.noalias() += at(k).A.lazyProduct(x[k]);
    e.noalias() += at(k).B.lazyProduct(u[k]);
    res = std::max(res, inf_norm(e));
  }
  return res;
}

// The dual tolerance is relative to the size of the terms summed in the Lagrangian gradient
// (linear terms and multipliers): it cannot be computed more accurately than a few ulps of
// those. This is the linear terms' part, fixed for one solve.
template <int NX, int NU>
void Core<NX, NU>::linear_term_scale(const StageData& st) {
  gscale = std::max(1.0, inf_norm(st.p));
  for (int k = 0; k < N; ++k) {
    gscale = std::max(gscale, std::max(inf_norm(st.q[k]), inf_norm(st.r[k])));
  }
}

// All residuals at the current iterate into info (and rp, comp, dyn, rdx, rdu for the next
// Newton step); mu_mean and dual_scale with them.
template <int NX, int NU>
void Core<NX, NU>::residuals(const VecX& x0, const StageData& st, Info& info) {
  // Primal: bound rows g'z - h - t on present rows, and the dynamics.
  constraint_values(x, u, gz);
  double rpmax = 0.0, csum = 0.0, cmax = 0.0, lmax = 0.0;
  const Eigen::Index nrows = t.size();
  for (Eigen::Index i = 0; i < nrows; ++i) {
    const double r = mask(i) * (gz(i) - h(i) - t(i));
    rp(i) = r;
    rpmax = std::max(rpmax, std::abs(r));
    const double cp = mask(i) * t(i) * lam(i);
    comp(i) = cp;
    csum += cp;
    cmax = std::max(cmax, std::abs(cp));
    lmax = std::max(lmax, std::abs(lam(i)));
  }
  info.res_primal = std::max(dynamics_residual(x0), rpmax);
  info.res_dual = dual_residual(st);
  dual_scale = std::max(gscale, lmax);
  mu_mean = m > 0 ? csum / m : 0.0;
  info.res_comp = cmax;
}

template <int NX, int NU>
bool Core<NX, NU>::converged(const Settings& cfg, const Info& info) const {
  return info.res_primal <= cfg.tol_primal && info.res_dual <= cfg.tol_dual * dual_scale &&
         info.res_comp <= cfg.tol_comp;
}

// The largest residual-to-tolerance ratio: the iterate is within tolerance when it is <= 1.
template <int NX, int NU>
double Core<NX, NU>::merit(const Settings& cfg, const Info& info) const {
  return std::max({info.res_primal / cfg.tol_primal, info.res_dual / (cfg.tol_dual * dual_scale),
                   info.res_comp / cfg.tol_comp});
}

}  // namespace mpcue::solver::detail
