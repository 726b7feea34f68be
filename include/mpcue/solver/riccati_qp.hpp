#pragma once
// The interior-point method of QpSolver on its own (qp_solver.hpp): Mehrotra predictor-corrector
// whose Newton system is solved by a Riccati recursion over the stages, O(N (nx+nu)^3) per
// iteration; see docs/solver.md. For the tests and benchmarks that measure this method, and for
// problems whose constraint Gram matrix would be too large for the dual active set.

#include "mpcue/solver/qp_solver.hpp"

namespace mpcue::solver {

class RiccatiQpSolver : public QpSolver {
 public:
  /// As QpSolver, with settings.method replaced by Method::kInteriorPoint.
  RiccatiQpSolver(const LqProblemData& data, int horizon, const Settings& settings = {});
};

}  // namespace mpcue::solver
