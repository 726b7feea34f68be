// Plain-text QP dump: writer and reader (format in docs/solver.md).

#include "mpcue/solver/qp_dump.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace mpcue::solver {
namespace {

constexpr const char* kMagic = "mpcue_qp";
constexpr int kVersion = 1;
// Version 2: every stage carries its own A, B, Q, S, R (stage-varying problems).
constexpr int kVersionStageVarying = 2;

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void write_row(std::ostream& os, const char* key, const Eigen::VectorXd& v) {
  os << key;
  for (Eigen::Index i = 0; i < v.size(); ++i) os << ' ' << num(v(i));
  os << '\n';
}

void write_matrix(std::ostream& os, const char* key, const Eigen::MatrixXd& M) {
  os << key << ' ' << M.rows() << ' ' << M.cols() << '\n';
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? " " : "") << num(M(i, j));
    os << '\n';
  }
}

// Whitespace-separated tokens; '#' starts a comment to the end of the line.
class Tokens {
 public:
  explicit Tokens(std::istream& is) {
    std::string line;
    while (std::getline(is, line)) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::istringstream ls(line);
      std::string tok;
      while (ls >> tok) tokens_.push_back(tok);
    }
  }
  bool done() const { return pos_ >= tokens_.size(); }
  const std::string& peek() const {
    if (done()) fail("unexpected end of file");
    return tokens_[pos_];
  }
  std::string next() {
    const std::string& t = peek();
    ++pos_;
    return t;
  }
  void expect(const std::string& key) {
    const std::string t = next();
    if (t != key) fail("expected '" + key + "', found '" + t + "'");
  }
  double number() {
    const std::string t = next();
    if (t == "inf" || t == "+inf" || t == "Inf") return std::numeric_limits<double>::infinity();
    if (t == "-inf" || t == "-Inf") return -std::numeric_limits<double>::infinity();
    if (t == "nan" || t == "NaN") return std::numeric_limits<double>::quiet_NaN();
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') fail("not a number: '" + t + "'");
    return v;
  }
  int integer() {
    const std::string t = next();
    int v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) fail("not an integer: '" + t + "'");
    return v;
  }
  Eigen::VectorXd row(const std::string& key, int n) {
    expect(key);
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = number();
    return v;
  }
  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols) {
    expect(key);
    const int r = integer(), c = integer();
    if (r != rows || c != cols) {
      fail(key + " has size " + std::to_string(r) + "x" + std::to_string(c) + ", expected " +
           std::to_string(rows) + "x" + std::to_string(cols));
    }
    Eigen::MatrixXd M(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) M(i, j) = number();
    return M;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("QP dump: " + what + " (token " + std::to_string(pos_) + ")");
  }

 private:
  std::vector<std::string> tokens_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_qp_dump(std::ostream& os, const QpDump& dump) {
  const LqProblemData& d = dump.data;
  const StageData& s = dump.stage;
  const int N = dump.horizon;
  os << "# mpcue LQ optimal-control QP (docs/solver.md)\n";
  const bool varying = d.time_varying();
  os << kMagic << ' ' << (varying ? kVersionStageVarying : kVersion) << '\n';
  if (!dump.name.empty()) os << "# name: " << dump.name << '\n';
  os << "nx " << d.nx() << "\nnu " << d.nu() << "\nN " << N << "\nnbx " << d.nbx() << "\nng "
     << d.ng() << '\n';
  write_matrix(os, "A", d.A);
  write_matrix(os, "B", d.B);
  write_row(os, "c", d.c);
  write_matrix(os, "Q", d.Q);
  write_matrix(os, "S", d.S);
  write_matrix(os, "R", d.R);
  write_matrix(os, "P", d.P);
  os << "idxbx";
  for (int i : d.idxbx) os << ' ' << i;
  os << '\n';
  write_matrix(os, "Cg", d.ng() > 0 ? d.Cg : Eigen::MatrixXd(0, d.nx()));
  write_matrix(os, "Dg", d.ng() > 0 ? d.Dg : Eigen::MatrixXd(0, d.nu()));
  write_row(os, "x0", dump.x0);
  for (int k = 0; k < N; ++k) {
    os << "stage " << k << '\n';
    write_row(os, "q", s.q[k]);
    write_row(os, "r", s.r[k]);
    write_row(os, "lbu", s.lbu[k]);
    write_row(os, "ubu", s.ubu[k]);
    write_row(os, "lbx", s.lbx[k]);
    write_row(os, "ubx", s.ubx[k]);
    write_row(os, "lg", s.lg[k]);
    write_row(os, "ug", s.ug[k]);
    if (varying) {
      const LqStageModel m = d.at(k);
      write_matrix(os, "A", m.A);
      write_matrix(os, "B", m.B);
      write_matrix(os, "Q", m.Q);
      write_matrix(os, "S", m.S);
      write_matrix(os, "R", m.R);
    }
  }
  os << "terminal\n";
  write_row(os, "p", s.p);
  write_row(os, "lbx", s.lbx[N]);
  write_row(os, "ubx", s.ubx[N]);
  if (dump.solution) {
    const Solution& sol = *dump.solution;
    os << "solution\nobjective " << num(sol.objective) << '\n';
    for (int k = 0; k <= N; ++k) {
      os << "x " << k;
      for (Eigen::Index i = 0; i < sol.x[k].size(); ++i) os << ' ' << num(sol.x[k](i));
      os << '\n';
    }
    for (int k = 0; k < N; ++k) {
      os << "u " << k;
      for (Eigen::Index i = 0; i < sol.u[k].size(); ++i) os << ' ' << num(sol.u[k](i));
      os << '\n';
    }
  }
  os << "end\n";
}

void write_qp_dump_file(const std::string& path, const QpDump& dump) {
  std::ofstream os(path);
  if (!os) throw std::runtime_error("QP dump: cannot open " + path + " for writing");
  write_qp_dump(os, dump);
  if (!os) throw std::runtime_error("QP dump: write to " + path + " failed");
}

QpDump read_qp_dump(std::istream& is) {
  Tokens tk(is);
  tk.expect(kMagic);
  const int version = tk.integer();
  if (version != kVersion && version != kVersionStageVarying)
    tk.fail("unsupported version " + std::to_string(version));
  QpDump dump;
  tk.expect("nx");
  const int nx = tk.integer();
  tk.expect("nu");
  const int nu = tk.integer();
  tk.expect("N");
  const int N = tk.integer();
  tk.expect("nbx");
  const int nbx = tk.integer();
  tk.expect("ng");
  const int ng = tk.integer();
  if (nx < 1 || nu < 1 || N < 1 || nbx < 0 || nbx > nx || ng < 0) tk.fail("bad sizes");
  dump.horizon = N;
  LqProblemData& d = dump.data;
  d.A = tk.matrix("A", nx, nx);
  d.B = tk.matrix("B", nx, nu);
  d.c = tk.row("c", nx);
  d.Q = tk.matrix("Q", nx, nx);
  d.S = tk.matrix("S", nx, nu);
  d.R = tk.matrix("R", nu, nu);
  d.P = tk.matrix("P", nx, nx);
  tk.expect("idxbx");
  d.idxbx.resize(nbx);
  for (int& i : d.idxbx) i = tk.integer();
  d.Cg = tk.matrix("Cg", ng, nx);
  d.Dg = tk.matrix("Dg", ng, nu);
  dump.x0 = tk.row("x0", nx);
  dump.stage = make_stage_data(d, N);
  StageData& s = dump.stage;
  for (int k = 0; k < N; ++k) {
    tk.expect("stage");
    if (tk.integer() != k) tk.fail("stages out of order");
    s.q[k] = tk.row("q", nx);
    s.r[k] = tk.row("r", nu);
    s.lbu[k] = tk.row("lbu", nu);
    s.ubu[k] = tk.row("ubu", nu);
    s.lbx[k] = tk.row("lbx", nbx);
    s.ubx[k] = tk.row("ubx", nbx);
    s.lg[k] = tk.row("lg", ng);
    s.ug[k] = tk.row("ug", ng);
    if (version == kVersionStageVarying) {
      LqStageModel m;
      m.A = tk.matrix("A", nx, nx);
      m.B = tk.matrix("B", nx, nu);
      m.Q = tk.matrix("Q", nx, nx);
      m.S = tk.matrix("S", nx, nu);
      m.R = tk.matrix("R", nu, nu);
      d.stage_models.push_back(std::move(m));
      d.stage_model.push_back(k);
    }
  }
  tk.expect("terminal");
  s.p = tk.row("p", nx);
  s.lbx[N] = tk.row("lbx", nbx);
  s.ubx[N] = tk.row("ubx", nbx);
  if (tk.peek() == "solution") {
    tk.next();
    Solution sol = make_solution(d, N);
    tk.expect("objective");
    sol.objective = tk.number();
    for (int k = 0; k <= N; ++k) {
      tk.expect("x");
      if (tk.integer() != k) tk.fail("solution x out of order");
      for (int i = 0; i < nx; ++i) sol.x[k](i) = tk.number();
    }
    for (int k = 0; k < N; ++k) {
      tk.expect("u");
      if (tk.integer() != k) tk.fail("solution u out of order");
      for (int i = 0; i < nu; ++i) sol.u[k](i) = tk.number();
    }
    dump.solution = std::move(sol);
  }
  tk.expect("end");
  return dump;
}

QpDump read_qp_dump_file(const std::string& path) {
  std::ifstream is(path);
  if (!is) throw std::runtime_error("QP dump: cannot open " + path);
  QpDump dump = read_qp_dump(is);
  // The name comment is informative only; keep the file name.
  dump.name = path;
  return dump;
}

}  // namespace mpcue::solver
