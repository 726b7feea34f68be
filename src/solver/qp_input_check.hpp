#pragma once
// The input check every solver core runs first: sizes of the data and of the Solution, finite
// values, and bounds that cannot be met (lb > ub, lb = +inf, ub = -inf). Shared so that both
// methods refuse the same inputs with the same status (qp_settings.hpp, status table).
//
// The value rules work on runs of doubles, so that a core which copies the data into flat arrays
// anyway (the dual active set) checks its copies, contiguous and vectorised, instead of walking
// the caller's per-stage vectors a second time. Every rule is a branch-free reduction: the
// check runs on every solve, and on the MCA's short horizons it used to cost as much as a
// Riccati pass.

#include <cmath>
#include <limits>

#include "mpcue/solver/qp_problem.hpp"
#include "mpcue/solver/qp_settings.hpp"
#include "mpcue/solver/qp_solution.hpp"

namespace mpcue::solver::detail {

struct QpShape {
  int N, nx, nu, nbx, ng;
};

/// Every vector of the data and of the Solution has the size the shape says.
bool qp_sizes_ok(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                 const Solution& out) noexcept;

/// All of v[0..n) finite (the linear terms and x0 must be).
inline bool all_finite(const double* v, Eigen::Index n) noexcept {
  constexpr double kMax = std::numeric_limits<double>::max();
  int bad = 0;
  for (Eigen::Index i = 0; i < n; ++i) bad |= static_cast<int>(!(std::abs(v[i]) <= kMax));
  return bad == 0;
}

/// The verdict on bound pairs lo[i] <= hi[i], gathered run by run.
class BoundPairs {
 public:
  /// Pairs that must be met.
  void add(const double* lo, const double* hi, Eigen::Index n) noexcept {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    // One screening pass: !(lo <= hi) holds for lo > hi and for a NaN on either side; only
    // then are the pairs told apart (the common case, nothing wrong, costs three compares).
    int suspect = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      suspect |= static_cast<int>(!(lo[i] <= hi[i])) | static_cast<int>(lo[i] == kInf) |
                 static_cast<int>(hi[i] == -kInf);
    }
    if (suspect == 0) return;
    int nan = 0, unmet = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      nan |= static_cast<int>(lo[i] != lo[i]) | static_cast<int>(hi[i] != hi[i]);
      unmet |= static_cast<int>(lo[i] > hi[i]) | static_cast<int>(lo[i] == kInf) |
               static_cast<int>(hi[i] == -kInf);
    }
    nan_ |= nan;
    unmet_ |= unmet;
  }
  /// Pairs that are ignored (x_0's state bounds) but must not be NaN.
  void add_ignored(const double* lo, const double* hi, Eigen::Index n) noexcept {
    int nan = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      nan |= static_cast<int>(lo[i] != lo[i]) | static_cast<int>(hi[i] != hi[i]);
    nan_ |= nan;
  }
  /// kInvalidInput for a NaN, kInfeasible for a pair no value meets, else kSolved.
  [[nodiscard]] Status status() const noexcept {
    if (nan_ != 0) return Status::kInvalidInput;
    return unmet_ != 0 ? Status::kInfeasible : Status::kSolved;
  }

 private:
  int nan_ = 0, unmet_ = 0;
};

/// kInvalidInput (wrong sizes, NaN, infinite linear term or x0), kInfeasible (a bound pair that
/// cannot be met), else kSolved, stage by stage on the caller's data. Allocates nothing.
Status check_qp_input(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                      const Solution& out) noexcept;

}  // namespace mpcue::solver::detail
