// Replays the QPs an MPC run solved (`mpcue run --dump-qp DIR --dump-every 1`) in their
// receding-horizon order, warm-started and shifted as the MPC does, with each solver method,
// and prints per-QP and per-tick times: the measurement of docs/benchmarks.md, "The QP solver
// against DAQP", on exactly the QPs a peer replays beside the project.
//
//   bench_qp_replay DIR BLOCK [REPS] [MAX_TICK]
//
// DIR: a dump directory (tickNNNNNN-<subsystem>.qp; the slowest-* files are ignored). BLOCK:
// control periods per QP stage (the MPC shifts its warm start once a whole stage has passed).
// Each QP is solved from and into buffers reused across the sequence (the MPC's StageData and
// Solution per subsystem), copied in and out untimed, so that the time is the solver's and not
// the cache misses of thousands of QPs held in memory at once.
// Each method solves the whole sequence REPS times (default 5), the repetitions interleaved;
// a QP's time is its minimum over them (the machine is shared: the minimum is the least noisy).
// Each answer is also compared with the dual active set's, relative to the input's range.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/qp_solver.hpp"

namespace {

namespace fs = std::filesystem;
using namespace mpcue::solver;

struct Sequence {
  std::string subsystem;
  std::vector<int> tick;
  std::vector<QpDump> qp;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}

// The MPC's own settings (MpcParameters defaults) with the method given.
Settings mpc_settings(Method method) {
  Settings s = mpcue::mpc_solver_settings(mpcue::MpcParameters{});
  s.method = method;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_qp_replay DIR BLOCK [REPS] [MAX_TICK]\n");
    return 2;
  }
  const fs::path dir = argv[1];
  const int block = std::atoi(argv[2]);
  const int reps = argc > 3 ? std::atoi(argv[3]) : 5;
  const int max_tick = argc > 4 ? std::atoi(argv[4]) : 1 << 30;
  if (block < 1 || reps < 1) {
    std::fprintf(stderr, "bench_qp_replay: BLOCK and REPS must be >= 1\n");
    return 2;
  }
  std::map<std::string, Sequence> sequences;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("tick", 0) == 0 && e.path().extension() == ".qp") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const std::string name = f.stem().string();  // tickNNNNNN-<subsystem>
    const int tick = std::atoi(name.substr(4, 6).c_str());
    if (tick > max_tick) continue;
    Sequence& s = sequences[name.substr(11)];
    s.subsystem = name.substr(11);
    s.tick.push_back(tick);
    s.qp.push_back(read_qp_dump_file(f.string()));
  }
  if (sequences.empty()) {
    std::fprintf(stderr, "bench_qp_replay: no tick*.qp dumps in %s\n", dir.c_str());
    return 2;
  }
  const Method methods[] = {Method::kDualActiveSet, Method::kInteriorPoint};
  // best[method][subsystem][i]: per-QP minimum time (us); u of the last repetition.
  std::map<int, std::map<std::string, std::vector<double>>> best;
  std::map<int, std::map<std::string, std::vector<Solution>>> answers;
  std::map<int, std::map<std::string, long>> unsolved, changes;
  for (int rep = 0; rep < reps; ++rep) {
    for (Method method : methods) {
      const int m = static_cast<int>(method);
      for (auto& [name, seq] : sequences) {
        const QpDump& first = seq.qp.front();
        QpSolver solver(first.data, first.horizon, mpc_settings(method));
        std::vector<double>& t = best[m][name];
        std::vector<Solution>& u = answers[m][name];
        if (t.empty()) {
          t.assign(seq.qp.size(), 1e300);
          u.assign(seq.qp.size(), make_solution(first.data, first.horizon));
        }
        // The MPC solves from one StageData and into one Solution per subsystem, rewritten each
        // tick and so in cache: each QP is copied into these first, outside the timing.
        StageData stage = first.stage;
        Eigen::VectorXd x0 = first.x0;
        Solution out = make_solution(first.data, first.horizon);
        int periods = 0;
        long failed = 0, iterations = 0;
        for (std::size_t i = 0; i < seq.qp.size(); ++i) {
          const QpDump& qp = seq.qp[i];
          if (i > 0 && ++periods >= block) {
            solver.shift_warm_start();
            periods = 0;
          }
          stage = qp.stage;
          x0 = qp.x0;
          const auto t0 = std::chrono::steady_clock::now();
          const Status st = solver.solve(x0, stage, out);
          const auto t1 = std::chrono::steady_clock::now();
          u[i] = out;
          t[i] = std::min(t[i], std::chrono::duration<double, std::micro>(t1 - t0).count());
          failed += st != Status::kSolved;
          iterations += solver.info().iterations;
        }
        unsolved[m][name] = failed;
        changes[m][name] = iterations;
      }
    }
  }
  std::printf("%s, block %d, %d repetitions, per-QP minimum (us)\n", dir.c_str(), block, reps);
  std::printf("%-16s %-16s %8s %8s %8s %10s %8s %12s\n", "method", "subsystem", "median", "p99",
              "max", "iter/QP", "unsolved", "max|du|/rng");
  for (Method method : methods) {
    const int m = static_cast<int>(method);
    std::vector<double> tick_sum, big, small;
    for (auto& [name, seq] : sequences) {
      const std::vector<double>& t = best[m][name];
      if (tick_sum.size() < t.size()) tick_sum.resize(t.size(), 0.0);
      for (std::size_t i = 0; i < t.size(); ++i) tick_sum[i] += t[i];
      (seq.qp.front().data.nu() > 1 ? big : small)
          .insert((seq.qp.front().data.nu() > 1 ? big : small).end(), t.begin(), t.end());
      // Agreement with the dual active set, relative to each input's range over the horizon.
      double worst = 0.0;
      const auto& ref = answers[static_cast<int>(Method::kDualActiveSet)][name];
      for (std::size_t i = 0; i < seq.qp.size(); ++i) {
        const QpDump& qp = seq.qp[i];
        for (int j = 0; j < qp.data.nu(); ++j) {
          double range = 0.0;
          for (int k = 0; k < qp.horizon; ++k) {
            const double lo = qp.stage.lbu[static_cast<std::size_t>(k)](j);
            const double hi = qp.stage.ubu[static_cast<std::size_t>(k)](j);
            range = std::max(range, std::isfinite(hi - lo) ? hi - lo : 1.0);
          }
          for (int k = 0; k < qp.horizon; ++k) {
            const double d = std::abs(answers[m][name][i].u[static_cast<std::size_t>(k)](j) -
                                      ref[i].u[static_cast<std::size_t>(k)](j));
            worst = std::max(worst, d / std::max(range, 1e-12));
          }
        }
      }
      std::printf("%-16s %-16s %8.2f %8.2f %8.2f %10.2f %8ld %12.2e\n", to_string(method),
                  name.c_str(), quantile(t, 0.5), quantile(t, 0.99),
                  *std::max_element(t.begin(), t.end()),
                  static_cast<double>(changes[m][name]) / static_cast<double>(t.size()),
                  unsolved[m][name], worst);
    }
    std::printf("%-16s %-16s %8.2f\n", to_string(method), "8x2 QPs", quantile(big, 0.5));
    std::printf("%-16s %-16s %8.2f\n", to_string(method), "4x1 QPs", quantile(small, 0.5));
    std::printf("%-16s %-16s %8.2f %8.2f %8.2f\n", to_string(method), "tick (4 QPs)",
                quantile(tick_sum, 0.5), quantile(tick_sum, 0.99),
                *std::max_element(tick_sum.begin(), tick_sum.end()));
  }
  return 0;
}
