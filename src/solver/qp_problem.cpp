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
  // The value given with the capacity: a problem too large for the solver says which size.
  if (n < 1 || n > kMaxStates)
    fail("nx = " + std::to_string(n) + ", must be in 1.." + std::to_string(kMaxStates));
  if (m < 1 || m > kMaxInputs)
    fail("nu = " + std::to_string(m) + ", must be in 1.." + std::to_string(kMaxInputs));
  if (A.cols() != n) fail("A must be square");
  if (B.rows() != n) fail("B must have nx rows");
  if (c.size() != n) fail("c must have nx entries");
  if (Q.rows() != n || Q.cols() != n) fail("Q must be nx x nx");
  if (S.rows() != n || S.cols() != m) fail("S must be nx x nu");
  if (R.rows() != m || R.cols() != m) fail("R must be nu x nu");
  if (P.rows() != n || P.cols() != n) fail("P must be nx x nx");
  if (ng() > kMaxGeneralConstraints) {
    fail("ng = " + std::to_string(ng()) + " general constraint rows, at most " +
         std::to_string(kMaxGeneralConstraints));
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
  for (std::size_t i = 0; i < stage_models.size(); ++i) {
    const LqStageModel& s = stage_models[i];
    const std::string which = "stage_models[" + std::to_string(i) + "]: ";
    if (s.A.rows() != n || s.A.cols() != n || s.B.rows() != n || s.B.cols() != m ||
        s.Q.rows() != n || s.Q.cols() != n || s.S.rows() != n || s.S.cols() != m ||
        s.R.rows() != m || s.R.cols() != m)
      fail(which + "sizes differ from A, B, Q, S, R");
    if (!(s.A.allFinite() && s.B.allFinite() && s.Q.allFinite() && s.S.allFinite() &&
          s.R.allFinite()))
      fail(which + "non-finite entries");
    if (!symmetric(s.Q) || !symmetric(s.R)) fail(which + "Q and R must be symmetric");
    Eigen::LLT<Eigen::MatrixXd> llt_k(s.R);
    if (llt_k.info() != Eigen::Success) fail(which + "R must be positive definite");
  }
  for (int i : stage_model)
    if (i < 0 || i >= static_cast<int>(stage_models.size())) fail("stage_model entry out of range");
}

void LqProblemData::validate(int horizon) const {
  validate();
  if (!stage_model.empty() && static_cast<int>(stage_model.size()) != horizon)
    throw std::invalid_argument("LqProblemData: stage_model must have one entry per stage (" +
                                std::to_string(horizon) + ")");
}

LqStageModel LqProblemData::at(int k) const {
  if (stage_model.empty()) return {A, B, Q, S, R};
  return stage_models[static_cast<std::size_t>(stage_model[static_cast<std::size_t>(k)])];
}

StageData make_stage_data(const LqProblemData& data, int horizon) {
  if (horizon < 1) throw std::invalid_argument("make_stage_data: horizon must be >= 1");
  const int n = data.nx(), m = data.nu(), nb = data.nbx(), ng = data.ng();
  StageData s;
  s.q = StageVectors(horizon, n);
  s.r = StageVectors(horizon, m);
  s.p = Eigen::VectorXd::Zero(n);
  s.lbu = StageVectors(horizon, m, -kInf);
  s.ubu = StageVectors(horizon, m, kInf);
  s.lbx = StageVectors(horizon + 1, nb, -kInf);
  s.ubx = StageVectors(horizon + 1, nb, kInf);
  s.lg = StageVectors(horizon, ng, -kInf);
  s.ug = StageVectors(horizon, ng, kInf);
  return s;
}

double evaluate_objective(const LqProblemData& d, const StageData& s, const StageVectors& x,
                          const StageVectors& u) {
  const int horizon = static_cast<int>(u.size());
  double J = 0.0;
  for (int k = 0; k < horizon; ++k) {
    const bool own = d.time_varying();
    const LqStageModel* m =
        own ? &d.stage_models[static_cast<std::size_t>(d.stage_model[static_cast<std::size_t>(k)])]
            : nullptr;
    const Eigen::MatrixXd& Q = own ? m->Q : d.Q;
    const Eigen::MatrixXd& S = own ? m->S : d.S;
    const Eigen::MatrixXd& R = own ? m->R : d.R;
    J += 0.5 * x[k].dot(Q * x[k]) + x[k].dot(S * u[k]) + 0.5 * u[k].dot(R * u[k]) +
         s.q[k].dot(x[k]) + s.r[k].dot(u[k]);
  }
  J += 0.5 * x[horizon].dot(d.P * x[horizon]) + s.p.dot(x[horizon]);
  return J;
}

}  // namespace mpcue::solver
