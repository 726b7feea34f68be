#pragma once
// The independent QP solver the tests compare against: GNU Octave's exact active-set `qp` on a
// condensed formulation, run by tests/solver/oracle_qp.py (Debian's /usr/bin/python3) over every
// `*.qp` dump of a folder, writing `NAME.qp.oracle` beside each (docs/solver.md).

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace mpcue::test_support {

struct OracleRun {
  enum class Outcome { kSolved, kUnavailable, kFailed };
  Outcome outcome = Outcome::kFailed;
  std::string log;  ///< the script's stderr
};

/// Solves every dump in `dir` with the oracle. kUnavailable (exit 2): Octave, numpy or scipy is
/// missing, a reason to skip; kFailed: anything else.
inline OracleRun run_octave_oracle(const std::filesystem::path& dir) {
  const std::filesystem::path script =
      std::filesystem::path(MPCUE_SOURCE_DIR) / "tests" / "solver" / "oracle_qp.py";
  const std::filesystem::path log = dir / "oracle.log";
  const std::string cmd =
      std::string(MPCUE_PYTHON) + " " + script.string() + " " + dir.string() + " 2>" + log.string();
  const int rc = std::system(cmd.c_str());
  OracleRun run;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  run.log = text.str();
  if (rc == 0)
    run.outcome = OracleRun::Outcome::kSolved;
  else if (WIFEXITED(rc) && WEXITSTATUS(rc) == 2)
    run.outcome = OracleRun::Outcome::kUnavailable;
  return run;
}

/// One `NAME.qp.oracle` file: status 0 is Octave's "solved"; -2 an unreadable file.
struct OracleResult {
  int status = -1;
  double objective = 0.0;
  std::vector<Eigen::VectorXd> x, u;
};

inline OracleResult read_oracle(const std::filesystem::path& path, int nx, int nu, int horizon) {
  std::ifstream is(path);
  OracleResult r;
  std::string key;
  int iterations = 0;
  is >> key >> r.status >> key >> iterations >> key >> r.objective;
  r.x.assign(static_cast<std::size_t>(horizon) + 1, Eigen::VectorXd(nx));
  r.u.assign(static_cast<std::size_t>(horizon), Eigen::VectorXd(nu));
  int k = 0;
  for (Eigen::VectorXd& v : r.x) {
    is >> key >> k;
    for (int i = 0; i < nx; ++i) is >> v(i);
  }
  for (Eigen::VectorXd& v : r.u) {
    is >> key >> k;
    for (int i = 0; i < nu; ++i) is >> v(i);
  }
  if (!is) r.status = -2;
  return r;
}

}  // namespace mpcue::test_support
