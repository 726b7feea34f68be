#pragma once
// Independent checks for LQ-OCP solutions, written with plain dynamic Eigen (no solver code):
// KKT conditions of a primal-dual solution, and the unconstrained optimum by one dense KKT solve.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "mpcue/solver/qp_dump.hpp"

namespace mpcue::solver::testing {

/// Largest |a_k - b_k| over a trajectory, relative to max(1, largest |b_k|) (b: the reference).
/// (StageVectors or std::vectors of Eigen vectors, in any mix.)
template <typename A, typename B>
double rel_diff(const A& a, const B& b) {
  double diff = 0.0, scale = 1.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    diff = std::max(diff, (a[k] - b[k]).cwiseAbs().maxCoeff());
    scale = std::max(scale, b[k].cwiseAbs().maxCoeff());
  }
  return diff / scale;
}

struct KktReport {
  double stationarity = 0.0;  // inf-norm of the Lagrangian gradient
  double dynamics = 0.0;      // inf-norm of x_{k+1} - A x_k - B u_k - c, and x_0 - x0
  double bound_violation = 0.0;
  double complementarity = 0.0;  // max lam * (distance to its bound)
  double min_multiplier = 0.0;   // most negative multiplier (dual sign), 0 if all >= 0
  double gradient_scale = 1.0;   // max(1, inf-norm of the terms summed in the gradient)
};

inline KktReport check_kkt(const QpDump& qp, const Solution& s) {
  const LqProblemData& d = qp.data;
  const StageData& st = qp.stage;
  const int N = qp.horizon, nbx = d.nbx(), ng = d.ng();
  KktReport r;
  auto upd = [](double& acc, double v) { acc = std::max(acc, v); };
  auto comp = [&](double lam, double dist) {
    if (!std::isfinite(dist)) {
      upd(r.complementarity, std::abs(lam));  // a multiplier on an absent bound must be 0
    } else {
      upd(r.complementarity, std::abs(lam * dist));
    }
    r.min_multiplier = std::min(r.min_multiplier, lam);
  };
  upd(r.dynamics, (s.x[0] - qp.x0).cwiseAbs().maxCoeff());
  for (int k = 0; k < N; ++k) {
    upd(r.dynamics, (s.x[k + 1] - d.A * s.x[k] - d.B * s.u[k] - d.c).cwiseAbs().maxCoeff());
  }
  for (int k = 0; k <= N; ++k) {
    Eigen::VectorXd glam = Eigen::VectorXd::Zero(ng);
    if (k < N && ng > 0) glam = s.lam_lg[k] - s.lam_ug[k];
    if (k < N) {
      Eigen::VectorXd gu = d.R * s.u[k] + d.S.transpose() * s.x[k] + st.r[k] +
                           d.B.transpose() * s.pi[k + 1] - (s.lam_lbu[k] - s.lam_ubu[k]);
      if (ng > 0) gu -= d.Dg.transpose() * glam;
      upd(r.stationarity, gu.cwiseAbs().maxCoeff());
      upd(r.gradient_scale, (d.R * s.u[k]).cwiseAbs().maxCoeff());
      upd(r.gradient_scale, st.r[k].cwiseAbs().maxCoeff());
      for (int i = 0; i < d.nu(); ++i) {
        upd(r.bound_violation, st.lbu[k](i) - s.u[k](i));
        upd(r.bound_violation, s.u[k](i) - st.ubu[k](i));
        comp(s.lam_lbu[k](i), s.u[k](i) - st.lbu[k](i));
        comp(s.lam_ubu[k](i), st.ubu[k](i) - s.u[k](i));
      }
      if (ng > 0) {
        const Eigen::VectorXd v = d.Cg * s.x[k] + d.Dg * s.u[k];
        for (int i = 0; i < ng; ++i) {
          upd(r.bound_violation, st.lg[k](i) - v(i));
          upd(r.bound_violation, v(i) - st.ug[k](i));
          comp(s.lam_lg[k](i), v(i) - st.lg[k](i));
          comp(s.lam_ug[k](i), st.ug[k](i) - v(i));
        }
      }
    }
    if (k == 0) continue;
    Eigen::VectorXd gx;
    if (k < N) {
      gx = d.Q * s.x[k] + d.S * s.u[k] + st.q[k] + d.A.transpose() * s.pi[k + 1] - s.pi[k];
      if (ng > 0) gx -= d.Cg.transpose() * glam;
      upd(r.gradient_scale, st.q[k].cwiseAbs().maxCoeff());
    } else {
      gx = d.P * s.x[k] + st.p - s.pi[k];
      upd(r.gradient_scale, st.p.cwiseAbs().maxCoeff());
    }
    upd(r.gradient_scale, s.pi[k].cwiseAbs().maxCoeff());
    for (int i = 0; i < nbx; ++i) {
      const int j = d.idxbx[i];
      gx(j) -= s.lam_lbx[k](i) - s.lam_ubx[k](i);
      upd(r.bound_violation, st.lbx[k](i) - s.x[k](j));
      upd(r.bound_violation, s.x[k](j) - st.ubx[k](i));
      comp(s.lam_lbx[k](i), s.x[k](j) - st.lbx[k](i));
      comp(s.lam_ubx[k](i), st.ubx[k](i) - s.x[k](j));
    }
    upd(r.stationarity, gx.cwiseAbs().maxCoeff());
  }
  return r;
}

/// Unconstrained optimum (bounds ignored) by one dense KKT solve over
/// w = [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N] with the dynamics as equality constraints.
inline void dense_unconstrained(const QpDump& qp, StageVectors& x, StageVectors& u) {
  const LqProblemData& d = qp.data;
  const StageData& st = qp.stage;
  const int N = qp.horizon, nx = d.nx(), nu = d.nu();
  const int nw = N * (nx + nu), ne = N * nx;
  auto ui = [&](int k) { return k * (nx + nu); };             // u_k
  auto xi = [&](int k) { return (k - 1) * (nx + nu) + nu; };  // x_k, k >= 1
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nw, nw), E = Eigen::MatrixXd::Zero(ne, nw);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nw), e = Eigen::VectorXd::Zero(ne);
  for (int k = 0; k < N; ++k) {
    H.block(ui(k), ui(k), nu, nu) += d.R;
    f.segment(ui(k), nu) += st.r[k];
    if (k == 0) {
      f.segment(ui(0), nu) += d.S.transpose() * qp.x0;
    } else {
      H.block(xi(k), xi(k), nx, nx) += d.Q;
      H.block(xi(k), ui(k), nx, nu) += d.S;
      H.block(ui(k), xi(k), nu, nx) += d.S.transpose();
      f.segment(xi(k), nx) += st.q[k];
    }
    // x_{k+1} - A x_k - B u_k = c
    E.block(k * nx, xi(k + 1), nx, nx) = Eigen::MatrixXd::Identity(nx, nx);
    E.block(k * nx, ui(k), nx, nu) = -d.B;
    if (k == 0) {
      e.segment(0, nx) = d.c + d.A * qp.x0;
    } else {
      E.block(k * nx, xi(k), nx, nx) = -d.A;
      e.segment(k * nx, nx) = d.c;
    }
  }
  H.block(xi(N), xi(N), nx, nx) += d.P;
  f.segment(xi(N), nx) += st.p;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nw + ne, nw + ne);
  K.topLeftCorner(nw, nw) = H;
  K.topRightCorner(nw, ne) = E.transpose();
  K.bottomLeftCorner(ne, nw) = E;
  Eigen::VectorXd rhs(nw + ne);
  rhs << -f, e;
  const Eigen::VectorXd sol = K.partialPivLu().solve(rhs);
  x = StageVectors(N + 1, nx);
  u = StageVectors(N, nu);
  x[0] = qp.x0;
  for (int k = 0; k < N; ++k) {
    u[k] = sol.segment(ui(k), nu);
    x[k + 1] = sol.segment(xi(k + 1), nx);
  }
}

}  // namespace mpcue::solver::testing
