// The shared input check of the solver cores (qp_input_check.hpp).

#include "qp_input_check.hpp"

namespace mpcue::solver::detail {

namespace {

// `count` entries, each of size n. Unrolled by four: the sizes sit 16 bytes apart, one load and
// one compare each.
bool sizes(const std::vector<Eigen::VectorXd>& v, std::size_t count, Eigen::Index n) {
  if (v.size() != count) return false;
  Eigen::Index bad = 0;
  std::size_t k = 0;
  for (; k + 4 <= count; k += 4) {
    bad |=
        (v[k].size() ^ n) | (v[k + 1].size() ^ n) | (v[k + 2].size() ^ n) | (v[k + 3].size() ^ n);
  }
  for (; k < count; ++k) bad |= v[k].size() ^ n;
  return bad == 0;
}

bool finite(const std::vector<Eigen::VectorXd>& v) {
  bool ok = true;
  for (const Eigen::VectorXd& e : v) ok &= all_finite(e.data(), e.size());
  return ok;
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
  BoundPairs pairs;
  for (int k = 0; k < shape.N; ++k) {
    pairs.add(st.lbu[k].data(), st.ubu[k].data(), shape.nu);
    pairs.add(st.lg[k].data(), st.ug[k].data(), shape.ng);
    pairs.add(st.lbx[k + 1].data(), st.ubx[k + 1].data(), shape.nbx);
  }
  pairs.add_ignored(st.lbx[0].data(), st.ubx[0].data(), shape.nbx);
  return pairs.status();
}

}  // namespace mpcue::solver::detail
