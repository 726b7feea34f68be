#pragma once
// Random LQ optimal-control QPs of the MCA shapes, feasible by construction: a platform double
// integrator (position, velocity; input: acceleration), optionally a tilt integrator (input: tilt
// rate), and first-order lags (otolith/vestibular-filter-like states) fed by specific force or by
// the previous lag. Cost: ||Cy x + Dy u - y_ref,k||_W^2 + washout + effort. Bounds are built
// around a known feasible trajectory (x_feas, u_feas) so that every QP has a solution. And one
// of the coupled hexapod's size (make_coupled_qp), built the same way.

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "mpcue/solver/qp_dump.hpp"

namespace mpcue::solver::testing {

enum class BoundMix {
  kNone,     // all bounds +-inf
  kWide,     // finite but far away (inactive)
  kInputs,   // tight input bounds
  kStates,   // tight position (and maybe velocity) bounds: long active stretches
  kMixed,    // inputs + states, a few stages with lbu == ubu
  kGeneral,  // states + one general row (specific-force-like limit)
};

inline const char* to_string(BoundMix m) {
  switch (m) {
    case BoundMix::kNone:
      return "none";
    case BoundMix::kWide:
      return "wide";
    case BoundMix::kInputs:
      return "inputs";
    case BoundMix::kStates:
      return "states";
    case BoundMix::kMixed:
      return "mixed";
    case BoundMix::kGeneral:
      return "general";
  }
  return "?";
}

struct RandomQpShape {
  int nx = 6;
  int nu = 1;
  int N = 50;
  BoundMix mix = BoundMix::kStates;
};

/// Builds a random QP. Deterministic for a given rng state.
inline QpDump make_random_qp(std::mt19937& rng, const RandomQpShape& shape) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  const int nx = shape.nx, nu = shape.nu, N = shape.N;
  const double dt = std::array<double, 3>{0.01, 0.02, 0.05}[rng() % 3];
  const double g = 9.81;

  QpDump dump;
  LqProblemData& d = dump.data;
  d.A = Eigen::MatrixXd::Zero(nx, nx);
  d.B = Eigen::MatrixXd::Zero(nx, nu);
  d.c = Eigen::VectorXd::Zero(nx);
  // Platform double integrator, exact ZOH: p+ = p + dt v + dt^2/2 a, v+ = v + dt a.
  d.A(0, 0) = 1.0;
  d.A(0, 1) = dt;
  d.A(1, 1) = 1.0;
  d.B(0, 0) = 0.5 * dt * dt;
  d.B(1, 0) = dt;
  int next = 2;
  int tilt = -1;
  if (nu == 2 && nx >= 3) {  // tilt angle driven by a tilt rate
    tilt = next++;
    d.A(tilt, tilt) = 1.0;
    d.B(tilt, 1) = dt;
  }
  // Lags z+ = a z + (1 - a) * input; input = specific force (a - g theta) or the previous lag.
  for (int j = next; j < nx; ++j) {
    const double tau = uni(0.05, 5.0);
    const double a = std::exp(-dt / tau);
    d.A(j, j) = a;
    if (j > next && U(rng) < 0.5) {
      d.A(j, j - 1) = 1.0 - a;
    } else {
      d.B(j, 0) = 1.0 - a;
      if (tilt >= 0) d.A(j, tilt) = -(1.0 - a) * g;
    }
  }
  if (U(rng) < 0.3) d.c(1) = uni(-0.01, 0.01);  // a constant drift (e.g. bias), exercises c

  // Tracking cost ||Cy x + Dy u - y_ref||_W^2 plus washout and effort weights.
  const int ny = 2 + static_cast<int>(rng() % 3);
  Eigen::MatrixXd Cy = Eigen::MatrixXd::Zero(ny, nx), Dy = Eigen::MatrixXd::Zero(ny, nu);
  for (int i = 0; i < ny; ++i) {
    for (int j = 0; j < nx; ++j)
      if (U(rng) < 0.5) Cy(i, j) = uni(-1.0, 1.0);
    for (int j = 0; j < nu; ++j)
      if (U(rng) < 0.3) Dy(i, j) = uni(-0.5, 0.5);
  }
  Eigen::VectorXd Wy(ny);
  for (int i = 0; i < ny; ++i) Wy(i) = uni(0.1, 10.0);
  d.Q = Cy.transpose() * Wy.asDiagonal() * Cy;
  d.Q(0, 0) += uni(1e-3, 1.0);  // washout: position
  d.Q(1, 1) += uni(1e-3, 1.0);  // washout: velocity
  if (U(rng) < 0.3) d.Q.diagonal().array() += 1e-4;
  d.S = Cy.transpose() * Wy.asDiagonal() * Dy;
  d.R = Dy.transpose() * Wy.asDiagonal() * Dy;
  for (int i = 0; i < nu; ++i) d.R(i, i) += uni(1e-3, 1e-1);
  d.P = uni(1.0, 10.0) * d.Q;

  // Reference: sinusoids large enough to push against the limits.
  dump.stage = StageData{};
  const int nb_states = (shape.mix == BoundMix::kNone || shape.mix == BoundMix::kInputs)
                            ? 0
                            : 1 + static_cast<int>(rng() % 2);  // position, maybe velocity
  for (int i = 0; i < nb_states; ++i) d.idxbx.push_back(i);
  if (shape.mix == BoundMix::kGeneral) {
    d.Cg = Eigen::MatrixXd::Zero(1, nx);
    d.Dg = Eigen::MatrixXd::Zero(1, nu);
    d.Dg(0, 0) = 1.0;  // specific force a - g theta
    if (tilt >= 0) d.Cg(0, tilt) = -g;
    if (nx > next) d.Cg(0, nx - 1) = uni(-0.5, 0.5);
  } else {
    d.Cg = Eigen::MatrixXd::Zero(0, nx);
    d.Dg = Eigen::MatrixXd::Zero(0, nu);
  }
  dump.horizon = N;
  dump.stage = make_stage_data(d, N);
  StageData& s = dump.stage;
  Eigen::VectorXd amp(ny), w(ny), ph(ny);
  for (int i = 0; i < ny; ++i) {
    amp(i) = uni(0.5, 5.0);
    w(i) = uni(0.2, 3.0) * 2.0 * std::numbers::pi;
    ph(i) = uni(0.0, 2.0 * std::numbers::pi);
  }
  auto yref = [&](int k) {
    Eigen::VectorXd y(ny);
    for (int i = 0; i < ny; ++i) y(i) = amp(i) * (0.5 + std::sin(w(i) * k * dt + ph(i)));
    return y;
  };
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd y = yref(k);
    s.q[k] = -Cy.transpose() * Wy.asDiagonal() * y;
    s.r[k] = -Dy.transpose() * Wy.asDiagonal() * y;
  }
  s.p = -uni(1.0, 3.0) * (Cy.transpose() * Wy.asDiagonal() * yref(N));

  // Feasible trajectory.
  dump.x0 = Eigen::VectorXd::Zero(nx);
  dump.x0(0) = uni(-0.1, 0.1);
  dump.x0(1) = uni(-0.1, 0.1);
  std::vector<Eigen::VectorXd> xf(N + 1), uf(N);
  xf[0] = dump.x0;
  const double ua = uni(0.0, 0.5), uw = uni(0.5, 3.0);
  for (int k = 0; k < N; ++k) {
    uf[k] = Eigen::VectorXd::Zero(nu);
    for (int i = 0; i < nu; ++i) uf[k](i) = ua * std::sin(uw * k * dt + i);
    xf[k + 1] = d.A * xf[k] + d.B * uf[k] + d.c;
  }
  auto margin = [&]() { return uni(1e-3, 0.05); };
  const bool inputs = shape.mix == BoundMix::kInputs || shape.mix == BoundMix::kMixed ||
                      (shape.mix == BoundMix::kGeneral && U(rng) < 0.5);
  if (shape.mix == BoundMix::kWide) {
    for (int k = 0; k < N; ++k) {
      s.lbu[k].setConstant(-1e3);
      s.ubu[k].setConstant(1e3);
    }
    for (int k = 1; k <= N; ++k) {
      s.lbx[k].setConstant(-1e4);
      s.ubx[k].setConstant(1e4);
    }
  }
  if (inputs) {
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(nu, kInf), hi = -lo;
    for (int k = 0; k < N; ++k) lo = lo.cwiseMin(uf[k]), hi = hi.cwiseMax(uf[k]);
    for (int i = 0; i < nu; ++i) {
      const double l = lo(i) - margin(), h = hi(i) + margin() + uni(0.0, 2.0);
      for (int k = 0; k < N; ++k) {
        s.lbu[k](i) = l;
        s.ubu[k](i) = h;
      }
    }
    if (shape.mix == BoundMix::kMixed) {
      for (int e = 0; e < 3; ++e) {  // equal bounds at a few stages: u fixed to u_feas
        const int k = static_cast<int>(rng() % N);
        s.lbu[k] = uf[k];
        s.ubu[k] = uf[k];
      }
    }
  }
  if (nb_states > 0) {
    // A bound box containing the feasible trajectory with a small margin, over a random
    // stretch of the horizon (sometimes all of it); elsewhere infinite.
    const int k_begin = U(rng) < 0.5 ? 1 : 1 + static_cast<int>(rng() % N);
    for (int i = 0; i < nb_states; ++i) {
      double lo = kInf, hi = -kInf;
      for (int k = 1; k <= N; ++k) lo = std::min(lo, xf[k](i)), hi = std::max(hi, xf[k](i));
      const double l = lo - margin(), h = hi + margin();
      for (int k = k_begin; k <= N; ++k) {
        s.lbx[k](i) = l;
        s.ubx[k](i) = U(rng) < 0.02 ? kInf : h;  // occasional gaps
      }
    }
  }
  if (d.ng() > 0) {
    for (int k = 0; k < N; ++k) {
      const double v = (d.Cg * xf[k] + d.Dg * uf[k])(0);
      s.lg[k](0) = v - margin() - uni(0.0, 0.5);
      s.ug[k](0) = v + margin() + uni(0.0, 0.5);
    }
  }
  dump.name = std::string("nx") + std::to_string(nx) + "_nu" + std::to_string(nu) + "_N" +
              std::to_string(N) + "_" + to_string(shape.mix);
  return dump;
}

/// A random QP of the coupled hexapod's size, the solver's capacities (24 states, 6 inputs, 12
/// general rows per stage), feasible by construction. Six platform axes (surge, sway, heave,
/// roll, pitch, yaw), each a double integrator (pose q, rate v; input: acceleration a) and two
/// perception-like lags: one of the axes' specific force (the inputs mixed by a random coupling,
/// minus g times the tilt for surge and sway), one of the rate (perceived: rate minus lag, a
/// canal-like high pass). x = [q(6), v(6), lag of force(6), lag of rate(6)]. General rows: the
/// six leg lengths at the end of the stage, J (q + dt v + dt^2/2 a), and the six leg rates
/// J (v + dt a), J a random well-conditioned leg Jacobian. Bounds around a known feasible
/// trajectory on every input, the six poses and every general row; the tracking reference
/// pushes against them, so that all three kinds bind.
inline QpDump make_coupled_qp(std::mt19937& rng, int N) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kAxes = 6, nx = 4 * kAxes, nu = kAxes, ng = 2 * kAxes, ny = 2 * kAxes;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  auto random = [&](int rows, int cols, double scale) {
    Eigen::MatrixXd M(rows, cols);
    for (Eigen::Index i = 0; i < M.size(); ++i) M(i) = uni(-scale, scale);
    return M;
  };
  const double dt = 0.05, g = 9.81;
  const int q = 0, v = kAxes, f = 2 * kAxes, w = 3 * kAxes;  // block offsets in x

  QpDump dump;
  LqProblemData& d = dump.data;
  d.A = Eigen::MatrixXd::Zero(nx, nx);
  d.B = Eigen::MatrixXd::Zero(nx, nu);
  d.c = Eigen::VectorXd::Zero(nx);
  const Eigen::MatrixXd mix = Eigen::MatrixXd::Identity(kAxes, kAxes) + random(kAxes, kAxes, 0.2);
  for (int j = 0; j < kAxes; ++j) {
    d.A(q + j, q + j) = d.A(v + j, v + j) = 1.0;
    d.A(q + j, v + j) = dt;
    d.B(q + j, j) = 0.5 * dt * dt;
    d.B(v + j, j) = dt;
    const double af = std::exp(-dt / uni(0.05, 1.0)), aw = std::exp(-dt / uni(1.0, 10.0));
    d.A(f + j, f + j) = af;
    d.B.block(f + j, 0, 1, nu) = (1.0 - af) * mix.row(j);
    d.A(w + j, w + j) = aw;
    d.A(w + j, v + j) = 1.0 - aw;
  }
  d.A(f + 0, q + 4) = -(1.0 - d.A(f + 0, f + 0)) * g;  // surge: minus g pitch
  d.A(f + 1, q + 3) = (1.0 - d.A(f + 1, f + 1)) * g;   // sway: plus g roll

  // Tracked: the perceived force (the lags) and rate (v - lag of v), every axis.
  Eigen::MatrixXd Cy = Eigen::MatrixXd::Zero(ny, nx), Dy = Eigen::MatrixXd::Zero(ny, nu);
  for (int j = 0; j < kAxes; ++j) {
    Cy(j, f + j) = 1.0;
    Cy(kAxes + j, v + j) = 1.0;
    Cy(kAxes + j, w + j) = -1.0;
    Dy(j, j) = uni(0.0, 0.2);  // the force's direct share
  }
  Eigen::VectorXd Wy(ny);
  for (int i = 0; i < ny; ++i) Wy(i) = uni(0.5, 10.0);
  d.Q = Cy.transpose() * Wy.asDiagonal() * Cy;
  for (int j = 0; j < kAxes; ++j) {
    d.Q(q + j, q + j) += uni(0.1, 2.0);   // washout: pose
    d.Q(v + j, v + j) += uni(0.01, 0.5);  // washout: rate
  }
  d.S = Cy.transpose() * Wy.asDiagonal() * Dy;
  d.R = Dy.transpose() * Wy.asDiagonal() * Dy;
  for (int i = 0; i < nu; ++i) d.R(i, i) += uni(1e-3, 1e-1);
  d.P = uni(1.0, 10.0) * d.Q;

  const Eigen::MatrixXd J = Eigen::MatrixXd::Identity(kAxes, kAxes) + random(kAxes, kAxes, 0.3);
  d.Cg = Eigen::MatrixXd::Zero(ng, nx);
  d.Dg = Eigen::MatrixXd::Zero(ng, nu);
  d.Cg.block(0, q, kAxes, kAxes) = J;
  d.Cg.block(0, v, kAxes, kAxes) = dt * J;
  d.Dg.topRows(kAxes) = 0.5 * dt * dt * J;
  d.Cg.block(kAxes, v, kAxes, kAxes) = J;
  d.Dg.bottomRows(kAxes) = dt * J;
  for (int j = 0; j < kAxes; ++j) d.idxbx.push_back(q + j);

  dump.horizon = N;
  dump.stage = make_stage_data(d, N);
  StageData& s = dump.stage;
  Eigen::VectorXd amp(ny), om(ny), ph(ny);
  for (int i = 0; i < ny; ++i) {
    amp(i) = uni(1.0, 4.0);
    om(i) = uni(0.5, 2.0) * 2.0 * std::numbers::pi;
    ph(i) = uni(0.0, 2.0 * std::numbers::pi);
  }
  auto yref = [&](int k) {
    Eigen::VectorXd y(ny);
    for (int i = 0; i < ny; ++i) y(i) = amp(i) * std::sin(om(i) * k * dt + ph(i));
    return y;
  };
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd y = yref(k);
    s.q[k] = -Cy.transpose() * Wy.asDiagonal() * y;
    s.r[k] = -Dy.transpose() * Wy.asDiagonal() * y;
  }
  s.p = -(Cy.transpose() * Wy.asDiagonal() * yref(N));

  // Feasible trajectory and the bounds around it.
  dump.x0 = Eigen::VectorXd::Zero(nx);
  for (int j = 0; j < kAxes; ++j)
    dump.x0(q + j) = uni(-0.05, 0.05), dump.x0(v + j) = uni(-0.1, 0.1);
  std::vector<Eigen::VectorXd> xf(N + 1), uf(N);
  xf[0] = dump.x0;
  for (int k = 0; k < N; ++k) {
    uf[k] = Eigen::VectorXd::Zero(nu);
    for (int i = 0; i < nu; ++i) uf[k](i) = 0.3 * std::sin(2.0 * k * dt + i);
    xf[k + 1] = d.A * xf[k] + d.B * uf[k] + d.c;
  }
  auto margin = [&]() { return uni(1e-3, 0.05); };
  for (int i = 0; i < nu; ++i) {
    double lo = kInf, hi = -kInf;
    for (int k = 0; k < N; ++k) lo = std::min(lo, uf[k](i)), hi = std::max(hi, uf[k](i));
    const double l = lo - margin() - uni(0.0, 1.0), h = hi + margin() + uni(0.0, 1.0);
    for (int k = 0; k < N; ++k) s.lbu[k](i) = l, s.ubu[k](i) = h;
  }
  for (int i = 0; i < kAxes; ++i) {
    double lo = kInf, hi = -kInf;
    for (int k = 1; k <= N; ++k) lo = std::min(lo, xf[k](q + i)), hi = std::max(hi, xf[k](q + i));
    const double l = lo - margin(), h = hi + margin();
    for (int k = 1; k <= N; ++k) s.lbx[k](i) = l, s.ubx[k](i) = h;
  }
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd row = d.Cg * xf[k] + d.Dg * uf[k];
    for (int i = 0; i < ng; ++i) {
      s.lg[k](i) = row(i) - margin() - uni(0.0, 0.1);
      s.ug[k](i) = row(i) + margin() + uni(0.0, 0.1);
    }
  }
  dump.name = "coupled_nx24_nu6_ng12_N" + std::to_string(N);
  return dump;
}

}  // namespace mpcue::solver::testing
