#pragma once
// What a solve of the interior-point core starts from and ends with: the input checks, the
// one-sided rows of this solve's bounds, the unconstrained shortcut, the cold and warm starting
// points, the warm-start storage (and its receding-horizon shift) and the returned Solution.

#include "qp_input_check.hpp"
#include "riccati_core_data.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
Status Core<NX, NU>::check_input(const Eigen::VectorXd& x0, const StageData& st,
                                 const Solution& out) const {
  return check_qp_input({N, nx, nu, nbx, ng}, x0, st, out);
}

// Rows: h (lower: lb, upper: -ub), mask = 1 where the bound is finite; m counts them.
template <int NX, int NU>
void Core<NX, NU>::set_rows(const StageData& st) {
  m = 0;
  for (int k = 0; k <= N; ++k) {
    double* hk = h.data() + k * nc;
    double* mk = mask.data() + k * nc;
    for (int i = 0; i < nc; ++i) mk[i] = 0.0, hk[i] = 0.0;
    auto put = [&](int slot, double value) {
      if (std::isfinite(value)) {
        hk[slot] = value;
        mk[slot] = 1.0;
        ++m;
      }
    };
    if (k < N) {
      for (int i = 0; i < nu; ++i) {
        put(off_lu + i, st.lbu[k](i));
        put(off_uu + i, -st.ubu[k](i));
      }
      for (int i = 0; i < ng; ++i) {
        put(off_lg + i, st.lg[k](i));
        put(off_ug + i, -st.ug[k](i));
      }
    }
    if (k > 0) {
      for (int i = 0; i < nbx; ++i) {
        put(off_lx + i, st.lbx[k](i));
        put(off_ux + i, -st.ubx[k](i));
      }
    }
  }
}

// Unconstrained LQ solution on the precomputed factorisation (one O(N nx^2) pass) into
// (x, u, pi), and its row values g'z into gz.
template <int NX, int NU>
void Core<NX, NU>::unconstrained_point(const VecX& x0, const StageData& st) {
  base_gradient(st);
  solve_lq(nominal, x0, cvec, x, u, pi);
  constraint_values(x, u, gz);
}

// Whether the unconstrained point satisfies every present bound strictly (then it is the optimum,
// all multipliers zero).
template <int NX, int NU>
bool Core<NX, NU>::strictly_inside() const {
  const Eigen::Index nrows = t.size();
  for (Eigen::Index i = 0; i < nrows; ++i) {
    if (mask(i) != 0.0 && !(gz(i) - h(i) > 0.0)) return false;
  }
  return true;
}

// The unconstrained point as the solution: slacks from it, multipliers zero.
template <int NX, int NU>
void Core<NX, NU>::accept_unconstrained(const VecX& x0, const StageData& st, Solution& out,
                                        Info& info) {
  const Eigen::Index nrows = t.size();
  for (Eigen::Index i = 0; i < nrows; ++i) t(i) = mask(i) != 0.0 ? gz(i) - h(i) : 1.0;
  lam.setZero();
  residuals(x0, st, info);
  info.res_comp = 0.0;
  write_solution(st, out);
  info.objective = out.objective;
  for (int k = 0; k < N; ++k) fact.K[k] = nominal.K[k];
  store_warm();
}

// Cold start: the unconstrained LQ solution (x, u, pi hold it already on the first start)
// with unit multipliers; the slacks are set from it by start_slacks().
template <int NX, int NU>
void Core<NX, NU>::start_cold(const VecX& x0, const StageData& st, bool recompute) {
  if (recompute) {
    base_gradient(st);
    solve_lq(nominal, x0, cvec, x, u, pi);
  }
  lam.setConstant(1.0);
}

// Warm start: closed-loop roll-out of the previous (shifted) plan from the new x0,
// u_k = uw_k + Kw_k (x_k - xw_k), which keeps the trajectory near the old plan and satisfies
// the dynamics exactly; the previous multipliers.
template <int NX, int NU>
void Core<NX, NU>::start_warm(const VecX& x0) {
  x[0] = x0;
  for (int k = 0; k < N; ++k) {
    u[k] = uw[k];
    u[k].noalias() += Kw[k].lazyProduct(x[k] - xw[k]);
    x[k + 1] = c;
    x[k + 1].noalias() += at(k).A.lazyProduct(x[k]);
    x[k + 1].noalias() += at(k).B.lazyProduct(u[k]);
    pi[k + 1] = piw[k + 1];
  }
  lam = lamw;
}

// Slacks from the primal point, pushed into the interior; multipliers at least the margin.
template <int NX, int NU>
void Core<NX, NU>::start_slacks(double margin) {
  constraint_values(x, u, gz);
  const Eigen::Index nrows = t.size();
  for (Eigen::Index i = 0; i < nrows; ++i) {
    if (mask(i) != 0.0) {
      t(i) = std::max(gz(i) - h(i), margin);
      lam(i) = std::max(lam(i), margin);
    } else {
      t(i) = 1.0;
      lam(i) = 0.0;
    }
  }
}

template <int NX, int NU>
void Core<NX, NU>::write_solution(const StageData& st, Solution& out) const {
  for (int k = 0; k <= N; ++k) {
    out.x[k] = x[k];
    out.pi[k] = pi[k];
    const double* lk = lam.data() + k * nc;
    for (int i = 0; i < nbx; ++i) {
      out.lam_lbx[k](i) = lk[off_lx + i];
      out.lam_ubx[k](i) = lk[off_ux + i];
    }
    if (k == N) break;
    out.u[k] = u[k];
    for (int i = 0; i < nu; ++i) {
      out.lam_lbu[k](i) = lk[off_lu + i];
      out.lam_ubu[k](i) = lk[off_uu + i];
    }
    for (int i = 0; i < ng; ++i) {
      out.lam_lg[k](i) = lk[off_lg + i];
      out.lam_ug[k](i) = lk[off_ug + i];
    }
  }
  out.objective = stages.objective(P, st.q, st.r, st.p, x, u);
}

template <int NX, int NU>
void Core<NX, NU>::store_warm() {
  for (int k = 0; k <= N; ++k) {
    xw[k] = x[k];
    piw[k] = pi[k];
  }
  for (int k = 0; k < N; ++k) {
    uw[k] = u[k];
    Kw[k] = fact.K[k];
  }
  tw = t;
  lamw = lam;
  have_warm = true;
}

template <int NX, int NU>
void Core<NX, NU>::shift_warm_start() noexcept {
  if (!have_warm) return;
  for (int k = 0; k < N; ++k) {
    xw[k] = xw[k + 1];
    piw[k] = piw[k + 1];
  }
  for (int k = 0; k + 1 < N; ++k) {
    uw[k] = uw[k + 1];
    Kw[k] = Kw[k + 1];
  }
  // Rows: stage k <- stage k+1; the last input stage keeps its input/general rows (repeat) and
  // takes the terminal stage's state rows.
  for (int k = 0; k + 1 < N; ++k) {
    tw.segment(k * nc, nc) = tw.segment((k + 1) * nc, nc);
    lamw.segment(k * nc, nc) = lamw.segment((k + 1) * nc, nc);
  }
  const int last = (N - 1) * nc, term = N * nc;
  tw.segment(last + off_lx, 2 * nbx) = tw.segment(term + off_lx, 2 * nbx);
  lamw.segment(last + off_lx, 2 * nbx) = lamw.segment(term + off_lx, 2 * nbx);
}

}  // namespace mpcue::solver::detail
