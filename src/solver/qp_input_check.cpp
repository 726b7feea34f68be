// The shared input check of the solver cores (qp_input_check.hpp).

#include "qp_input_check.hpp"

#include <cmath>

#include "small_blocks.hpp"

namespace mpcue::solver::detail {

namespace {
// Scalar loops: this runs every solve, and Eigen's allFinite()/hasNaN() on short run-time-size
// vectors cost more than the small Riccati passes they guard (measured: the largest share of a
// 20-stage 4x1 solve).
bool finite(const Eigen::VectorXd& v) {
  const double* p = v.data();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}
enum class Pair { kOk, kInfeasible, kNaN };
// A bound pair: NaN anywhere, or one that no value meets (lb > ub, lb = +inf, ub = -inf).
Pair bound_pair(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  Pair r = Pair::kOk;
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    const double l = lo.data()[i], h = hi.data()[i];
    if (std::isnan(l) || std::isnan(h)) return Pair::kNaN;
    if (l > h || l == kInfinity || h == -kInfinity) r = Pair::kInfeasible;
  }
  return r;
}
}  // namespace

Status check_qp_input(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                      const Solution& out) noexcept {
  const auto [N, nx, nu, nbx, ng] = shape;
  const auto sz = [](const auto& v, std::size_t n) { return v.size() == n; };
  const std::size_t n0 = N, n1 = N + 1;
  if (x0.size() != nx || !finite(x0)) return Status::kInvalidInput;
  if (!sz(st.q, n0) || !sz(st.r, n0) || st.p.size() != nx || !sz(st.lbu, n0) || !sz(st.ubu, n0) ||
      !sz(st.lbx, n1) || !sz(st.ubx, n1) || !sz(st.lg, n0) || !sz(st.ug, n0)) {
    return Status::kInvalidInput;
  }
  if (!sz(out.x, n1) || !sz(out.u, n0) || !sz(out.pi, n1) || !sz(out.lam_lbu, n0) ||
      !sz(out.lam_ubu, n0) || !sz(out.lam_lbx, n1) || !sz(out.lam_ubx, n1) || !sz(out.lam_lg, n0) ||
      !sz(out.lam_ug, n0)) {
    return Status::kInvalidInput;
  }
  if (!finite(st.p)) return Status::kInvalidInput;
  bool infeasible = false;
  const auto pair = [&infeasible](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                  bool counts) {
    const Pair p = bound_pair(lo, hi);
    if (p == Pair::kInfeasible && counts) infeasible = true;
    return p != Pair::kNaN;
  };
  for (int k = 0; k <= N; ++k) {
    if (st.lbx[k].size() != nbx || st.ubx[k].size() != nbx) return Status::kInvalidInput;
    // Entry 0 is ignored (x_0 is given), but must not be NaN.
    if (!pair(st.lbx[k], st.ubx[k], k > 0)) return Status::kInvalidInput;
    if (out.x[k].size() != nx || out.pi[k].size() != nx || out.lam_lbx[k].size() != nbx ||
        out.lam_ubx[k].size() != nbx) {
      return Status::kInvalidInput;
    }
    if (k == N) break;
    if (st.q[k].size() != nx || st.r[k].size() != nu || !finite(st.q[k]) || !finite(st.r[k])) {
      return Status::kInvalidInput;
    }
    if (st.lbu[k].size() != nu || st.ubu[k].size() != nu || st.lg[k].size() != ng ||
        st.ug[k].size() != ng || !pair(st.lbu[k], st.ubu[k], true) ||
        !pair(st.lg[k], st.ug[k], true)) {
      return Status::kInvalidInput;
    }
    if (out.u[k].size() != nu || out.lam_lbu[k].size() != nu || out.lam_ubu[k].size() != nu ||
        out.lam_lg[k].size() != ng || out.lam_ug[k].size() != ng) {
      return Status::kInvalidInput;
    }
  }
  return infeasible ? Status::kInfeasible : Status::kSolved;
}

}  // namespace mpcue::solver::detail
