#pragma once
// Private interface between RiccatiQpSolver and its size-specialised interior-point cores
// (src/solver/riccati_core_data.hpp and its parts). The core is chosen once at set-up from (nx,
// nu): the shapes the MCA uses get compile-time block sizes (Eigen unrolls and vectorises the small
// products), every other shape the generic run-time-size core with fixed capacities.

#include <memory>

#include "mpcue/solver/riccati_qp.hpp"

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
std::unique_ptr<CoreBase> make_core(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_generic(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_8x2(const LqProblemData& data, int horizon);
std::unique_ptr<CoreBase> make_core_4x1(const LqProblemData& data, int horizon);

}  // namespace mpcue::solver::detail
