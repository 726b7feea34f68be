#pragma once
// Private interface between QpSolver and its size-specialised cores: the interior point
// (src/solver/riccati_core_data.hpp and its parts) and the dual active set
// (src/solver/dual_active_set_core.hpp). The method is chosen once at set-up (Settings::method),
// the core from (nx, nu): the shapes the MCA uses get compile-time block sizes (Eigen unrolls and
// vectorises the small products), every other shape the generic run-time-size core with fixed
// capacities.

#include <memory>

#include "mpcue/solver/qp_solver.hpp"

namespace mpcue::solver::detail {

class CoreBase {
 public:
  virtual ~CoreBase() = default;
  virtual Status solve(const Eigen::VectorXd& x0, const StageData& st, Solution& out,
                       const Settings& cfg, Info& info) noexcept = 0;
  virtual void shift_warm_start() noexcept = 0;
  void reset_warm_start() noexcept { have_warm = false; }
  bool have_warm = false;
};

// Set-up (allocates, throws std::invalid_argument on a Riccati breakdown of the nominal problem).
std::unique_ptr<CoreBase> make_core(const LqProblemData& data, int horizon, Method method);
std::unique_ptr<CoreBase> make_dual_active_set_core_generic(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_dual_active_set_core_8x2(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_dual_active_set_core_4x1(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_generic(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_8x2(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_4x1(const LqProblemData& data, int horizon);

}  // namespace mpcue::solver::detail
