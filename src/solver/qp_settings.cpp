// Names of the solver statuses (for logs and metrics.json).

#include "mpcue/solver/qp_settings.hpp"

namespace mpcue::solver {

const char* to_string(Status status) {
  switch (status) {
    case Status::kSolved:
      return "solved";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kInfeasible:
      return "infeasible";
    case Status::kTimeLimit:
      return "time_limit";
    case Status::kInvalidInput:
      return "invalid_input";
    case Status::kNumericalError:
      return "numerical_error";
  }
  return "unknown";
}

const char* to_string(Method method) {
  switch (method) {
    case Method::kAuto:
      return "auto";
    case Method::kDualActiveSet:
      return "dual_active_set";
    case Method::kInteriorPoint:
      return "interior_point";
  }
  return "unknown";
}

}  // namespace mpcue::solver
