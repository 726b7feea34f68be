#pragma once
// The primal-dual solution of the QP of qp_problem.hpp, stage-wise (docs/solver.md).

#include <Eigen/Dense>
#include <vector>

#include "mpcue/solver/qp_problem.hpp"

namespace mpcue::solver {

/// Primal-dual solution, stage-wise arrays (stage_vectors.hpp). Multipliers are >= 0 (lam_lb* for
/// lower, lam_ub* for upper bounds). pi[k] (k = 1..N) multiplies the dynamics x_k = A x_{k-1} + B
/// u_{k-1} + c in the Lagrangian L = J + sum pi_{k+1}' (A x_k + B u_k + c - x_{k+1}) - sum lam'
/// (constraint - bound) ...; pi[0] is unused (zero).
struct Solution {
  StageVectors x;                 ///< k = 0..N
  StageVectors u;                 ///< k = 0..N-1
  StageVectors pi;                ///< k = 0..N
  StageVectors lam_lbu, lam_ubu;  ///< k = 0..N-1
  StageVectors lam_lbx, lam_ubx;  ///< k = 0..N (entry 0 zero)
  StageVectors lam_lg, lam_ug;    ///< k = 0..N-1
  double objective = 0.0;
};

Solution make_solution(const LqProblemData& data, int horizon);

}  // namespace mpcue::solver
