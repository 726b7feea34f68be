#pragma once
// The dual active-set core (docs/solver.md, "Dual active set"): Goldfarb and Idnani's dual
// method on the condensed QP, worked entirely in the space of the constraint multipliers.
//
// Condensed, the QP is min 1/2 U'HU + g'U s.t. lb <= A U + e <= ub in the inputs U (the states
// eliminated by the dynamics). H and A are fixed at set-up; g and e change with x0 and the
// linear terms. Never forming H or A:
//   * the unconstrained optimum U0 = -H^{-1} g and its row values v0 = A U0 + e come from one
//     Riccati pass of the unconstrained LQ problem (factorised once at set-up), O(N nx^2);
//   * with signed multipliers mu (mu_i > 0: lower bound active, < 0: upper bound active) the
//     minimiser of J - sum mu_i (row_i) has row values v = v0 + G mu, G = A H^{-1} A' (the
//     constraint Gram matrix, constant: one Riccati pass per row at set-up);
//   * the dual method keeps mu optimal on a working set W (G_WW mu_W = b_W - v0_W, b the active
//     bounds, mu dual feasible) and adds the most violated row, stepping partially and dropping
//     a row whose multiplier would change sign; each change costs O(q^2) in the Cholesky factor
//     of G_WW (working_set.hpp). Only v_j is needed between a join's partial steps, so v is
//     brought up to date once per join: from G's columns, O(m q), or by a Riccati pass with the
//     multipliers folded into the linear terms, O(N nx^2), whichever costs less
//     (values_by_pass());
//   * the primal solution is such a pass (the last one, if it was for the final multipliers;
//     else the first pass plus the working set's response columns, or one more pass): exact to
//     round-off once the working set is right (primal_for_multipliers()).
// A warm start factorises the previous working set (shifted by a stage, the last stage's rows
// kept as well) at once and drops rows whose multiplier comes out of sign, so a
// receding-horizon solve typically needs 0-2 changes.
//
// Constraint rows, by kind and within a kind by stage k = 0..N-1 (the order of StageData's runs,
// so that the bounds are one copy per kind and side, the inputs' row values one):
//   u_k(i) at k nu + i;  (Cg x_k + Dg u_k)(i) at N nu + k ng + i;
//   x_{k+1}(idxbx(i)) at N (nu + ng) + k nbx + i.

#include <chrono>
#include <stdexcept>
#include <vector>

#include "qp_input_check.hpp"
#include "riccati_core.hpp"
#include "small_blocks.hpp"
#include "stage_models.hpp"
#include "working_set.hpp"

namespace mpcue::solver::detail {

template <int NX, int NU>
class DualActiveSetCore final : public CoreBase {
 public:
  using Bk = Blocks<NX, NU>;
  using VecX = typename Bk::VecX;
  using VecU = typename Bk::VecU;
  using VecG = typename Bk::VecG;
  using MatXX = typename Bk::MatXX;
  using MatXU = typename Bk::MatXU;
  using MatUX = typename Bk::MatUX;
  using MatUU = typename Bk::MatUU;
  using MatXZ = typename Bk::MatXZ;
  using MatZZ = typename Bk::MatZZ;
  using MatGX = typename Bk::MatGX;
  using MatGU = typename Bk::MatGU;

  DualActiveSetCore(const LqProblemData& d, int horizon);
  Status solve(const Eigen::VectorXd& x0, const StageData& st, Solution& out, const Settings& cfg,
               Info& info) noexcept override;
  void shift_warm_start() noexcept override;

  /// Rows of the constraint Gram matrix (for the set-up's memory estimate).
  static long long rows(const LqProblemData& d, int horizon) {
    return static_cast<long long>(horizon) * (d.nu() + d.ng() + d.nbx());
  }

 private:
  int N, nx, nu, nbx, ng, m, n;
  int first_g, first_x;  // the first general row and the first state row
  // A row's kind, stage and index within its stage.
  enum class Kind { kInput, kGeneral, kState };
  struct RowAt {
    Kind kind;
    int k, i;
  };
  [[nodiscard]] RowAt row_at(int r) const {
    if (r < first_g) return {Kind::kInput, r / nu, r % nu};
    if (r < first_x) return {Kind::kGeneral, (r - first_g) / ng, (r - first_g) % ng};
    return {Kind::kState, (r - first_x) / nbx, (r - first_x) % nbx};
  }
  // The same row one stage earlier (the receding horizon's shift), or -1 for a stage-0 row.
  [[nodiscard]] int row_a_stage_earlier(int r) const {
    const RowAt a = row_at(r);
    if (a.k == 0) return -1;
    return r - (a.kind == Kind::kInput ? nu : a.kind == Kind::kGeneral ? ng : nbx);
  }
  // nx and nu as compile-time constants in the fixed-size cores: loops over them unroll.
  [[nodiscard]] int size_x() const { return NX == Eigen::Dynamic ? nx : NX; }
  [[nodiscard]] int size_u() const { return NU == Eigen::Dynamic ? nu : NU; }
  using StageModel = typename StageModels<NX, NU>::Model;
  StageModels<NX, NU> stages;
  [[nodiscard]] const StageModel& at(int k) const { return stages.at(k); }
  MatXX P;
  VecX c, zero_x;
  MatGX Cg;
  MatGU Dg;
  std::vector<int> idxbx;

  // Unconstrained Riccati factorisation (value function 1/2 x'P_k x + s_k'x).
  std::vector<MatXX> Pk;
  std::vector<MatUX> K;
  // The pass in closed-loop form (pass()): A_k + B_k K_k and its transpose, K_k', Ruu_k^{-1}
  // and Ruu_k^{-1} B_k'. Each recursion then has one nx x nx product on its critical path.
  std::vector<MatXX> Acl, AclT;
  std::vector<MatXU> Kt;
  std::vector<MatUU> Rinv;
  std::vector<MatUX> RinvBt;
  std::vector<VecX> Pc;  // P_k c, the affine term's share of the backward pass
  bool has_affine = false;

  Eigen::MatrixXd gram;  // m x m, column j: the row values' response to a unit multiplier on j
  // The primal response to a unit multiplier, column j: x_1..x_N, pi_1..pi_N, u_0..u_{N-1} of
  // the pass that built G(:, j), with the sign of the fold (-). Kept in the fixed-size cores
  // while it fits kResponseBytes: the final solution is then the first pass's plus a few of
  // these columns instead of a second pass (use_response()).
  static constexpr double kResponseBytes = 2.0 * 1024 * 1024;
  Eigen::MatrixXd response;
  [[nodiscard]] bool use_response() const;
  // v from G's columns costs m values per column; from a pass, about this many columns' worth
  // per N nx^2 (values_by_pass(), measured on the MPC's QPs, docs/solver.md).
  static constexpr int kPassColumns = 4;
  // The drift guard's test of a pass's values: the working set's rows this share of
  // tol_violation from their bounds at most.
  static constexpr double kDriftShare = 0.01;
  // A row whose Gram entry left after projecting out the working set is at most this share of
  // its own depends linearly on the set.
  static constexpr double kDependent = 1e-12;
  void add_response(bool costates);
  void costates_of_last_pass();
  WorkingSet ws;

  // Work space.
  std::vector<VecX> gq, s, x, pi;
  std::vector<VecU> gr, kff, u;
  // The problem's linear terms, fixed-size: q_k (k < N) and p (k = N); r_k.
  std::vector<VecX> q_lin;
  std::vector<VecU> r_lin;
  Eigen::VectorXd lo, hi, v0, v, mu, l, dir, rhs;
  // Warm start: the working set of the last solved QP (rows, sides).
  std::vector<int> warm_row, warm_side;
  std::vector<int> last_row, last_side;  // shift_warm_start()'s last-stage rows
  int warm_size = 0;
  bool factor_is_warm_set = false;  // ws and its factor are the warm set (no shift since)
  // The rows a join may change the multiplier of (W when it began, and j) and their multipliers
  // then: v is brought up to date from these once the join is done.
  std::vector<int> touched_row;
  Eigen::VectorXd touched_mu;
  // x, u (and s) are the pass for the current multipliers; first_pass_intact: they are still
  // the first pass's (the multipliers zero); pi_current: pi is theirs too.
  bool primal_current = false, first_pass_intact = false, pi_current = false;

  void factorise();
  // A pass for the linear terms lin_q (N + 1 stages), lin_r (N): the problem's own (q_lin,
  // r_lin) or with the multipliers folded in (gq, gr).
  void pass(const VecX& x0, const std::vector<VecX>& lin_q, const std::vector<VecU>& lin_r,
            bool affine, bool costates);
  void row_values(Eigen::VectorXd& out) const;
  void copy_data(const StageData& st, Info& info);
  Status check_copied_data(const Eigen::VectorXd& x0, const StageData& st) const;
  void fold_multipliers();
  void add_row_normal(int r, double alpha);
  [[nodiscard]] bool warm_bounds_finite() const;
  double bound_of(int p) const;
  void solve_working_set();
  void add_gram_columns(const int* rows, const double* c, int count);
  void update_values(const int* rows, const double* change, int count);
  [[nodiscard]] bool values_by_pass(int columns) const;
  void values_by_folded_pass();
  [[nodiscard]] bool working_set_at_bounds(double tol) const;
  [[nodiscard]] double max_violation() const;
  int most_violated(double tol) const;
  Status add(int j, const Settings& cfg, int& changes, int cap,
             std::chrono::steady_clock::time_point start);
  void primal_for_multipliers(bool costates);
  void write_solution(Solution& out, bool costates) const;
};

}  // namespace mpcue::solver::detail
