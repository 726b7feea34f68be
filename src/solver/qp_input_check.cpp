// The shared input check of the solver cores (qp_input_check.hpp).

#include "qp_input_check.hpp"

#include "small_blocks.hpp"

namespace mpcue::solver::detail {

Status check_qp_input(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                      const Solution& out) noexcept {
  const auto [N, nx, nu, nbx, ng] = shape;
  const auto sz = [](const auto& v, std::size_t n) { return v.size() == n; };
  const std::size_t n0 = N, n1 = N + 1;
  if (x0.size() != nx || !x0.allFinite()) return Status::kInvalidInput;
  if (!sz(st.q, n0) || !sz(st.r, n0) || st.p.size() != nx || !sz(st.lbu, n0) || !sz(st.ubu, n0) ||
      !sz(st.lbx, n1) || !sz(st.ubx, n1) || !sz(st.lg, n0) || !sz(st.ug, n0)) {
    return Status::kInvalidInput;
  }
  if (!sz(out.x, n1) || !sz(out.u, n0) || !sz(out.pi, n1) || !sz(out.lam_lbu, n0) ||
      !sz(out.lam_ubu, n0) || !sz(out.lam_lbx, n1) || !sz(out.lam_ubx, n1) || !sz(out.lam_lg, n0) ||
      !sz(out.lam_ug, n0)) {
    return Status::kInvalidInput;
  }
  if (!st.p.allFinite()) return Status::kInvalidInput;
  bool infeasible = false;
  for (int k = 0; k <= N; ++k) {
    if (st.lbx[k].size() != nbx || st.ubx[k].size() != nbx || st.lbx[k].hasNaN() ||
        st.ubx[k].hasNaN()) {
      return Status::kInvalidInput;
    }
    if (out.x[k].size() != nx || out.pi[k].size() != nx || out.lam_lbx[k].size() != nbx ||
        out.lam_ubx[k].size() != nbx) {
      return Status::kInvalidInput;
    }
    if (k > 0) {
      for (int i = 0; i < nbx; ++i) {
        const double lo = st.lbx[k](i), hi = st.ubx[k](i);
        if (lo > hi || lo == kInfinity || hi == -kInfinity) infeasible = true;
      }
    }
    if (k == N) break;
    if (st.q[k].size() != nx || st.r[k].size() != nu || !st.q[k].allFinite() ||
        !st.r[k].allFinite()) {
      return Status::kInvalidInput;
    }
    if (st.lbu[k].size() != nu || st.ubu[k].size() != nu || st.lg[k].size() != ng ||
        st.ug[k].size() != ng || st.lbu[k].hasNaN() || st.ubu[k].hasNaN() || st.lg[k].hasNaN() ||
        st.ug[k].hasNaN()) {
      return Status::kInvalidInput;
    }
    if (out.u[k].size() != nu || out.lam_lbu[k].size() != nu || out.lam_ubu[k].size() != nu ||
        out.lam_lg[k].size() != ng || out.lam_ug[k].size() != ng) {
      return Status::kInvalidInput;
    }
    for (int i = 0; i < nu; ++i) {
      const double lo = st.lbu[k](i), hi = st.ubu[k](i);
      if (lo > hi || lo == kInfinity || hi == -kInfinity) infeasible = true;
    }
    for (int i = 0; i < ng; ++i) {
      const double lo = st.lg[k](i), hi = st.ug[k](i);
      if (lo > hi || lo == kInfinity || hi == -kInfinity) infeasible = true;
    }
  }
  return infeasible ? Status::kInfeasible : Status::kSolved;
}

}  // namespace mpcue::solver::detail
