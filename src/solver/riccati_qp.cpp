// RiccatiQpSolver: set-up and the public wrappers. The interior-point iterations live in
// Core<NX, NU> (src/solver/riccati_core_data.hpp and its parts, templated on the block sizes);
// see docs/solver.md.

#include "mpcue/solver/riccati_qp.hpp"

#include <stdexcept>

#include "riccati_core.hpp"

namespace mpcue::solver {

namespace detail {
// The shapes of the MCA subsystems get compile-time block sizes (longitudinal/pitch and
// lateral/roll: nx = 8, nu = 2; vertical and yaw: nx = 4, nu = 1); everything else runs on the
// generic core (run-time sizes, fixed capacities).
std::unique_ptr<CoreBase> make_core(const LqProblemData& data, int horizon) {
  if (data.nx() == 8 && data.nu() == 2) return make_core_8x2(data, horizon);
  if (data.nx() == 4 && data.nu() == 1) return make_core_4x1(data, horizon);
  return make_core_generic(data, horizon);
}
}  // namespace detail

struct RiccatiQpSolver::Impl {
  LqProblemData data;
  Settings settings;
  Info info;
  int N;
  std::unique_ptr<detail::CoreBase> core;

  Impl(const LqProblemData& d, int horizon, const Settings& st) : data(d), settings(st) {
    if (horizon < 1) throw std::invalid_argument("RiccatiQpSolver: horizon must be >= 1");
    data.validate(horizon);
    if (settings.max_iterations < 1) {
      throw std::invalid_argument("RiccatiQpSolver: max_iterations must be >= 1");
    }
    N = horizon;
    core = detail::make_core(data, horizon);
  }
};

// ------------------------------------------------------------------------------------------------

RiccatiQpSolver::RiccatiQpSolver(const LqProblemData& data, int horizon, const Settings& settings)
    : impl_(std::make_unique<Impl>(data, horizon, settings)) {}
RiccatiQpSolver::~RiccatiQpSolver() = default;
RiccatiQpSolver::RiccatiQpSolver(RiccatiQpSolver&&) noexcept = default;
RiccatiQpSolver& RiccatiQpSolver::operator=(RiccatiQpSolver&&) noexcept = default;

Status RiccatiQpSolver::solve(const Eigen::VectorXd& x0, const StageData& stage,
                              Solution& out) noexcept {
  return impl_->core->solve(x0, stage, out, impl_->settings, impl_->info);
}

void RiccatiQpSolver::shift_warm_start() noexcept { impl_->core->shift_warm_start(); }
void RiccatiQpSolver::reset_warm_start() noexcept { impl_->core->reset_warm_start(); }
const Info& RiccatiQpSolver::info() const noexcept { return impl_->info; }
Settings& RiccatiQpSolver::settings() noexcept { return impl_->settings; }
const Settings& RiccatiQpSolver::settings() const noexcept { return impl_->settings; }
int RiccatiQpSolver::horizon() const noexcept { return impl_->N; }
const LqProblemData& RiccatiQpSolver::data() const noexcept { return impl_->data; }

}  // namespace mpcue::solver
