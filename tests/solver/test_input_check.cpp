// The input check (src/solver/qp_input_check.hpp) as both methods apply it: the dual active set
// checks its flat copies of the data, the interior point the caller's vectors stage by stage, and
// both must refuse the same inputs with the same status. Each corruption below carries the status
// the rules in docs/solver.md ("Status codes") give it, written down here, not taken from a solve.

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mpcue/solver/qp_solver.hpp"
#include "random_qp.hpp"

namespace mpcue::solver {
namespace {

using testing::BoundMix;
using testing::make_random_qp;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Corruption {
  std::string what;
  Status expected;
  std::function<void(Eigen::VectorXd& x0, StageData& st, Solution& out)> apply;
};

// A stage fewer, or every entry `by` longer: StageVectors are reshaped whole, never entry by entry.
void drop_stage(StageVectors& v) {
  v = StageVectors(static_cast<Eigen::Index>(v.size()) - 1, v.entry_size());
}
void widen(StageVectors& v, Eigen::Index by) {
  v = StageVectors(static_cast<Eigen::Index>(v.size()), v.entry_size() + by);
}

std::vector<Corruption> corruptions(int N) {
  const auto k = static_cast<std::size_t>(N / 2), last = static_cast<std::size_t>(N - 1);
  using V = Eigen::VectorXd;
  using S = StageData;
  using O = Solution;
  return {
      {"nothing", Status::kSolved, [](V&, S&, O&) {}},
      {"x0 NaN", Status::kInvalidInput, [](V& x0, S&, O&) { x0(0) = kNaN; }},
      {"x0 inf", Status::kInvalidInput, [](V& x0, S&, O&) { x0(1) = kInf; }},
      {"q NaN", Status::kInvalidInput, [k](V&, S& s, O&) { s.q[k](0) = kNaN; }},
      {"q -inf, last stage", Status::kInvalidInput,
       [last](V&, S& s, O&) { s.q[last](s.q[last].size() - 1) = -kInf; }},
      {"r inf", Status::kInvalidInput, [k](V&, S& s, O&) { s.r[k](0) = kInf; }},
      {"r NaN, last stage", Status::kInvalidInput,
       [last](V&, S& s, O&) { s.r[last](s.r[last].size() - 1) = kNaN; }},
      {"p NaN", Status::kInvalidInput, [](V&, S& s, O&) { s.p(0) = kNaN; }},
      {"lbu NaN", Status::kInvalidInput, [k](V&, S& s, O&) { s.lbu[k](0) = kNaN; }},
      {"ubx NaN", Status::kInvalidInput, [k](V&, S& s, O&) { s.ubx[k + 1](0) = kNaN; }},
      {"lg NaN", Status::kInvalidInput, [k](V&, S& s, O&) { s.lg[k](0) = kNaN; }},
      {"x0's bound NaN (ignored, but NaN)", Status::kInvalidInput,
       [](V&, S& s, O&) { s.lbx[0](0) = kNaN; }},
      {"NaN beside crossed bounds: NaN wins", Status::kInvalidInput,
       [k](V&, S& s, O&) {
         s.lbu[k](0) = 1.0;
         s.ubu[k](0) = -1.0;
         s.ug[0](0) = kNaN;
       }},
      {"lbu > ubu", Status::kInfeasible,
       [k](V&, S& s, O&) {
         s.lbu[k](0) = 1.0;
         s.ubu[k](0) = -1.0;
       }},
      {"lbx = +inf", Status::kInfeasible, [last](V&, S& s, O&) { s.lbx[last + 1](0) = kInf; }},
      {"ubx = -inf", Status::kInfeasible, [](V&, S& s, O&) { s.ubx[1](0) = -kInf; }},
      {"lg > ug", Status::kInfeasible,
       [k](V&, S& s, O&) {
         s.lg[k](0) = 2.0;
         s.ug[k](0) = 1.0;
       }},
      {"x0's bounds crossed (ignored)", Status::kSolved,
       [](V&, S& s, O&) {
         s.lbx[0](0) = 1.0;
         s.ubx[0](0) = -1.0;
       }},
      {"x0 too short", Status::kInvalidInput, [](V& x0, S&, O&) { x0.resize(x0.size() - 1); }},
      {"p too long", Status::kInvalidInput, [](V&, S& s, O&) { s.p.resize(s.p.size() + 1); }},
      {"a stage of q missing", Status::kInvalidInput, [](V&, S& s, O&) { drop_stage(s.q); }},
      {"r entries too long", Status::kInvalidInput, [](V&, S& s, O&) { widen(s.r, 1); }},
      {"ubu entries too long", Status::kInvalidInput, [](V&, S& s, O&) { widen(s.ubu, 1); }},
      {"lbx one stage short", Status::kInvalidInput, [](V&, S& s, O&) { drop_stage(s.lbx); }},
      {"ug entries empty", Status::kInvalidInput,
       [](V&, S& s, O&) { widen(s.ug, -s.ug.entry_size()); }},
      {"solution x one stage short", Status::kInvalidInput, [](V&, S&, O& o) { drop_stage(o.x); }},
      {"solution lam_lg entries too long", Status::kInvalidInput,
       [](V&, S&, O& o) { widen(o.lam_lg, 1); }},
      {"solution pi entries too short", Status::kInvalidInput,
       [](V&, S&, O& o) { widen(o.pi, -1); }},
  };
}

TEST(QpInputCheck, BothMethodsGiveEveryCorruptionItsStatusOnEveryCoreShape) {
  std::mt19937 rng(71);
  // 8x2 and 4x1: the fixed-size cores; 5x1: the generic one. One general row each.
  for (const auto& [nx, nu] : {std::pair{8, 2}, std::pair{4, 1}, std::pair{5, 1}}) {
    const QpDump qp = make_random_qp(rng, {nx, nu, 20, BoundMix::kGeneral});
    ASSERT_EQ(qp.data.ng(), 1);
    for (const Method method : {Method::kDualActiveSet, Method::kInteriorPoint}) {
      Settings settings;
      settings.method = method;
      QpSolver solver(qp.data, qp.horizon, settings);
      for (const Corruption& c : corruptions(qp.horizon)) {
        Eigen::VectorXd x0 = qp.x0;
        StageData st = qp.stage;
        Solution out = make_solution(qp.data, qp.horizon);
        c.apply(x0, st, out);
        EXPECT_EQ(solver.solve(x0, st, out), c.expected)
            << nx << "x" << nu << " " << to_string(method) << ": " << c.what;
        // Good data afterwards is solved: a refused input leaves nothing behind.
        Solution good = make_solution(qp.data, qp.horizon);
        EXPECT_EQ(solver.solve(qp.x0, qp.stage, good), Status::kSolved)
            << nx << "x" << nu << " " << to_string(method) << " after " << c.what;
      }
    }
  }
}

}  // namespace
}  // namespace mpcue::solver
