// The sized Solution of a problem.

#include "mpcue/solver/qp_solution.hpp"

#include <stdexcept>

namespace mpcue::solver {

Solution make_solution(const LqProblemData& data, int horizon) {
  if (horizon < 1) throw std::invalid_argument("make_solution: horizon must be >= 1");
  const int n = data.nx(), m = data.nu(), nb = data.nbx(), ng = data.ng();
  Solution s;
  s.x.assign(horizon + 1, Eigen::VectorXd::Zero(n));
  s.u.assign(horizon, Eigen::VectorXd::Zero(m));
  s.pi.assign(horizon + 1, Eigen::VectorXd::Zero(n));
  s.lam_lbu.assign(horizon, Eigen::VectorXd::Zero(m));
  s.lam_ubu.assign(horizon, Eigen::VectorXd::Zero(m));
  s.lam_lbx.assign(horizon + 1, Eigen::VectorXd::Zero(nb));
  s.lam_ubx.assign(horizon + 1, Eigen::VectorXd::Zero(nb));
  s.lam_lg.assign(horizon, Eigen::VectorXd::Zero(ng));
  s.lam_ug.assign(horizon, Eigen::VectorXd::Zero(ng));
  return s;
}

}  // namespace mpcue::solver
