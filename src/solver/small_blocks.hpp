#pragma once
// Small dense blocks shared by the solver's cores: fixed-size (or fixed-capacity) Eigen types,
// the inf-norm and the Cholesky inverse of a small SPD matrix.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mpcue::solver::detail {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Storage order Eigen requires for a (max) shape: 1 x n must be row-major, n x 1 column-major.
constexpr int storage(int max_rows, int max_cols) {
  return (max_rows == 1 && max_cols != 1) ? Eigen::RowMajor : Eigen::ColMajor;
}
template <int R, int C, int MR, int MC>
using Mat = Eigen::Matrix<double, R, C, storage(MR, MC), MR, MC>;

// Short copies and fills by plain loops: std::copy_n and std::fill_n on run-time lengths of
// 1-8 doubles become calls to memcpy and memset, which cost more than the data they move.
inline void copy_short(const double* from, Eigen::Index n, double* to) {
  for (Eigen::Index i = 0; i < n; ++i) to[i] = from[i];
}
inline void zero_short(double* to, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) to[i] = 0.0;
}

// out += M v for a square block. With a compile-time even size the inner sum runs as two
// independent chains of half the length: in a recursion carried from stage to stage (the
// Riccati pass) the product's latency, not its count of multiply-adds, is the cost.
template <typename Out, typename M, typename V>
EIGEN_STRONG_INLINE void add_product_split(Out& out, const M& m, const V& v) {
  constexpr int n = M::ColsAtCompileTime;
  if constexpr (n != Eigen::Dynamic && n >= 4 && n % 2 == 0) {
    constexpr int h = n / 2;
    out.noalias() += m.template leftCols<h>().lazyProduct(v.template head<h>()) +
                     m.template rightCols<h>().lazyProduct(v.template tail<h>());
  } else {
    out.noalias() += m.lazyProduct(v);
  }
}

// Scalar loop on purpose: GCC 12 -Warray-bounds misreads Eigen's packet reductions on
// fixed-capacity vectors as out-of-bounds reads.
template <typename V>
double inf_norm(const V& v) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) r = std::max(r, std::abs(v(i)));
  return r;
}

// Cholesky of a small SPD matrix, returning L^{-1} (lower triangular); false if not SPD.
template <typename MU_t>
bool cholesky_inverse(const MU_t& M, MU_t& Linv) {
  const Eigen::Index n = M.rows();
  MU_t L = MU_t::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = M(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    L(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = M(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / ljj;
    }
  }
  // Forward substitution for the inverse of L, column by column.
  Linv.setZero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Linv(j, j) = 1.0 / L(j, j);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double v = 0.0;
      for (Eigen::Index k = j; k < i; ++k) v -= L(i, k) * Linv(k, j);
      Linv(i, j) = v / L(i, i);
    }
  }
  return true;
}

}  // namespace mpcue::solver::detail
