// The sized Solution of a problem.

#include "mpcue/solver/qp_solution.hpp"

#include <stdexcept>

namespace mpcue::solver {

Solution make_solution(const LqProblemData& data, int horizon) {
  if (horizon < 1) throw std::invalid_argument("make_solution: horizon must be >= 1");
  const int n = data.nx(), m = data.nu(), nb = data.nbx(), ng = data.ng();
  Solution s;
  s.x = StageVectors(horizon + 1, n);
  s.u = StageVectors(horizon, m);
  s.pi = StageVectors(horizon + 1, n);
  s.lam_lbu = StageVectors(horizon, m);
  s.lam_ubu = StageVectors(horizon, m);
  s.lam_lbx = StageVectors(horizon + 1, nb);
  s.lam_ubx = StageVectors(horizon + 1, nb);
  s.lam_lg = StageVectors(horizon, ng);
  s.lam_ug = StageVectors(horizon, ng);
  return s;
}

}  // namespace mpcue::solver
