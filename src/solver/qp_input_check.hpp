#pragma once
// The input check every solver core runs first: sizes of the data and of the Solution, finite
// values, and bounds that cannot be met (lb > ub, lb = +inf, ub = -inf). Shared so that both
// methods refuse the same inputs with the same status (qp_settings.hpp, status table).

#include "mpcue/solver/qp_problem.hpp"
#include "mpcue/solver/qp_settings.hpp"
#include "mpcue/solver/qp_solution.hpp"

namespace mpcue::solver::detail {

struct QpShape {
  int N, nx, nu, nbx, ng;
};

/// kInvalidInput (wrong sizes, NaN, infinite linear term or x0), kInfeasible (a bound pair that
/// cannot be met), else kSolved. Allocates nothing.
Status check_qp_input(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                      const Solution& out) noexcept;

}  // namespace mpcue::solver::detail
