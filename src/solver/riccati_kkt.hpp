#pragma once
// The Newton (KKT) system of the interior-point core, solved by a Riccati recursion: the
// factorisation (depends on the barrier weights only) and the solve passes (one per right-hand
// side: predictor, corrector, each Gondzio corrector). See docs/solver.md for the method.
//
// Notation (all one-sided inequality rows, stage-wise): every finite bound is written as
//   g_i' z >= h_i   (lower bound: g_i = +e, h_i = lb;  upper bound: g_i = -e, h_i = -ub)
// with slack t_i >= 0 (g_i' z - h_i - t_i = 0) and multiplier lam_i >= 0. The KKT conditions:
//   H z + g + E' pi - sum_i g_i lam_i = 0,   E z = e (dynamics),   g_i' z - h_i = t_i,
//   t_i lam_i = 0,  t, lam >= 0.
// One Newton step on the perturbed conditions t_i lam_i = tau_i (a per-row complementarity
// target: tau = 0 predictor, sigma mu - dt_aff dlam_aff Mehrotra corrector, plus the Gondzio
// centrality corrections), after eliminating dt and dlam, is an equality-constrained LQ problem
// in the step (dz, dpi):
//   minimise 1/2 dz' (H + sum_i w_i g_i g_i') dz + (r_d + sum_i g_i m_i)' dz
//   s.t.      dx_{k+1} = A dx_k + B du_k + b_k,  dx_0 = 0     (b_k: dynamics residual)
//   w_i = lam_i / t_i,   m_i = (lam_i (t_i + r_p,i) - tau_i) / t_i
// (r_d: Lagrangian gradient, r_p,i = g_i' z - h_i - t_i), and then
//   dt_i = g_i' dz + r_p,i,   dlam_i = (tau_i - t_i lam_i - lam_i dt_i) / t_i.
// Solving for the step with residual right-hand sides (not for the new point directly) keeps
// the accuracy when w_i grows like 1/mu on active rows (HPIPM does the same).
// Box rows only add to the diagonals of Q and R; general rows add Cg'W Cg, Cg'W Dg, Dg'W Dg.

#include "riccati_core_data.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
bool Core<NX, NU>::factorise(const Eigen::VectorXd* weights, Factorisation& f) {
  // Terminal: P_N = P + diag(w_lx + w_ux) on the bounded components.
  MatXX& PN = f.P[N];
  PN = P;
  if (weights != nullptr) {
    const double* wN = weights->data() + N * nc;
    for (int i = 0; i < nbx; ++i) PN(idxbx[i], idxbx[i]) += wN[off_lx + i] + wN[off_ux + i];
  }

  MatXZ M(nx, nu + nx);
  MatZZ H(nu + nx, nu + nx);
  MatUU Ruu(nu, nu);
  MatUX Y(nu, nx);
  MatXUt Yt(nx, nu);
  MatXX Pk(nx, nx);
  VecG wg(ng);
  for (int k = N - 1; k >= 0; --k) {
    // [R S'; S Q] + [B A]' P_{k+1} [B A], one product for all four blocks.
    const StageModel& sm = at(k);
    M.noalias() = f.P[k + 1].lazyProduct(sm.BA);
    H = sm.Hcost;
    H.noalias() += sm.BAt.lazyProduct(M);
    Ruu = H.topLeftCorner(nu, nu);
    if (weights != nullptr) {
      const double* wk = weights->data() + k * nc;
      for (int i = 0; i < nu; ++i) Ruu(i, i) += wk[off_lu + i] + wk[off_uu + i];
      if (ng > 0) {
        for (int i = 0; i < ng; ++i) wg(i) = wk[off_lg + i] + wk[off_ug + i];
        Ruu.noalias() += Dg.transpose().lazyProduct(wg.asDiagonal() * Dg);
        H.topRightCorner(nu, nx).noalias() += Dg.transpose() * (wg.asDiagonal() * Cg);
      }
    }
    if (!cholesky_inverse(Ruu, f.Linv[k])) return false;
    Y.noalias() = f.Linv[k].lazyProduct(H.topRightCorner(nu, nx));
    f.K[k].noalias() = -f.Linv[k].transpose().lazyProduct(Y);
    if (k == 0) break;  // P_0 is not needed: x_0 is fixed.
    Pk = H.bottomRightCorner(nx, nx);
    if (weights != nullptr) {
      const double* wk = weights->data() + k * nc;
      for (int i = 0; i < nbx; ++i) Pk(idxbx[i], idxbx[i]) += wk[off_lx + i] + wk[off_ux + i];
      if (ng > 0) Pk.noalias() += Cg.transpose() * (wg.asDiagonal() * Cg);
    }
    // P_k = Qxx - Sux' Ruu^{-1} Sux = Qxx - Y'Y, symmetrised against round-off drift.
    Yt = Y.transpose();
    Pk.noalias() -= Yt.lazyProduct(Y);
    f.P[k] = 0.5 * (Pk + Pk.transpose());
  }
  return true;
}

// Solve pass for the gradient (gq, gr) and the affine dynamics terms b_k on a factorisation:
// value function V_k(x) = 1/2 x' P_k x + s_k' x + const,
//   s_N = gq_N;  for k = N-1..0:  w = P_{k+1} b_k + s_{k+1},  ru = gr_k + B'w,  qx = gq_k + A'w,
//   kff_k = -Ruu^{-1} ru,  s_k = qx + K_k' ru.
// Forward: u_k = K_k x_k + kff_k,  x_{k+1} = A x_k + B u_k + b_k,
//          pi_{k+1} = P_{k+1} x_{k+1} + s_{k+1}  (the costate = gradient of V_{k+1}).
template <int NX, int NU>
void Core<NX, NU>::solve_lq(const Factorisation& f, const VecX& x0, const std::vector<VecX>& b,
                            std::vector<VecX>& xo, std::vector<VecU>& uo, std::vector<VecX>& pio) {
  s[N] = gq[N];
  VecX wv = VecX::Zero(nx);
  VecU ru = VecU::Zero(nu), y = VecU::Zero(nu);
  for (int k = N - 1; k >= 0; --k) {
    wv = s[k + 1];
    wv.noalias() += f.P[k + 1].lazyProduct(b[k]);
    ru = gr[k];
    const StageModel& sm = at(k);
    ru.noalias() += sm.Bt.lazyProduct(wv);
    y.noalias() = f.Linv[k].lazyProduct(ru);
    kff[k].noalias() = -f.Linv[k].transpose().lazyProduct(y);
    if (k == 0) break;
    s[k] = gq[k];
    s[k].noalias() += sm.At.lazyProduct(wv);
    s[k].noalias() += f.K[k].transpose().lazyProduct(ru);
  }
  xo[0] = x0;
  pio[0].setZero();
  for (int k = 0; k < N; ++k) {
    uo[k] = kff[k];
    uo[k].noalias() += f.K[k].lazyProduct(xo[k]);
    xo[k + 1] = b[k];
    const StageModel& sm = at(k);
    xo[k + 1].noalias() += sm.A.lazyProduct(xo[k]);
    xo[k + 1].noalias() += sm.B.lazyProduct(uo[k]);
    pio[k + 1] = s[k + 1];
    pio[k + 1].noalias() += f.P[k + 1].lazyProduct(xo[k + 1]);
  }
}

template <int NX, int NU>
void Core<NX, NU>::base_gradient(const StageData& st) {
  for (int k = 0; k < N; ++k) {
    gq[k] = st.q[k];
    gr[k] = st.r[k];
  }
  gq[N] = st.p;
}

// Gradient of the Newton LQ: r_d + sum_i g_i m_i (see the file header), with
// m_i = (lam_i (t_i + r_p,i) - tau_i) / t_i on present rows, 0 elsewhere.
template <int NX, int NU>
void Core<NX, NU>::newton_gradient() {
  const Eigen::Index n = mvec.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    mvec(i) = mask(i) * ((lam(i) * (t(i) + rp(i)) - tau(i)) / t(i));
  }
  VecG dg(ng);
  for (int k = 0; k <= N; ++k) {
    const double* mk = mvec.data() + k * nc;
    gq[k] = rdx[k];
    if (k < N) {
      gr[k] = rdu[k];
      for (int i = 0; i < nu; ++i) gr[k](i) += mk[off_lu + i] - mk[off_uu + i];
      if (ng > 0) {
        for (int i = 0; i < ng; ++i) dg(i) = mk[off_lg + i] - mk[off_ug + i];
        gr[k].noalias() += Dg.transpose().lazyProduct(dg);
        gq[k].noalias() += Cg.transpose().lazyProduct(dg);
      }
    }
    if (k > 0) {
      for (int i = 0; i < nbx; ++i) gq[k](idxbx[i]) += mk[off_lx + i] - mk[off_ux + i];
    }
  }
}

// The Newton direction (dx, du, dpi, dt, dlam) for the complementarity targets in `tau`, on the
// current factorisation.
template <int NX, int NU>
void Core<NX, NU>::direction(const VecX& zero) {
  newton_gradient();
  solve_lq(fact, zero, dyn, dx, du, dpi);
  constraint_values(dx, du, gz);  // g_i' dz
  const Eigen::Index n = t.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = mask(i) * (gz(i) + rp(i));
    dt(i) = d;
    dlam(i) = mask(i) * ((tau(i) - lam(i) * t(i) - lam(i) * d) / t(i));
  }
}

}  // namespace mpcue::solver::detail
