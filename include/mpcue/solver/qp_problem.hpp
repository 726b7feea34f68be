#pragma once
// The QP the Riccati solver solves (docs/solver.md):
//
//   minimise  sum_{k=0}^{N-1} [ 1/2 x_k'Q x_k + x_k'S u_k + 1/2 u_k'R u_k + q_k'x_k + r_k'u_k ]
//             + 1/2 x_N'P x_N + p'x_N
//   s.t.      x_{k+1} = A x_k + B u_k + c,            x_0 given,
//             lbu_k <= u_k <= ubu_k                    k = 0..N-1,
//             lbx_k <= x_k[idxbx] <= ubx_k             k = 1..N   (a chosen subset of states),
//             lg_k  <= Cg x_k + Dg u_k <= ug_k         k = 0..N-1 (a few general rows).
//
// Split in what is fixed at set-up (LqProblemData: dimensions, dynamics, quadratic cost, which
// rows are constrained) and what changes every tick (StageData: linear terms and bounds).

#include <Eigen/Dense>
#include <vector>

#include "mpcue/solver/stage_vectors.hpp"

namespace mpcue::solver {

/// Capacities of the fixed-capacity blocks of the solver's generic core (Eigen matrices of
/// run-time size within these maxima): sized for the coupled hexapod QP (24 states, 6 inputs,
/// 12 general rows per stage: docs/solver.md); larger problems are refused at set-up.
inline constexpr int kMaxStates = 24;
inline constexpr int kMaxInputs = 6;
inline constexpr int kMaxGeneralConstraints = 12;

/// The dynamics and stage cost of one stage when they vary over the horizon (move blocking with
/// stages of unequal length: each length has its own discretisation and cost weight). Sizes as
/// the LqProblemData members of the same names.
struct LqStageModel {
  Eigen::MatrixXd A, B, Q, S, R;
};

/// The fixed part of the problem. Sizes: A nx*nx, B nx*nu, c nx, Q nx*nx, S nx*nu,
/// R nu*nu, P nx*nx, Cg ng*nx, Dg ng*nu. Q and P symmetric positive semidefinite, R symmetric
/// positive definite (the solver does not check semidefiniteness of Q and P; R is checked).
/// Time-invariant unless stage_models is given.
struct LqProblemData {
  Eigen::MatrixXd A, B;
  Eigen::VectorXd c;
  Eigen::MatrixXd Q, S, R, P;
  /// State components that carry bounds at k = 1..N (0-based, strictly increasing).
  std::vector<int> idxbx;
  /// General stage constraints lg_k <= Cg x_k + Dg u_k <= ug_k, k = 0..N-1 (ng rows, may be 0).
  Eigen::MatrixXd Cg, Dg;
  /// Stage-varying dynamics and cost (optional): if stage_model is not empty it has one entry
  /// per stage k = 0..N-1 and stage k uses stage_models[stage_model[k]] in place of
  /// (A, B, Q, S, R); c, P, the constraint rows stay shared. Empty: every stage uses (A, B, Q,
  /// S, R). A few distinct models shared by many stages keep the solver's data small.
  std::vector<LqStageModel> stage_models;
  std::vector<int> stage_model;

  [[nodiscard]] int nx() const { return static_cast<int>(A.rows()); }
  [[nodiscard]] int nu() const { return static_cast<int>(B.cols()); }
  [[nodiscard]] int nbx() const { return static_cast<int>(idxbx.size()); }
  [[nodiscard]] int ng() const { return static_cast<int>(Cg.rows()); }
  [[nodiscard]] bool time_varying() const { return !stage_model.empty(); }
  /// Stage k's dynamics and cost (the shared ones when not time-varying). Copies: set-up and
  /// offline use only.
  [[nodiscard]] LqStageModel at(int k) const;
  /// Throws std::invalid_argument with a clear message if sizes or values are inconsistent.
  void validate() const;
  /// Also checks that stage_model (if given) has `horizon` valid entries.
  void validate(int horizon) const;
};

/// The time-varying part, stage-wise arrays (each one run of values: stage_vectors.hpp). Build it
/// with make_stage_data() (correct sizes, zero linear terms, infinite bounds) and overwrite in
/// place every tick: solve() never resizes.
struct StageData {
  StageVectors q;         ///< q_k, k = 0..N-1 (size nx; q_0 is irrelevant)
  StageVectors r;         ///< r_k, k = 0..N-1 (size nu)
  Eigen::VectorXd p;      ///< terminal linear term (size nx)
  StageVectors lbu, ubu;  ///< k = 0..N-1 (size nu)
  StageVectors lbx, ubx;  ///< k = 0..N (size nbx); entry 0 is ignored (x_0 given)
  StageVectors lg, ug;    ///< k = 0..N-1 (size ng)

  /// The state's linear term at stage k = 0..N: q_k, and p at k = N, as one view. (A
  /// conditional `k < N ? q[k] : p` would be a copy of p or of q_k: writing to it is lost.)
  [[nodiscard]] Eigen::Map<Eigen::VectorXd> state_linear_term(std::size_t k) {
    return {k < q.size() ? q[k].data() : p.data(), p.size()};
  }
};

/// Sized StageData for a problem: zero linear terms, all bounds +-infinity.
StageData make_stage_data(const LqProblemData& data, int horizon);

/// Objective of a trajectory (x: N+1 entries, u: N entries), evaluated directly from the data.
double evaluate_objective(const LqProblemData& data, const StageData& stage, const StageVectors& x,
                          const StageVectors& u);

}  // namespace mpcue::solver
