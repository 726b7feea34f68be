#pragma once
// The interior-point core's class: block types, time-invariant data, work space, set-up.
// Templated on the block sizes (NX, NU): compile-time sizes for the MCA shapes, Eigen::Dynamic
// (with the fixed capacities kMaxStates / kMaxInputs) for everything else. Its member functions
// are defined in the parts, as HPIPM separates them (docs/solver.md, "Source map"):
//   riccati_kkt.hpp        factorise / solve the Riccati recursion of the Newton (KKT) system
//   riccati_residuals.hpp  bound, dynamics and dual residuals; convergence test and merit
//   riccati_start.hpp      input checks, rows, cold / warm starting points, warm-start storage,
//                          the returned solution
//   riccati_ipm.hpp        the iteration loop: predictor, corrector, Gondzio, step length
// riccati_core_impl.hpp includes them all; riccati_core_{8x2,4x1,generic}.cpp instantiate it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "riccati_core.hpp"
#include "small_blocks.hpp"
#include "stage_models.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
class Core final : public CoreBase {
 public:
  using Bk = Blocks<NX, NU>;
  static constexpr int MG = Bk::MG;
  using VecX = typename Bk::VecX;
  using VecU = typename Bk::VecU;
  using VecG = typename Bk::VecG;
  using MatXX = typename Bk::MatXX;
  using MatXU = typename Bk::MatXU;
  using MatUX = typename Bk::MatUX;
  using MatUU = typename Bk::MatUU;
  using MatXZ = typename Bk::MatXZ;
  using MatZZ = typename Bk::MatZZ;
  using MatZX = typename Bk::MatZX;
  using MatXUt = MatXU;
  using MatGX = typename Bk::MatGX;
  using MatGU = typename Bk::MatGU;

  // The Riccati factorisation of one Newton matrix (depends on the barrier weights only):
  //   P_N = P + Wx_N
  //   for k = N-1 .. 0:
  //     [Ruu Sux; Sux' Qxx] = [R_k S_k'; S_k Q_k] + [B A]' P_{k+1} [B A]      (R_k = R + W ...)
  //     Ruu = L L',  Y = L^{-1} Sux,  K_k = -L^{-T} Y,  P_k = Qxx - Y'Y        (k >= 1)
  // Linv = L^{-1} (lower triangular, nu x nu) is stored: Ruu^{-1} v = Linv' (Linv v) is two
  // tiny fixed-size products in the solve passes instead of two triangular solves.
  struct Factorisation {
    std::vector<MatXX> P;     // k = 0..N (P_0 unused)
    std::vector<MatUX> K;     // k = 0..N-1
    std::vector<MatUU> Linv;  // k = 0..N-1
    void resize(int n, int nx, int nu) {
      P.assign(n + 1, MatXX::Zero(nx, nx));
      K.assign(n, MatUX::Zero(nu, nx));
      Linv.assign(n, MatUU::Identity(nu, nu));
    }
  };

  Core(const LqProblemData& d, int horizon);
  Status solve(const Eigen::VectorXd& x0, const StageData& st, Solution& out, const Settings& cfg,
               Info& info) noexcept override;
  void shift_warm_start() noexcept override;

 private:
  int N, nx, nu, nbx, ng, nc;
  // Per-stage offsets of the one-sided rows inside a stage block of nc slots.
  int off_lu, off_uu, off_lx, off_ux, off_lg, off_ug;

  // The distinct stage models (one if time-invariant); stage k's by at(k).
  using StageModel = typename StageModels<NX, NU>::Model;
  StageModels<NX, NU> stages;
  [[nodiscard]] const StageModel& at(int k) const { return stages.at(k); }
  MatXX P;
  VecX c;
  MatGX Cg;
  MatGU Dg;
  std::vector<int> idxbx;

  Factorisation nominal;  // W = 0: precomputed once at set-up
  Factorisation fact;     // current Newton matrix

  // Iterate and work space, stage-wise.
  std::vector<VecX> x, dx, pi, dpi, gq, s, rdx, dyn, cvec;
  std::vector<VecU> u, du, gr, kff, rdu;
  // Saved direction while a Gondzio corrector is tried.
  std::vector<VecX> dx_keep, dpi_keep;
  std::vector<VecU> du_keep;
  // One-sided rows, flat: stage k occupies [k*nc, (k+1)*nc).
  Eigen::VectorXd h, mask, t, lam, gz, rp, dt, dlam, dt_aff, dlam_aff, mvec, w, comp, tau, dt_keep,
      dlam_keep;

  // Warm start storage.
  std::vector<VecX> xw, piw;
  std::vector<VecU> uw;
  std::vector<MatUX> Kw;
  Eigen::VectorXd tw, lamw;
  // Best iterate of the current solve.
  std::vector<VecX> bx, bpi;
  std::vector<VecU> bu;
  Eigen::VectorXd bt, blam;

  // Scalars of the current solve, shared by its parts.
  int m = 0;                // finite one-sided rows
  double gscale = 1.0;      // largest linear term (scale of the dual tolerance)
  double mu_mean = 0.0;     // mean complementarity product t_i lam_i
  double dual_scale = 1.0;  // max(gscale, largest multiplier)
  double best_merit = kInfinity;
  Info best_info;

  // KKT system (riccati_kkt.hpp): factorise and solve the Newton step's Riccati recursion.
  bool factorise(const Eigen::VectorXd* weights, Factorisation& f);
  void solve_lq(const Factorisation& f, const VecX& x0, const std::vector<VecX>& b,
                std::vector<VecX>& xo, std::vector<VecU>& uo, std::vector<VecX>& pio);
  void base_gradient(const StageData& st);
  void newton_gradient();
  void direction(const VecX& zero);

  // Residuals (riccati_residuals.hpp).
  void constraint_values(const std::vector<VecX>& xs, const std::vector<VecU>& us,
                         Eigen::VectorXd& out) const;
  double dual_residual(const StageData& st);
  double dynamics_residual(const VecX& x0);
  void linear_term_scale(const StageData& st);
  void residuals(const VecX& x0, const StageData& st, Info& info);
  bool converged(const Settings& cfg, const Info& info) const;
  double merit(const Settings& cfg, const Info& info) const;

  // Rows, starting points, warm start and the solution (riccati_start.hpp).
  Status check_input(const Eigen::VectorXd& x0, const StageData& st, const Solution& out) const;
  void set_rows(const StageData& st);
  void unconstrained_point(const VecX& x0, const StageData& st);
  bool strictly_inside() const;
  void accept_unconstrained(const VecX& x0, const StageData& st, Solution& out, Info& info);
  void start_cold(const VecX& x0, const StageData& st, bool recompute);
  void start_warm(const VecX& x0);
  void start_slacks(double margin);
  void write_solution(const StageData& st, Solution& out) const;
  void store_warm();

  // The iteration loop (riccati_ipm.hpp).
  struct Step {
    double alpha_aff, sigma, alpha_max;
  };
  Step newton_direction(const Settings& cfg, double mu, const VecX& zero);
  double max_step(const Eigen::VectorXd& dtv, const Eigen::VectorXd& dlv) const;
  void take_step(double alpha);
  void save_best(const Info& info);
  Status restore_best(const Settings& cfg, Info& info);
};

template <int NX, int NU>
Core<NX, NU>::Core(const LqProblemData& d, int horizon) {
  N = horizon;
  nx = d.nx();
  nu = d.nu();
  if ((NX != Eigen::Dynamic && nx != NX) || (NU != Eigen::Dynamic && nu != NU)) {
    throw std::invalid_argument("RiccatiQpSolver: core size mismatch");
  }
  nbx = d.nbx();
  ng = d.ng();
  nc = 2 * (nu + nbx + ng);
  off_lu = 0;
  off_uu = nu;
  off_lx = 2 * nu;
  off_ux = 2 * nu + nbx;
  off_lg = 2 * nu + 2 * nbx;
  off_ug = 2 * nu + 2 * nbx + ng;

  P = d.P;
  c = d.c;
  stages = StageModels<NX, NU>(d, N);
  Cg.resize(ng, nx);
  Dg.resize(ng, nu);
  if (ng > 0) {
    Cg = d.Cg;
    Dg = d.Dg;
  }
  idxbx = d.idxbx;

  auto stage_vectors = [](auto& v, int count, int size) {
    v.resize(count);
    for (auto& e : v) e.setZero(size);
  };
  nominal.resize(N, nx, nu);
  fact.resize(N, nx, nu);
  for (auto* v : {&x, &dx, &rdx, &pi, &dpi, &gq, &s, &xw, &piw, &bx, &bpi, &dx_keep, &dpi_keep}) {
    stage_vectors(*v, N + 1, nx);
  }
  stage_vectors(dyn, N, nx);
  stage_vectors(cvec, N, nx);
  for (auto& v : cvec) v = c;
  for (auto* v : {&u, &du, &rdu, &gr, &kff, &uw, &bu, &du_keep}) stage_vectors(*v, N, nu);
  Kw.assign(N, MatUX::Zero(nu, nx));
  const int total = (N + 1) * nc;
  for (Eigen::VectorXd* v :
       {&h,    &mask, &t,  &lam,  &gz, &rp,   &dt,   &dlam, &dt_aff,  &dlam_aff,
        &mvec, &w,    &tw, &lamw, &bt, &blam, &comp, &tau,  &dt_keep, &dlam_keep}) {
    v->setZero(total);
  }
  if (!factorise(nullptr, nominal)) {
    throw std::invalid_argument("RiccatiQpSolver: unconstrained Riccati recursion broke down");
  }
}

}  // namespace mpcue::solver::detail
