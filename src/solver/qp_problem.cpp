// LqProblemData checks and the sized StageData; the objective of a trajectory from the data.

#include "mpcue/solver/qp_problem.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace mpcue::solver {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void LqProblemData::validate() const {
  const int n = nx();
  const int m = nu();
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("LqProblemData: " + what);
  };
  if (n < 1 || n > kMaxStates) fail("nx must be in 1.." + std::to_string(kMaxStates));
  if (m < 1 || m > kMaxInputs) fail("nu must be in 1.." + std::to_string(kMaxInputs));
  if (A.cols() != n) fail("A must be square");
  if (B.rows() != n) fail("B must have nx rows");
  if (c.size() != n) fail("c must have nx entries");
  if (Q.rows() != n || Q.cols() != n) fail("Q must be nx x nx");
  if (S.rows() != n || S.cols() != m) fail("S must be nx x nu");
  if (R.rows() != m || R.cols() != m) fail("R must be nu x nu");
  if (P.rows() != n || P.cols() != n) fail("P must be nx x nx");
  if (ng() > kMaxGeneralConstraints) {
    fail("at most " + std::to_string(kMaxGeneralConstraints) + " general constraint rows");
  }
  if ((Cg.rows() != 0 || Cg.cols() != 0) && Cg.cols() != n) fail("Cg must be ng x nx");
  if (Dg.rows() != ng() || (ng() > 0 && Dg.cols() != m)) fail("Dg must be ng x nu");
  for (int i = 0; i < nbx(); ++i) {
    if (idxbx[i] < 0 || idxbx[i] >= n) fail("idxbx entry out of range");
    if (i > 0 && idxbx[i] <= idxbx[i - 1]) fail("idxbx must be strictly increasing");
  }
  const bool finite = A.allFinite() && B.allFinite() && c.allFinite() && Q.allFinite() &&
                      S.allFinite() && R.allFinite() && P.allFinite() &&
                      (ng() == 0 || (Cg.allFinite() && Dg.allFinite()));
  if (!finite) fail("non-finite entries");
  auto symmetric = [](const Eigen::MatrixXd& M) {
    return (M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * (1.0 + M.cwiseAbs().maxCoeff());
  };
  if (!symmetric(Q) || !symmetric(R) || !symmetric(P)) fail("Q, R and P must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(R);
  if (llt.info() != Eigen::Success) fail("R must be positive definite");
}

StageData make_stage_data(const LqProblemData& data, int horizon) {
  if (horizon < 1) throw std::invalid_argument("make_stage_data: horizon must be >= 1");
  const int n = data.nx(), m = data.nu(), nb = data.nbx(), ng = data.ng();
  StageData s;
  s.q.assign(horizon, Eigen::VectorXd::Zero(n));
  s.r.assign(horizon, Eigen::VectorXd::Zero(m));
  s.p = Eigen::VectorXd::Zero(n);
  s.lbu.assign(horizon, Eigen::VectorXd::Constant(m, -kInf));
  s.ubu.assign(horizon, Eigen::VectorXd::Constant(m, kInf));
  s.lbx.assign(horizon + 1, Eigen::VectorXd::Constant(nb, -kInf));
  s.ubx.assign(horizon + 1, Eigen::VectorXd::Constant(nb, kInf));
  s.lg.assign(horizon, Eigen::VectorXd::Constant(ng, -kInf));
  s.ug.assign(horizon, Eigen::VectorXd::Constant(ng, kInf));
  return s;
}

double evaluate_objective(const LqProblemData& d, const StageData& s,
                          const std::vector<Eigen::VectorXd>& x,
                          const std::vector<Eigen::VectorXd>& u) {
  const int horizon = static_cast<int>(u.size());
  double J = 0.0;
  for (int k = 0; k < horizon; ++k) {
    J += 0.5 * x[k].dot(d.Q * x[k]) + x[k].dot(d.S * u[k]) + 0.5 * u[k].dot(d.R * u[k]) +
         s.q[k].dot(x[k]) + s.r[k].dot(u[k]);
  }
  J += 0.5 * x[horizon].dot(d.P * x[horizon]) + s.p.dot(x[horizon]);
  return J;
}

}  // namespace mpcue::solver
