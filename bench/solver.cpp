// Benchmark of the Riccati interior-point QP solver on the four MCA subsystems, receding horizon
// with the reference changing every tick and the position limits active for long stretches.
// Results and commands: docs/solver.md.
//
// Subsystems (dt = 10 ms), the shapes the MPC layer uses:
//   longitudinal/pitch, lateral/roll (nx = 8, nu = 2):
//     x = [p, v, theta, omega, o1, o2, c1, c2], u = [a (linear acc.), alpha (angular acc.)];
//     p, v: platform double integrator; theta, omega: tilt double integrator;
//     o1, o2: lags (0.05 s, 0.5 s) of the specific force f = a - g theta (perceived: o2);
//     c1, c2: lags (0.1 s, 5 s) of omega (perceived rate: omega - c2, a canal-like high pass).
//     Bounds on p, v, theta, omega (idxbx = {0, 1, 2, 3}) and on both inputs.
//   vertical (nx = 4, nu = 1): x = [p, v, o1, o2], u = [a]; bounds on p, v, a.
//   yaw (nx = 4, nu = 1): x = [psi, r, c1, c2], u = [yaw acc.]; bounds on psi, r, input.
// Cost: perceived signals track the vehicle's, washout on the platform states, effort.
//
// BM_RiccatiQpAxis/shape/N/warm/method: one subsystem; BM_RiccatiQpTick/N/method: all four per
// tick (the product's control tick, warm); BM_CoupledQp/N/warm/method: the coupled hexapod QP's
// size. method: 1 dual active set, 2 interior point (solver::Method).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "../tests/solver/random_qp.hpp"
#include "mpcue/solver/qp_solver.hpp"

namespace {

using namespace mpcue::solver;

constexpr double kDt = 0.01;
constexpr double kG = 9.81;
constexpr int kTicks = 1000;  // 10 s of reference, then the run starts over

enum Shape { kLongitudinal = 0, kLateral = 1, kVertical = 2, kYaw = 3 };
const char* shape_name(int s) {
  static const char* names[] = {"longitudinal", "lateral", "vertical", "yaw"};
  return names[s];
}

struct Axis {
  LqProblemData data;
  Eigen::MatrixXd Cy, Dy;  // tracked outputs y = Cy x + Dy u; y(0) tracks the reference
  Eigen::VectorXd Wy;
  Eigen::VectorXd lbu, ubu, lbx, ubx;
  double terminal = 10.0;
};

double lag(double tau) { return std::exp(-kDt / tau); }

// The ZOH double integrator of one platform axis: states (position `i`, velocity `i + 1`),
// input `j` (acceleration).
void add_double_integrator(Eigen::MatrixXd& A, Eigen::MatrixXd& B, int i, int j) {
  A(i, i) = A(i + 1, i + 1) = 1.0;
  A(i, i + 1) = kDt;
  B(i, j) = 0.5 * kDt * kDt;
  B(i + 1, j) = kDt;
}

// Tilt axis (nx = 8, nu = 2). `limit` scales the position/tilt workspace.
Axis make_tilt_axis(double pos_limit, double tilt_limit) {
  Axis ax;
  const int nx = 8, nu = 2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nx, nx), B = Eigen::MatrixXd::Zero(nx, nu);
  add_double_integrator(A, B, 0, 0);  // p, v <- a
  add_double_integrator(A, B, 2, 1);  // theta, omega <- alpha
  const double a1 = lag(0.05), a2 = lag(0.5), b1 = lag(0.1), b2 = lag(5.0);
  A(4, 4) = a1;  // o1 <- f = a - g theta
  B(4, 0) = 1.0 - a1;
  A(4, 2) = -(1.0 - a1) * kG;
  A(5, 5) = a2;  // o2 <- o1
  A(5, 4) = 1.0 - a2;
  A(6, 6) = b1;  // c1 <- omega
  A(6, 3) = 1.0 - b1;
  A(7, 7) = b2;  // c2 <- c1
  A(7, 6) = 1.0 - b2;
  // Outputs: perceived f (o2), perceived rate (omega - c2), p, v, theta, omega.
  ax.Cy = Eigen::MatrixXd::Zero(6, nx);
  ax.Dy = Eigen::MatrixXd::Zero(6, nu);
  ax.Cy(0, 5) = 1.0;
  ax.Cy(1, 3) = 1.0;
  ax.Cy(1, 7) = -1.0;
  ax.Cy(2, 0) = 1.0;
  ax.Cy(3, 1) = 1.0;
  ax.Cy(4, 2) = 0.5;
  ax.Cy(5, 3) = 0.5;
  ax.Wy.resize(6);
  ax.Wy << 10.0, 5.0, 1.0, 0.5, 0.5, 0.5;
  ax.data.A = A;
  ax.data.B = B;
  ax.data.R = Eigen::MatrixXd::Zero(nu, nu);
  ax.data.R(0, 0) = 1e-3;
  ax.data.R(1, 1) = 1e-2;
  ax.data.idxbx = {0, 1, 2, 3};
  ax.lbu = Eigen::Vector2d(-4.0, -1.0);
  ax.ubu = -ax.lbu;
  ax.ubx = Eigen::Vector4d(pos_limit, 0.8, tilt_limit, 0.05);  // 0.05 rad/s ~ tilt threshold
  ax.lbx = -ax.ubx;
  return ax;
}

// Vertical (nx = 4, nu = 1): x = [p, v, o1, o2], perceived f = o2 (lags of a).
Axis make_vertical_axis() {
  Axis ax;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 1);
  add_double_integrator(A, B, 0, 0);
  const double a1 = lag(0.05), a2 = lag(0.5);
  A(2, 2) = a1;
  B(2, 0) = 1.0 - a1;
  A(3, 3) = a2;
  A(3, 2) = 1.0 - a2;
  ax.Cy = Eigen::MatrixXd::Zero(3, 4);
  ax.Dy = Eigen::MatrixXd::Zero(3, 1);
  ax.Cy(0, 3) = 1.0;
  ax.Cy(1, 0) = 1.0;
  ax.Cy(2, 1) = 0.5;
  ax.Wy = Eigen::Vector3d(10.0, 2.0, 0.5);
  ax.data.A = A;
  ax.data.B = B;
  ax.data.R = Eigen::MatrixXd::Constant(1, 1, 1e-3);
  ax.data.idxbx = {0, 1};
  ax.lbu = Eigen::VectorXd::Constant(1, -5.0);
  ax.ubu = -ax.lbu;
  ax.ubx = Eigen::Vector2d(0.2, 0.5);
  ax.lbx = -ax.ubx;
  return ax;
}

// Yaw (nx = 4, nu = 1): x = [psi, r, c1, c2], perceived rate r - c2.
Axis make_yaw_axis() {
  Axis ax;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 1);
  add_double_integrator(A, B, 0, 0);
  const double b1 = lag(0.1), b2 = lag(5.0);
  A(2, 2) = b1;
  A(2, 1) = 1.0 - b1;
  A(3, 3) = b2;
  A(3, 2) = 1.0 - b2;
  ax.Cy = Eigen::MatrixXd::Zero(3, 4);
  ax.Dy = Eigen::MatrixXd::Zero(3, 1);
  ax.Cy(0, 1) = 1.0;
  ax.Cy(0, 3) = -1.0;
  ax.Cy(1, 0) = 1.0;
  ax.Cy(2, 1) = 0.5;
  ax.Wy = Eigen::Vector3d(10.0, 1.0, 0.5);
  ax.data.A = A;
  ax.data.B = B;
  ax.data.R = Eigen::MatrixXd::Constant(1, 1, 1e-2);
  ax.data.idxbx = {0, 1};
  ax.lbu = Eigen::VectorXd::Constant(1, -2.0);
  ax.ubu = -ax.lbu;
  ax.ubx = Eigen::Vector2d(0.5, 0.6);
  ax.lbx = -ax.ubx;
  return ax;
}

Axis make_axis(int shape) {
  Axis ax = shape == kLongitudinal ? make_tilt_axis(0.25, 0.2)
            : shape == kLateral    ? make_tilt_axis(0.3, 0.15)
            : shape == kVertical   ? make_vertical_axis()
                                   : make_yaw_axis();
  const int nx = static_cast<int>(ax.data.A.rows()), nu = static_cast<int>(ax.data.B.cols());
  ax.data.c = Eigen::VectorXd::Zero(nx);
  ax.data.Q = ax.Cy.transpose() * ax.Wy.asDiagonal() * ax.Cy;
  ax.data.S = ax.Cy.transpose() * ax.Wy.asDiagonal() * ax.Dy;
  ax.data.R += ax.Dy.transpose() * ax.Wy.asDiagonal() * ax.Dy;
  ax.data.P = ax.terminal * ax.data.Q;
  ax.data.Cg = Eigen::MatrixXd::Zero(0, nx);
  ax.data.Dg = Eigen::MatrixXd::Zero(0, nu);
  return ax;
}

// Vehicle signal the subsystem's perceived output tracks (specific force or yaw rate).
double reference(int shape, int tick) {
  const double t = (tick % kTicks) * kDt;
  switch (shape) {
    case kLongitudinal:  // accelerate, cruise, brake hard and hold, slalom
      if (t < 1.0) return 0.0;
      if (t < 4.0) return 2.5;
      if (t < 5.0) return 0.0;
      if (t < 7.0) return -4.0;
      return 1.5 * std::sin(2.0 * std::numbers::pi * 0.8 * (t - 7.0));
    case kLateral:  // long constant-radius corner, then a slalom
      if (t < 0.5) return 0.0;
      if (t < 4.5) return 3.0;
      return 4.0 * std::sin(2.0 * std::numbers::pi * 0.5 * (t - 4.5));
    case kVertical:  // kerbs and road roughness
      return (std::fmod(t, 2.0) < 0.3 ? 2.0 : 0.0) +
             0.8 * std::sin(2.0 * std::numbers::pi * 1.7 * t);
    default:  // yaw rate of a corner sequence
      if (t < 1.0) return 0.0;
      if (t < 5.0) return 0.4;
      return 0.5 * std::sin(2.0 * std::numbers::pi * 0.5 * (t - 5.0));
  }
}

struct Run {
  int shape;
  Axis axis;
  int N;
  StageData stage;
  Solution sol;
  QpSolver solver;
  Eigen::VectorXd x0;
  int tick = 0;

  Run(int shp, int horizon, bool warm, Method method = Method::kInteriorPoint)
      : shape(shp),
        axis(make_axis(shp)),
        N(horizon),
        stage(make_stage_data(axis.data, horizon)),
        sol(make_solution(axis.data, horizon)),
        solver(axis.data, horizon, settings(warm, method)),
        x0(Eigen::VectorXd::Zero(axis.data.nx())) {
    for (int k = 0; k < N; ++k) {
      stage.lbu[k] = axis.lbu;
      stage.ubu[k] = axis.ubu;
    }
    for (int k = 1; k <= N; ++k) {
      stage.lbx[k] = axis.lbx;
      stage.ubx[k] = axis.ubx;
    }
  }
  static Settings settings(bool warm, Method method) {
    Settings s;
    s.method = method;
    s.warm_start = warm;
    s.tol_primal = 1e-6;
    s.tol_dual = 1e-6;
    s.tol_comp = 1e-6;
    s.max_iterations = 40;
    // Experiments: MPCUE_SOLVER_SETTINGS="max_correctors start_margin" overrides those two.
    if (const char* e = std::getenv("MPCUE_SOLVER_SETTINGS")) {
      std::sscanf(e, "%d %lf", &s.max_correctors, &s.start_margin);
    }
    return s;
  }
  // Linear terms from the reference over the horizon ("oracle" prediction: the true future).
  void fill() {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(axis.Wy.size());
    for (int k = 0; k <= N; ++k) {
      y(0) = reference(shape, tick + k);
      const Eigen::VectorXd wy = axis.Wy.cwiseProduct(y);
      if (k < N) {
        stage.q[k].noalias() = -axis.Cy.transpose() * wy;
        stage.r[k].noalias() = -axis.Dy.transpose() * wy;
      } else {
        stage.p.noalias() = -axis.terminal * (axis.Cy.transpose() * wy);
      }
    }
  }
  Status step() {
    fill();
    solver.shift_warm_start();
    const Status st = solver.solve(x0, stage, sol);
    x0 = sol.x[1];  // the plant is the model
    if (++tick % kTicks == 0) {
      x0.setZero();
      solver.reset_warm_start();
    }
    return st;
  }
};

void BM_RiccatiQpAxis(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const int N = static_cast<int>(state.range(1));
  const bool warm = state.range(2) != 0;
  const auto method = static_cast<Method>(state.range(3));
  Run run(shape, N, warm, method);
  state.SetLabel(shape_name(shape));
  for (int i = 0; i < 50; ++i) run.step();  // get into the run
  long iterations = 0, solves = 0, failures = 0, active = 0, max_it = 0;
  for (auto _ : state) {
    const Status st = run.step();
    iterations += run.solver.info().iterations;
    max_it = std::max<long>(max_it, run.solver.info().iterations);
    failures += st != Status::kSolved;
    ++solves;
    benchmark::DoNotOptimize(run.sol.u[0].data());
  }
  // How constrained the run is: share of ticks whose first-stage position bound is active.
  for (int i = 0; i < 200; ++i) {
    run.step();
    active += std::abs(std::abs(run.sol.x[1](0)) - run.axis.ubx(0)) < 1e-4;
  }
  state.counters["qp_iterations"] = static_cast<double>(iterations) / solves;
  state.counters["max_iterations"] = static_cast<double>(max_it);
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["pos_limit_share"] = active / 200.0;
}

BENCHMARK(BM_RiccatiQpAxis)
    ->ArgNames({"shape", "N", "warm", "method"})
    ->ArgsProduct({{kLongitudinal, kLateral, kVertical, kYaw},
                   {50, 100, 200},
                   {0, 1},
                   {static_cast<long>(Method::kDualActiveSet),
                    static_cast<long>(Method::kInteriorPoint)}})
    ->Unit(benchmark::kMicrosecond);

// One full control tick: the four subsystem QPs, warm. Also reports the worst tick seen.
void BM_RiccatiQpTick(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const auto method = static_cast<Method>(state.range(1));
  std::vector<Run*> runs;
  for (int s = 0; s < 4; ++s) runs.push_back(new Run(s, N, true, method));
  for (int i = 0; i < 50; ++i) {
    for (Run* r : runs) r->step();
  }
  long failures = 0;
  double worst = 0.0;
  for (auto _ : state) {
    double tick_time = 0.0;
    for (Run* r : runs) {
      failures += r->step() != Status::kSolved;
      tick_time += r->solver.info().solve_time_s;
    }
    worst = std::max(worst, tick_time);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["worst_tick_us"] = worst * 1e6;
  for (Run* r : runs) delete r;
}

BENCHMARK(BM_RiccatiQpTick)
    ->ArgNames({"N", "method"})
    ->ArgsProduct({{20, 50, 100, 200},
                   {static_cast<long>(Method::kDualActiveSet),
                    static_cast<long>(Method::kInteriorPoint)}})
    ->Unit(benchmark::kMicrosecond);

// The coupled hexapod QP's size (24 states, 6 inputs, 12 general rows per stage: the solver's
// capacities, the generic core), the random coupled QP of the solver tests
// (tests/solver/random_qp.hpp, make_coupled_qp). warm = 0: the same QP solved cold each time;
// warm = 1: its linear terms scaled by 1 + 0.05 sin(0.1 i) at solve i (a next tick's change),
// warm-started from the previous solve. Reports the working-set changes / Newton steps.
void BM_CoupledQp(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const bool warm = state.range(1) != 0;
  const auto method = static_cast<Method>(state.range(2));
  std::mt19937 rng(1414);
  const QpDump qp = mpcue::solver::testing::make_coupled_qp(rng, N);
  StageData stage = qp.stage;
  Settings s;
  s.method = method;
  s.warm_start = warm;
  QpSolver solver(qp.data, N, s);
  Solution sol = make_solution(qp.data, N);
  long i = 0, iterations = 0, failures = 0;
  for (auto _ : state) {
    if (warm) {
      const double scale = 1.0 + 0.05 * std::sin(0.1 * static_cast<double>(i));
      for (int k = 0; k < N; ++k) {
        stage.q[k] = scale * qp.stage.q[k];
        stage.r[k] = scale * qp.stage.r[k];
      }
      stage.p = scale * qp.stage.p;
    }
    failures += solver.solve(qp.x0, stage, sol) != Status::kSolved;
    iterations += solver.info().iterations;
    ++i;
    benchmark::DoNotOptimize(sol.u[0].data());
  }
  state.counters["qp_iterations"] = static_cast<double>(iterations) / static_cast<double>(i);
  state.counters["failures"] = static_cast<double>(failures);
}

BENCHMARK(BM_CoupledQp)
    ->ArgNames({"N", "warm", "method"})
    ->ArgsProduct({{10, 20},
                   {0, 1},
                   {static_cast<long>(Method::kDualActiveSet),
                    static_cast<long>(Method::kInteriorPoint)}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

// Profiling mode for callgrind (repeatable instruction counts): MPCUE_SOLVER_PROFILE="shape N warm
// ticks [method]" runs that many ticks of one subsystem from the start of the reference and exits
// (method as in the benchmarks' argument; default the interior point).
int main(int argc, char** argv) {
  if (const char* spec = std::getenv("MPCUE_SOLVER_PROFILE")) {
    int shape = 0, N = 100, warm = 1, ticks = 400,
        method = static_cast<int>(Method::kInteriorPoint);
    if (std::sscanf(spec, "%d %d %d %d %d", &shape, &N, &warm, &ticks, &method) < 4) return 2;
    Run run(shape, N, warm != 0, static_cast<Method>(method));
    long iterations = 0, failures = 0;
    for (int i = 0; i < ticks; ++i) {
      const Status st = run.step();
      iterations += run.solver.info().iterations;
      if (st != Status::kSolved) {
        ++failures;
        std::fprintf(stderr, "tick %d: %s after %d iterations (rp %.1e rd %.1e comp %.1e)\n", i,
                     to_string(st), run.solver.info().iterations, run.solver.info().res_primal,
                     run.solver.info().res_dual, run.solver.info().res_comp);
      }
    }
    std::printf("%s N=%d warm=%d ticks=%d mean_iterations=%.3f failures=%ld\n", shape_name(shape),
                N, warm, ticks, static_cast<double>(iterations) / ticks, failures);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
