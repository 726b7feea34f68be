#pragma once
// Member functions of the dual active-set core (dual_active_set_core.hpp): set-up (Riccati
// factorisation, constraint Gram matrix), the Riccati pass, the dual iterations and the solution.
// Included only by the instantiations dual_active_set_{8x2,4x1,generic}.cpp.

#include <algorithm>
#include <cmath>

#include "dual_active_set_core.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
DualActiveSetCore<NX, NU>::DualActiveSetCore(const LqProblemData& d, int horizon) {
  N = horizon;
  nx = d.nx();
  nu = d.nu();
  if ((NX != Eigen::Dynamic && nx != NX) || (NU != Eigen::Dynamic && nu != NU)) {
    throw std::invalid_argument("QpSolver: core size mismatch");
  }
  nbx = d.nbx();
  ng = d.ng();
  m = N * (nu + ng + nbx);
  first_g = N * nu;
  first_x = N * (nu + ng);
  n = N * nu;
  P = d.P;
  c = d.c;
  zero_x = VecX::Zero(nx);
  stages = StageModels<NX, NU>(d, N);
  Cg.resize(ng, nx);
  Dg.resize(ng, nu);
  if (ng > 0) {
    Cg = d.Cg;
    Dg = d.Dg;
  }
  idxbx = d.idxbx;

  const auto sized = [](auto& v, int count, int size) {
    v.resize(static_cast<std::size_t>(count));
    for (auto& e : v) e.setZero(size);
  };
  Pk.assign(static_cast<std::size_t>(N) + 1, MatXX::Zero(nx, nx));
  K.assign(static_cast<std::size_t>(N), MatUX::Zero(nu, nx));
  Acl.assign(static_cast<std::size_t>(N), MatXX::Zero(nx, nx));
  AclT.assign(static_cast<std::size_t>(N), MatXX::Zero(nx, nx));
  Kt.assign(static_cast<std::size_t>(N), MatXU::Zero(nx, nu));
  Rinv.assign(static_cast<std::size_t>(N), MatUU::Zero(nu, nu));
  RinvBt.assign(static_cast<std::size_t>(N), MatUX::Zero(nu, nx));
  sized(gq, N + 1, nx);
  sized(q_lin, N + 1, nx);
  sized(r_lin, N, nu);
  sized(s, N + 1, nx);
  sized(x, N + 1, nx);
  sized(pi, N + 1, nx);
  sized(gr, N, nu);
  sized(kff, N, nu);
  sized(u, N, nu);
  for (Eigen::VectorXd* e : {&lo, &hi, &v0, &v, &mu}) e->setZero(m);
  for (Eigen::VectorXd* e : {&l, &dir, &rhs}) e->setZero(std::max(n, 1));
  ws = WorkingSet(m, n);
  warm_row.assign(static_cast<std::size_t>(n), 0);
  warm_side.assign(static_cast<std::size_t>(n), 0);
  last_row.assign(static_cast<std::size_t>(n), 0);
  last_side.assign(static_cast<std::size_t>(n), 0);
  touched_row.assign(static_cast<std::size_t>(n) + 1, 0);
  touched_mu.setZero(n + 1);
  factorise();
  has_affine = !c.isZero(0.0);
  Pc.assign(static_cast<std::size_t>(N) + 1, VecX::Zero(nx));
  for (int k = 0; k <= N; ++k)
    Pc[static_cast<std::size_t>(k)] = Pk[static_cast<std::size_t>(k)] * c;

  // The Gram matrix, column by column: the LQ response (x0 = 0, no affine term) to the row's
  // normal as the gradient is -H^{-1} a_j; its row values are -G(:, j).
  gram.resize(m, m);
  const Eigen::Index response_rows = 2LL * N * nx + static_cast<Eigen::Index>(N) * nu;
  const bool keep_response =
      Bk::kFixed && 8.0 * static_cast<double>(response_rows) * m <= kResponseBytes;
  if (keep_response) response.resize(response_rows, m);
  for (int j = 0; j < m; ++j) {
    add_row_normal(j, 1.0);  // onto gq, gr all zero
    pass(zero_x, gq, gr, false, keep_response);
    row_values(v);
    gram.col(j) = -v;
    if (keep_response) {
      const Eigen::Index lx = static_cast<Eigen::Index>(N) * nx;
      for (int kk = 1; kk <= N; ++kk) {
        const auto kku = static_cast<std::size_t>(kk);
        response.col(j).segment((kk - 1) * nx, nx) = -x[kku];
        response.col(j).segment(lx + (kk - 1) * nx, nx) = -pi[kku];
        response.col(j).segment(2 * lx + (kk - 1) * nu, nu) = -u[kku - 1];
      }
    }
    for (auto& e : gq) e.setZero();
    for (auto& e : gr) e.setZero();
  }
  gram = (0.5 * (gram + gram.transpose())).eval();
}

// P_N = P; for k = N-1..0: [Ruu Sux; Sux' Qxx] = [R S'; S Q] + [B A]' P_{k+1} [B A],
// Ruu = L L', K_k = -Ruu^{-1} Sux, P_k = Qxx - Sux' Ruu^{-1} Sux.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::factorise() {
  Pk[static_cast<std::size_t>(N)] = P;
  MatXZ M(nx, nu + nx);
  MatZZ H(nu + nx, nu + nx);
  MatUU Ruu(nu, nu);
  MatUX Y(nu, nx);
  MatXX Pn(nx, nx);
  MatUU Linv(nu, nu);
  for (int k = N - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    const StageModel& sm = at(k);
    M.noalias() = Pk[ku + 1].lazyProduct(sm.BA);
    H = sm.Hcost;
    H.noalias() += sm.BAt.lazyProduct(M);
    Ruu = H.topLeftCorner(nu, nu);
    if (!cholesky_inverse(Ruu, Linv)) {
      throw std::invalid_argument("QpSolver: unconstrained Riccati recursion broke down");
    }
    Y.noalias() = Linv.lazyProduct(H.topRightCorner(nu, nx));
    K[ku].noalias() = -Linv.transpose().lazyProduct(Y);
    Pn = H.bottomRightCorner(nx, nx);
    Pn.noalias() -= Y.transpose().lazyProduct(Y);
    Pk[ku] = 0.5 * (Pn + Pn.transpose());
    Acl[ku] = sm.A;
    Acl[ku].noalias() += sm.B * K[ku];
    AclT[ku] = Acl[ku].transpose();
    Kt[ku] = K[ku].transpose();
    Rinv[ku].noalias() = Linv.transpose() * Linv;
    RinvBt[ku].noalias() = Rinv[ku] * sm.Bt;
  }
}

// One Riccati pass for the gradient (q, r): backward s_N = q_N, w = s_{k+1} + P_{k+1} b,
// ru = r_k + B'w, kff_k = -Ruu^{-1} ru, s_k = q_k + A'w + K_k' ru; forward u_k = K_k x_k +
// kff_k, x_{k+1} = A x_k + B u_k + b, pi_{k+1} = s_{k+1} + P_{k+1} x_{k+1}. b = c if `affine`.
// Computed in closed-loop form, the same values regrouped: s_k = (q_k + K_k' r_k) +
// (A + B K_k)' w and x_{k+1} = (A + B K_k) x_k + (B kff_k + b), so that the product carried
// from stage to stage is one nx x nx matrix-vector product and the rest is off that chain.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::pass(const VecX& x0, const std::vector<VecX>& lin_q,
                                     const std::vector<VecU>& lin_r, bool affine, bool costates) {
  affine = affine && has_affine;
  const auto uN = static_cast<std::size_t>(N);
  s[uN] = lin_q[uN];
  VecX w(nx), off_chain(nx);
  for (int k = N - 1; k >= 0; --k) {
    const auto ku = static_cast<std::size_t>(k);
    w = s[ku + 1];
    if (affine) w += Pc[ku + 1];
    kff[ku].noalias() = -Rinv[ku].lazyProduct(lin_r[ku]);
    kff[ku].noalias() -= RinvBt[ku].lazyProduct(w);
    if (k == 0) break;
    off_chain = lin_q[ku];
    off_chain.noalias() += Kt[ku].lazyProduct(lin_r[ku]);
    s[ku] = off_chain;
    add_product_split(s[ku], AclT[ku], w);
  }
  x[0] = x0;
  pi[0].setZero();
  for (int k = 0; k < N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const StageModel& sm = at(k);
    u[ku] = kff[ku];
    u[ku].noalias() += K[ku].lazyProduct(x[ku]);
    if (affine) {
      off_chain = c;
    } else {
      off_chain.setZero();
    }
    off_chain.noalias() += sm.B.lazyProduct(kff[ku]);
    x[ku + 1] = off_chain;
    add_product_split(x[ku + 1], Acl[ku], x[ku]);
    if (costates) {
      pi[ku + 1] = s[ku + 1];
      pi[ku + 1].noalias() += Pk[ku + 1].lazyProduct(x[ku + 1]);
    }
  }
}

template <int NX, int NU>
void DualActiveSetCore<NX, NU>::row_values(Eigen::VectorXd& out) const {
  double* o = out.data();
  if constexpr (Bk::kFixed) {  // the inputs lie back to back: one run
    std::copy_n(u[0].data(), static_cast<std::size_t>(N) * NU, o);
  } else {
    for (int k = 0; k < N; ++k) copy_short(u[static_cast<std::size_t>(k)].data(), nu, o + k * nu);
  }
  if (ng > 0) {
    VecG g(ng);
    for (int k = 0; k < N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      g.noalias() = Cg.lazyProduct(x[ku]);
      g.noalias() += Dg.lazyProduct(u[ku]);
      for (int i = 0; i < ng; ++i) o[first_g + k * ng + i] = g(i);
    }
  }
  const int* bx = idxbx.data();
  o += first_x;
  for (int k = 0; k < N; ++k, o += nbx) {
    const double* xk = x[static_cast<std::size_t>(k) + 1].data();
    for (int i = 0; i < nbx; ++i) o[i] = xk[bx[i]];
  }
}

// The row bounds, flat in row order, and the linear terms as fixed-size copies (read once from
// the caller's runs: the dual iterations, the passes and the objective use them).
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::copy_data(const StageData& st, Info& info) {
  const auto copy = [](const double* from, int count, double* to) {
    std::copy_n(from, static_cast<std::size_t>(count), to);
  };
  copy(st.lbu.data(), N * nu, lo.data());
  copy(st.ubu.data(), N * nu, hi.data());
  copy(st.lg.data(), N * ng, lo.data() + first_g);
  copy(st.ug.data(), N * ng, hi.data() + first_g);
  copy(st.lbx.data() + nbx, N * nbx, lo.data() + first_x);  // from x_1
  copy(st.ubx.data() + nbx, N * nbx, hi.data() + first_x);
  if constexpr (Bk::kFixed) {  // fixed-size blocks lie back to back: one run each
    std::copy_n(st.q.data(), static_cast<std::size_t>(N) * NX, q_lin[0].data());
    std::copy_n(st.r.data(), static_cast<std::size_t>(N) * NU, r_lin[0].data());
  } else {
    for (int k = 0; k < N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      copy_short(st.q.data() + k * nx, nx, q_lin[ku].data());
      copy_short(st.r.data() + k * nu, nu, r_lin[ku].data());
    }
  }
  copy_short(st.p.data(), size_x(), q_lin[static_cast<std::size_t>(N)].data());
  int finite = 0;  // |b| < inf; a NaN bound (refused by the check that follows) counts as none
  for (int r = 0; r < m; ++r) {
    finite += static_cast<int>(std::abs(lo(r)) < kInfinity) +
              static_cast<int>(std::abs(hi(r)) < kInfinity);
  }
  info.n_constraints = finite;
}

template <int NX, int NU>
Status DualActiveSetCore<NX, NU>::check_copied_data(const Eigen::VectorXd& x0,
                                                    const StageData& st) const {
  bool finite = all_finite(x0.data(), nx);
  if constexpr (Bk::kFixed) {  // fixed-size blocks lie back to back: one run each
    static_assert(sizeof(VecX) == NX * sizeof(double) && sizeof(VecU) == NU * sizeof(double));
    finite &= all_finite(q_lin[0].data(), static_cast<Eigen::Index>(N + 1) * NX);
    finite &= all_finite(r_lin[0].data(), static_cast<Eigen::Index>(N) * NU);
  } else {
    for (int k = 0; k <= N; ++k)
      finite &= all_finite(q_lin[static_cast<std::size_t>(k)].data(), nx);
    for (int k = 0; k < N; ++k) finite &= all_finite(r_lin[static_cast<std::size_t>(k)].data(), nu);
  }
  if (!finite) return Status::kInvalidInput;
  BoundPairs pairs;
  pairs.add(lo.data(), hi.data(), m);
  pairs.add_ignored(st.lbx[0].data(), st.ubx[0].data(), nbx);
  return pairs.status();
}

// Whether every row of the working set still has a finite bound on its side.
template <int NX, int NU>
bool DualActiveSetCore<NX, NU>::warm_bounds_finite() const {
  bool finite = true;
  for (int p = 0; p < ws.size(); ++p) finite &= std::isfinite(bound_of(p));
  return finite;
}

// The linear terms of the problem minus sum_i mu_i (row i's normal): its unconstrained optimum
// is the QP's optimum for the multipliers mu (stationarity of the Lagrangian), into gq, gr.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::fold_multipliers() {
  for (int k = 0; k < N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    gq[ku] = q_lin[ku];
    gr[ku] = r_lin[ku];
  }
  gq[static_cast<std::size_t>(N)] = q_lin[static_cast<std::size_t>(N)];
  for (int p = 0; p < ws.size(); ++p) add_row_normal(ws.row(p), -mu(ws.row(p)));
}

// (gq, gr) += alpha (row r's normal): a unit on an input, (Cg_i, Dg_i) for a general row, a
// unit on x_{k+1}(idxbx(i)) for a state row.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::add_row_normal(int r, double alpha) {
  const auto [kind, k, i] = row_at(r);
  const auto ku = static_cast<std::size_t>(k);
  if (kind == Kind::kInput) {
    gr[ku](i) += alpha;
  } else if (kind == Kind::kGeneral) {
    gq[ku].noalias() += alpha * Cg.row(i).transpose();
    gr[ku].noalias() += alpha * Dg.row(i).transpose();
  } else {
    gq[ku + 1](idxbx[static_cast<std::size_t>(i)]) += alpha;
  }
}

// The costates of the last pass's solution: pi_k = s_k + P_k x_k.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::costates_of_last_pass() {
  for (int k = 1; k <= N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    pi[ku] = s[ku];
    pi[ku].noalias() += Pk[ku].lazyProduct(x[ku]);
  }
}

// Whether the final solution is the first pass's plus the working set's response columns: when
// the table is kept and those columns cost less than a second pass (which costs about two
// nx x nx products per stage, each on a latency chain).
template <int NX, int NU>
bool DualActiveSetCore<NX, NU>::use_response() const {
  return response.cols() > 0 && static_cast<Eigen::Index>(ws.size()) * response.rows() <=
                                    static_cast<Eigen::Index>(4) * N * size_x() * size_x();
}

// x, pi, u += sum_p mu_p (response column of W_p): the pass with the multipliers folded in is
// linear in them (fixed-size cores: x_1..x_N, pi_1..pi_N and u lie back to back).
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::add_response(bool costates) {
  const Eigen::Index lx = static_cast<Eigen::Index>(N) * size_x();
  const Eigen::Index lu = static_cast<Eigen::Index>(N) * size_u();
  Eigen::Map<Eigen::VectorXd> xs(x[1].data(), lx), ps(pi[1].data(), lx), us(u[0].data(), lu);
  using Column = Eigen::Map<const Eigen::VectorXd>;
  // Two columns per sweep: x, pi and u are read and written once per pair.
  int p = 0;
  for (; p + 2 <= ws.size(); p += 2) {
    const int r = ws.row(p), t = ws.row(p + 1);
    const double m_r = mu(r), m_t = mu(t);
    const double *a = response.col(r).data(), *b = response.col(t).data();
    xs.noalias() += m_r * Column(a, lx) + m_t * Column(b, lx);
    if (costates) ps.noalias() += m_r * Column(a + lx, lx) + m_t * Column(b + lx, lx);
    us.noalias() += m_r * Column(a + 2 * lx, lu) + m_t * Column(b + 2 * lx, lu);
  }
  if (p < ws.size()) {
    const int r = ws.row(p);
    const double m_r = mu(r);
    const double* a = response.col(r).data();
    xs.noalias() += m_r * Column(a, lx);
    if (costates) ps.noalias() += m_r * Column(a + lx, lx);
    us.noalias() += m_r * Column(a + 2 * lx, lu);
  }
}

// x, u (and pi if `costates`) for the current multipliers, and v from them: the last pass's if
// it was for them (with no row in the working set: the first pass's), else the first pass's
// plus the working set's response columns, else one more pass.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::primal_for_multipliers(bool costates) {
  if (primal_current) {
    if (costates && !pi_current) costates_of_last_pass();
  } else if (first_pass_intact && use_response()) {
    if (costates) costates_of_last_pass();  // the first pass's, before the columns join
    add_response(costates);
    row_values(v);
  } else {
    fold_multipliers();
    pass(x[0], gq, gr, true, costates);
    row_values(v);
  }
  first_pass_intact = first_pass_intact && primal_current;
  primal_current = true;
  pi_current = pi_current || costates;
}

// The bound a working-set row is held at.
template <int NX, int NU>
double DualActiveSetCore<NX, NU>::bound_of(int p) const {
  const int r = ws.row(p);
  return ws.side(p) > 0 ? lo(r) : hi(r);
}

// mu_W = G_WW^{-1} (b_W - v0_W); while a multiplier has the wrong sign, drop the most wrong row
// and solve again. Leaves mu on W (zero elsewhere) and v = v0 + G mu.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::solve_working_set() {
  for (int p = 0; p < ws.size(); ++p) rhs(p) = bound_of(p) - v0(ws.row(p));
  ws.forward_substitute(rhs.data(), l.data());
  for (;;) {  // a removal rotates l along: no new forward substitution
    const int q = ws.size();
    ws.back_substitute(l.data(), dir.data());
    int worst = -1;
    double worst_value = 0.0;
    for (int p = 0; p < q; ++p) {
      const double signed_mu = ws.side(p) * dir(p);
      if (signed_mu < worst_value) worst_value = signed_mu, worst = p;
    }
    if (worst < 0) break;
    ws.remove(worst, l.data());
  }
  mu.setZero();
  for (int p = 0; p < ws.size(); ++p) mu(ws.row(p)) = dir(p);
  if (ws.size() == 0) {
    v = v0;
    primal_current = first_pass_intact;  // pi then still the first pass's if it was
    pi_current = pi_current && primal_current;
  } else {
    v = v0;
    update_values(ws.rows(), dir.data(), ws.size());
  }
}

// v += sum_p change[p] G(:, rows[p]), or v afresh by a pass when those columns cost more.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::update_values(const int* rows, const double* change, int count) {
  if (values_by_pass(count)) {
    values_by_folded_pass();
    return;
  }
  add_gram_columns(rows, change, count);
  primal_current = pi_current = false;
}

// v += sum_p c[p] G(:, rows[p]): four columns per sweep over v, which is read and written once
// per sweep instead of once per column.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::add_gram_columns(const int* rows, const double* c, int count) {
  int p = 0;
  for (; p + 4 <= count; p += 4) {
    v.noalias() += c[p] * gram.col(rows[p]) + c[p + 1] * gram.col(rows[p + 1]) +
                   c[p + 2] * gram.col(rows[p + 2]) + c[p + 3] * gram.col(rows[p + 3]);
  }
  for (; p < count; ++p) v.noalias() += c[p] * gram.col(rows[p]);
}

// Whether bringing v up to date from `columns` columns of G (m values each, read from a matrix
// that at long horizons no longer fits the cache) costs more than a pass with the multipliers
// folded in (about two nx x nx products per stage on a latency chain).
template <int NX, int NU>
bool DualActiveSetCore<NX, NU>::values_by_pass(int columns) const {
  return static_cast<long long>(columns) * m >
         static_cast<long long>(kPassColumns) * N * size_x() * size_x();
}

// v from a pass with the multipliers folded in: exact for mu, whatever the updates before; and
// x, u are then the primal solution for mu.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::values_by_folded_pass() {
  fold_multipliers();
  pass(x[0], gq, gr, true, false);
  row_values(v);
  primal_current = true;
  first_pass_intact = pi_current = false;
}

// Whether every working-set row's value is within `tol` of the bound it is held at.
template <int NX, int NU>
bool DualActiveSetCore<NX, NU>::working_set_at_bounds(double tol) const {
  bool at = true;
  for (int p = 0; p < ws.size(); ++p) at &= std::abs(v(ws.row(p)) - bound_of(p)) <= tol;
  return at;
}

// The largest bound violation of the row values v over all rows (0 if none), vectorised.
template <int NX, int NU>
double DualActiveSetCore<NX, NU>::max_violation() const {
  return m > 0 ? std::max(0.0, (lo - v).cwiseMax(v - hi).maxCoeff()) : 0.0;
}

// The row outside the working set that violates its bounds most (by more than tol), or -1.
// Working-set rows sit at their bounds (to round-off, far below tol), so the maximum over all
// rows answers the common case, nothing violated, without the per-row test.
template <int NX, int NU>
int DualActiveSetCore<NX, NU>::most_violated(double tol) const {
  if (max_violation() <= tol) return -1;
  int best = -1;
  double worst = tol;
  for (int r = 0; r < m; ++r) {
    const double e = std::max(lo(r) - v(r), v(r) - hi(r));
    if (e > worst && ws.position(r) < 0) worst = e, best = r;
  }
  return best;
}

// Brings row j into the working set (Goldfarb-Idnani step): its multiplier grows in the
// direction that reduces the violation while the working-set rows stay at their bounds; a row
// whose multiplier reaches zero first is dropped (partial step) and the step repeated.
template <int NX, int NU>
Status DualActiveSetCore<NX, NU>::add(int j, const Settings& cfg, int& changes, int cap,
                                      std::chrono::steady_clock::time_point start) {
  const int sj = v(j) < lo(j) ? 1 : -1;
  const double target = sj > 0 ? lo(j) : hi(j);
  const double* gj = gram.col(j).data();
  const double dependent = kDependent * std::max(gram(j, j), 1e-300);
  // The rows whose multipliers this join may change, and their multipliers now (mu_j = 0).
  const int q0 = ws.size();
  for (int p = 0; p < q0; ++p) {
    touched_row[static_cast<std::size_t>(p)] = ws.row(p);
    touched_mu(p) = mu(ws.row(p));
  }
  touched_row[static_cast<std::size_t>(q0)] = j;
  touched_mu(q0) = 0.0;
  Status status = Status::kSolved;
  double z = ws.project(gj, j, l.data());  // after a drop: rotated along with the factor
  for (;;) {
    if (changes >= cap) {
      status = Status::kMaxIterations;
      break;
    }
    if (cfg.time_limit_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            cfg.time_limit_s) {
      status = Status::kTimeLimit;
      break;
    }
    const int q = ws.size();
    ws.back_substitute(l.data(), dir.data());  // G_WW^{-1} G_Wj
    // Per unit step t: mu_j += sj, mu_W -= sj dir; v_j moves by sj z towards the bound
    // (z = G_jj - G_jW G_WW^{-1} G_Wj), the other rows' values by sj (G_j - G_W dir).
    const double gap = std::abs(target - v(j));
    const double t_full = z > dependent ? gap / z : kInfinity;
    double t_dual = kInfinity;
    int block = -1;
    for (int p = 0; p < q; ++p) {
      const double rate = -ws.side(p) * sj * dir(p);  // d(side_p mu_p)/dt
      if (rate < 0.0) {
        const double t = ws.side(p) * mu(ws.row(p)) / -rate;
        if (t < t_dual) t_dual = t, block = p;
      }
    }
    if (block < 0 && t_full == kInfinity) {
      status = Status::kInfeasible;
      break;
    }
    const double t = std::min(t_full, std::max(t_dual, 0.0));
    if (t > 0.0) {
      mu(j) += sj * t;
      v(j) += sj * t * z;
      for (int p = 0; p < q; ++p) mu(ws.row(p)) -= sj * t * dir(p);
    }
    ++changes;
    if (block >= 0 && t_dual < t_full) {
      mu(ws.row(block)) = 0.0;
      ws.remove(block, l.data());
      z += l[q - 1] * l[q - 1];  // the share of G_Wj the dropped row had taken
      continue;
    }
    if (ws.full()) {
      status = Status::kNumericalError;
      break;
    }
    ws.append(j, sj, l.data(), z);
    break;
  }
  // The other rows' values, for the multipliers' change over the join. After a pass v_j is the
  // pass's (what the drift guard checks); from G's columns it is as tracked, set to its bound.
  for (int p = 0; p <= q0; ++p)
    touched_mu(p) = mu(touched_row[static_cast<std::size_t>(p)]) - touched_mu(p);
  update_values(touched_row.data(), touched_mu.data(), q0 + 1);
  if (!primal_current && status == Status::kSolved) v(j) = target;
  return status;
}

template <int NX, int NU>
Status DualActiveSetCore<NX, NU>::solve(const Eigen::VectorXd& x0, const StageData& st,
                                        Solution& out, const Settings& cfg, Info& info) noexcept {
  const auto start = std::chrono::steady_clock::now();
  info = Info{};
  const auto finish = [&](Status status) {
    info.status = status;
    info.solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return status;
  };
  // check_qp_input's rules, on the flat copies.
  Status status = Status::kInvalidInput;
  if (qp_sizes_ok({N, nx, nu, nbx, ng}, x0, st, out)) {
    copy_data(st, info);
    status = check_copied_data(x0, st);
  }
  if (status != Status::kSolved) {
    have_warm = false;
    return finish(status);
  }

  // Unconstrained optimum and its row values.
  const VecX x0v = x0;
  pass(x0v, q_lin, r_lin, true, false);  // the problem's own linear terms
  row_values(v0);
  primal_current = first_pass_intact = true;
  pi_current = false;

  // Start: the previous working set, where its bounds are still finite and its rows still
  // independent; multipliers of the wrong sign dropped. G is constant, so while the set has not
  // been shifted since the last solve ended on it, its factor is still that of G_WW.
  const bool warm = cfg.warm_start && have_warm;
  if (!(warm && factor_is_warm_set && warm_bounds_finite())) {
    // The rows whose bound is still finite, factorised at once; if one depends on the others,
    // row by row, skipping it.
    int count = 0;
    for (int p = 0; warm && p < warm_size; ++p) {
      const auto pu = static_cast<std::size_t>(p);
      const int r = warm_row[pu];
      if (!std::isfinite(warm_side[pu] > 0 ? lo(r) : hi(r))) continue;
      warm_row[static_cast<std::size_t>(count)] = r;
      warm_side[static_cast<std::size_t>(count)] = warm_side[pu];
      ++count;
    }
    if (!ws.factorise(gram, warm_row.data(), warm_side.data(), count, kDependent)) {
      for (int p = 0; p < count && !ws.full(); ++p) {
        const auto pu = static_cast<std::size_t>(p);
        const int r = warm_row[pu];
        const double z = ws.project(gram.col(r).data(), r, l.data());
        if (z > kDependent * gram(r, r)) ws.append(r, warm_side[pu], l.data(), z);
      }
    }
  }
  solve_working_set();

  const int cap = cfg.max_working_set_changes > 0 ? cfg.max_working_set_changes : 10 * n + 100;
  const double tol = cfg.tol_violation;
  int changes = 0;
  status = Status::kSolved;
  for (int refinement = 0;; ++refinement) {
    const int changes_before = changes;
    for (int j = most_violated(tol); j >= 0 && status == Status::kSolved; j = most_violated(tol)) {
      status = add(j, cfg, changes, cap, start);
    }
    // With no change in this round the values are still the factor's own: nothing drifted.
    if (status != Status::kSolved || changes == changes_before) break;
    // Against drift in the incremental updates: the primal solution for these multipliers and
    // its row values, exact for them. Done if nothing is violated and the working set's rows
    // are at their bounds (the multipliers then satisfy the KKT conditions as they are); else
    // the multipliers afresh from the factor, and the loop goes on from there (at most twice).
    primal_for_multipliers(cfg.costates);
    if (refinement == 2 || (most_violated(tol) < 0 && working_set_at_bounds(kDriftShare * tol))) {
      break;
    }
    solve_working_set();
  }
  info.iterations = changes;
  primal_for_multipliers(cfg.costates);
  const double violation = max_violation();
  info.res_primal = violation;
  info.res_dual = 0.0;
  info.res_comp = 0.0;
  if (status == Status::kSolved && violation > cfg.acceptable_factor * tol) {
    status = Status::kNumericalError;
  }
  write_solution(out, cfg.costates);
  out.objective = stages.objective(P, q_lin, r_lin, q_lin[static_cast<std::size_t>(N)], x, u);
  info.objective = out.objective;
  if (status == Status::kSolved) {
    warm_size = ws.size();
    for (int p = 0; p < warm_size; ++p) {
      warm_row[static_cast<std::size_t>(p)] = ws.row(p);
      warm_side[static_cast<std::size_t>(p)] = ws.side(p);
    }
    have_warm = true;
  } else {
    have_warm = false;
  }
  factor_is_warm_set = have_warm;
  return finish(status);
}

// Receding horizon: a row of stage k becomes the same row of stage k - 1; stage 0's rows leave.
// A row of the last stage also stays where it is, as the guess for the stage that comes in:
// what bound the horizon's end before is likely to bind it again (on the TORCS lap at 20
// stages one join in eight was such a row). If it does not, its multiplier comes out of sign
// and the warm start drops it, which costs less than a join.
template <int NX, int NU>
void DualActiveSetCore<NX, NU>::shift_warm_start() noexcept {
  factor_is_warm_set = false;
  if (!have_warm) return;
  int last = 0;  // the last stage's rows, kept aside before the compaction overwrites them
  for (int p = 0; p < warm_size; ++p) {
    const int r = warm_row[static_cast<std::size_t>(p)];
    if (row_at(r).k != N - 1) continue;
    last_row[static_cast<std::size_t>(last)] = r;
    last_side[static_cast<std::size_t>(last)] = warm_side[static_cast<std::size_t>(p)];
    ++last;
  }
  int kept = 0;
  for (int p = 0; p < warm_size; ++p) {
    const int r = row_a_stage_earlier(warm_row[static_cast<std::size_t>(p)]);
    if (r < 0) continue;
    warm_row[static_cast<std::size_t>(kept)] = r;
    warm_side[static_cast<std::size_t>(kept)] = warm_side[static_cast<std::size_t>(p)];
    ++kept;
  }
  for (int p = 0; p < last && kept < n; ++p, ++kept) {
    warm_row[static_cast<std::size_t>(kept)] = last_row[static_cast<std::size_t>(p)];
    warm_side[static_cast<std::size_t>(kept)] = last_side[static_cast<std::size_t>(p)];
  }
  warm_size = kept;
}

template <int NX, int NU>
void DualActiveSetCore<NX, NU>::write_solution(Solution& out, bool costates) const {
  if constexpr (Bk::kFixed) {  // fixed-size blocks lie back to back: one run each
    std::copy_n(x[0].data(), static_cast<std::size_t>(N + 1) * NX, out.x.data());
    if (costates) std::copy_n(pi[0].data(), static_cast<std::size_t>(N + 1) * NX, out.pi.data());
    std::copy_n(u[0].data(), static_cast<std::size_t>(N) * NU, out.u.data());
  } else {
    for (int k = 0; k <= N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      copy_short(x[ku].data(), nx, out.x.data() + k * nx);
      if (costates) copy_short(pi[ku].data(), nx, out.pi.data() + k * nx);
      if (k < N) copy_short(u[ku].data(), nu, out.u.data() + k * nu);
    }
  }
  if (!costates) out.pi.set_zero();
  for (StageVectors* lam :
       {&out.lam_lbx, &out.lam_ubx, &out.lam_lbu, &out.lam_ubu, &out.lam_lg, &out.lam_ug}) {
    lam->set_zero();
  }
  for (int p = 0; p < ws.size(); ++p) {
    const int r = ws.row(p);
    const auto [kind, k, i] = row_at(r);
    const auto ku = static_cast<std::size_t>(k);
    const double lower = std::max(mu(r), 0.0), upper = std::max(-mu(r), 0.0);
    if (kind == Kind::kInput) {
      out.lam_lbu[ku](i) = lower;
      out.lam_ubu[ku](i) = upper;
    } else if (kind == Kind::kGeneral) {
      out.lam_lg[ku](i) = lower;
      out.lam_ug[ku](i) = upper;
    } else {
      out.lam_lbx[ku + 1](i) = lower;
      out.lam_ubx[ku + 1](i) = upper;
    }
  }
}

}  // namespace mpcue::solver::detail
