// QpSolver: the method's choice, set-up and the public wrappers. The iterations live in the
// cores (riccati_core.hpp: the interior point in riccati_core_data.hpp and its parts, the dual
// active set in dual_active_set_core.hpp), templated on the block sizes; see docs/solver.md.

#include "mpcue/solver/qp_solver.hpp"

#include <stdexcept>

#include "dual_active_set_core.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "riccati_core.hpp"

namespace mpcue::solver {

Method resolve_method(const LqProblemData& data, int horizon, Method method) {
  if (method != Method::kAuto) return method;
  return detail::DualActiveSetCore<Eigen::Dynamic, Eigen::Dynamic>::rows(data, horizon) <=
                 kAutoMaxGramRows
             ? Method::kDualActiveSet
             : Method::kInteriorPoint;
}

namespace detail {
// The shapes of the MCA subsystems get compile-time block sizes (longitudinal/pitch and
// lateral/roll: nx = 8, nu = 2; vertical and yaw: nx = 4, nu = 1); everything else runs on the
// generic core (run-time sizes, fixed capacities).
std::unique_ptr<CoreBase> make_core(const LqProblemData& data, int horizon, Method method) {
  const bool s8x2 = data.nx() == 8 && data.nu() == 2, s4x1 = data.nx() == 4 && data.nu() == 1;
  if (method == Method::kDualActiveSet) {
    if (s8x2) return make_dual_active_set_core_8x2(data, horizon);
    if (s4x1) return make_dual_active_set_core_4x1(data, horizon);
    return make_dual_active_set_core_generic(data, horizon);
  }
  if (s8x2) return make_core_8x2(data, horizon);
  if (s4x1) return make_core_4x1(data, horizon);
  return make_core_generic(data, horizon);
}
}  // namespace detail

struct QpSolver::Impl {
  LqProblemData data;
  Settings settings;
  Info info;
  int N;
  Method method;
  std::unique_ptr<detail::CoreBase> core;

  Impl(const LqProblemData& d, int horizon, const Settings& st) : data(d), settings(st) {
    if (horizon < 1) throw std::invalid_argument("QpSolver: horizon must be >= 1");
    data.validate(horizon);
    if (settings.max_iterations < 1) {
      throw std::invalid_argument("QpSolver: max_iterations must be >= 1");
    }
    if (settings.max_working_set_changes < 0) {
      throw std::invalid_argument("QpSolver: max_working_set_changes must be >= 0");
    }
    N = horizon;
    method = resolve_method(data, horizon, settings.method);
    core = detail::make_core(data, horizon, method);
  }
};

// ------------------------------------------------------------------------------------------------

QpSolver::QpSolver(const LqProblemData& data, int horizon, const Settings& settings)
    : impl_(std::make_unique<Impl>(data, horizon, settings)) {}
QpSolver::~QpSolver() = default;
QpSolver::QpSolver(QpSolver&&) noexcept = default;
QpSolver& QpSolver::operator=(QpSolver&&) noexcept = default;

Status QpSolver::solve(const Eigen::VectorXd& x0, const StageData& stage, Solution& out) noexcept {
  return impl_->core->solve(x0, stage, out, impl_->settings, impl_->info);
}

void QpSolver::shift_warm_start() noexcept { impl_->core->shift_warm_start(); }
void QpSolver::reset_warm_start() noexcept { impl_->core->reset_warm_start(); }
const Info& QpSolver::info() const noexcept { return impl_->info; }
Method QpSolver::method() const noexcept { return impl_->method; }
Settings& QpSolver::settings() noexcept { return impl_->settings; }
const Settings& QpSolver::settings() const noexcept { return impl_->settings; }
int QpSolver::horizon() const noexcept { return impl_->N; }
const LqProblemData& QpSolver::data() const noexcept { return impl_->data; }

namespace {
Settings interior_point(Settings s) {
  s.method = Method::kInteriorPoint;
  return s;
}
}  // namespace

RiccatiQpSolver::RiccatiQpSolver(const LqProblemData& data, int horizon, const Settings& settings)
    : QpSolver(data, horizon, interior_point(settings)) {}

}  // namespace mpcue::solver
