// The shared input check of the solver cores (qp_input_check.hpp).

#include "qp_input_check.hpp"

namespace mpcue::solver::detail {

namespace {

// `count` entries of size n: the shape only, since the entries cannot be resized one by one.
bool sizes(const StageVectors& v, std::size_t count, Eigen::Index n) {
  return v.size() == count && v.entry_size() == n;
}

bool finite(const StageVectors& v) {
  return all_finite(v.data(), static_cast<Eigen::Index>(v.size()) * v.entry_size());
}

}  // namespace

bool qp_sizes_ok(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                 const Solution& out) noexcept {
  const auto [N, nx, nu, nbx, ng] = shape;
  const std::size_t n0 = N, n1 = n0 + 1;
  const bool data = x0.size() == nx && st.p.size() == nx && sizes(st.q, n0, nx) &&
                    sizes(st.r, n0, nu) && sizes(st.lbu, n0, nu) && sizes(st.ubu, n0, nu) &&
                    sizes(st.lbx, n1, nbx) && sizes(st.ubx, n1, nbx) && sizes(st.lg, n0, ng) &&
                    sizes(st.ug, n0, ng);
  return data && sizes(out.x, n1, nx) && sizes(out.u, n0, nu) && sizes(out.pi, n1, nx) &&
         sizes(out.lam_lbu, n0, nu) && sizes(out.lam_ubu, n0, nu) && sizes(out.lam_lbx, n1, nbx) &&
         sizes(out.lam_ubx, n1, nbx) && sizes(out.lam_lg, n0, ng) && sizes(out.lam_ug, n0, ng);
}

Status check_qp_input(const QpShape& shape, const Eigen::VectorXd& x0, const StageData& st,
                      const Solution& out) noexcept {
  if (!qp_sizes_ok(shape, x0, st, out)) return Status::kInvalidInput;
  if (!all_finite(x0.data(), x0.size()) || !all_finite(st.p.data(), st.p.size()) || !finite(st.q) ||
      !finite(st.r)) {
    return Status::kInvalidInput;
  }
  // Whole runs: u and the general rows over k = 0..N-1, the state bounds over k = 1..N.
  [[maybe_unused]] const auto [N, nx, nu, nbx, ng] = shape;
  BoundPairs pairs;
  pairs.add(st.lbu.data(), st.ubu.data(), static_cast<Eigen::Index>(N) * nu);
  pairs.add(st.lg.data(), st.ug.data(), static_cast<Eigen::Index>(N) * ng);
  pairs.add(st.lbx.data() + nbx, st.ubx.data() + nbx, static_cast<Eigen::Index>(N) * nbx);
  pairs.add_ignored(st.lbx.data(), st.ubx.data(), nbx);
  return pairs.status();
}

}  // namespace mpcue::solver::detail
