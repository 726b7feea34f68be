#pragma once
// The working set of the dual active-set method and the Cholesky factor of its block of the
// constraint Gram matrix, G_WW = L L' (docs/solver.md, "Dual active set"). A constraint joins by
// appending a row to L (O(q^2)), leaves by deleting its row and restoring the triangle with
// Givens rotations (O(q^2)); a whole set is factorised at once by a blocked right-looking
// Cholesky (factorise(), O(q^3/3) in rank-4 updates), as the warm start does after a shift.
// Sized once at set-up (capacity: the number of decision variables, the most linearly
// independent rows there can be); no member allocates after that.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace mpcue::solver::detail {

class WorkingSet {
 public:
  WorkingSet() = default;
  WorkingSet(int rows, int capacity)
      : L_(Eigen::MatrixXd::Zero(capacity, capacity)),
        inv_diag_(Eigen::VectorXd::Zero(capacity)),
        row_(static_cast<std::size_t>(capacity), -1),
        side_(static_cast<std::size_t>(capacity), 0),
        position_(static_cast<std::size_t>(rows), -1),
        capacity_(capacity) {}

  [[nodiscard]] int size() const { return q_; }
  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] bool full() const { return q_ >= capacity_; }
  /// Constraint row at working-set position p, and its side (+1 lower bound, -1 upper bound).
  [[nodiscard]] int row(int p) const { return row_[static_cast<std::size_t>(p)]; }
  /// The rows at positions 0..size()-1, back to back.
  [[nodiscard]] const int* rows() const { return row_.data(); }
  [[nodiscard]] int side(int p) const { return side_[static_cast<std::size_t>(p)]; }
  /// Working-set position of a constraint row, -1 if it is not in the set.
  [[nodiscard]] int position(int r) const { return position_[static_cast<std::size_t>(r)]; }

  void clear() {
    for (int p = 0; p < q_; ++p) position_[static_cast<std::size_t>(row(p))] = -1;
    q_ = 0;
  }

  /// l = L^{-1} G_{W,j} for the Gram column `gj` of a candidate row j (forward substitution);
  /// returns z = G_jj - l'l, the candidate's Gram entry left after projecting out the working
  /// set (<= 0 up to round-off if it depends linearly on the set).
  double project(const double* gj, int j, double* l) const {
    for (int i = 0; i < q_; ++i) l[i] = gj[row(i)];
    solve_lower(l);
    return gj[j] - Eigen::Map<const Eigen::VectorXd>(l, q_).squaredNorm();
  }
  /// Appends row j (side s) with l = L^{-1} G_{W,j} and z from project(); z must be > 0.
  void append(int j, int s, const double* l, double z) {
    for (int k = 0; k < q_; ++k) L_(q_, k) = l[k];
    L_(q_, q_) = std::sqrt(z);
    inv_diag_(q_) = 1.0 / L_(q_, q_);
    set(q_, j, s);
    ++q_;
  }

  /// Replaces the set by `count` rows (sides `sides`) and factorises their block of the Gram
  /// matrix `gram` afresh. False, with the set empty, if a pivot is at most `dependent` times its
  /// row's Gram entry (the row depends linearly on the ones before it: append() row by row,
  /// skipping it, is the way on) or count exceeds the capacity.
  bool factorise(const Eigen::MatrixXd& gram, const int* rows, const int* sides, int count,
                 double dependent) {
    clear();
    if (count > capacity_) return false;
    for (int k = 0; k < count; ++k) {  // the lower triangle, column by column
      const double* g = gram.col(rows[k]).data();
      for (int i = k; i < count; ++i) L_(i, k) = g[rows[i]];
    }
    // Right-looking: factorise a panel of 4 columns, then take its rank-4 product from the
    // trailing triangle, one contiguous column at a time (no reductions, 4 multiply-adds per
    // entry loaded: several times the row-by-row append's speed on a set of 50-100 rows).
    constexpr int kPanel = 4;
    for (int k0 = 0; k0 < count; k0 += kPanel) {
      const int b = std::min(kPanel, count - k0);
      for (int c = k0; c < k0 + b; ++c) {
        const double d = L_(c, c);
        if (!(d > dependent * gram(rows[c], rows[c]))) return false;
        const double s = std::sqrt(d);
        L_(c, c) = s;
        inv_diag_(c) = 1.0 / s;
        L_.col(c).segment(c + 1, count - c - 1) *= inv_diag_(c);
        for (int j = c + 1; j < k0 + b; ++j)
          L_.col(j).segment(j, count - j) -= L_(j, c) * L_.col(c).segment(j, count - j);
      }
      const int r0 = k0 + b;  // b < kPanel only for the last panel: nothing trails it
      for (int col = r0; col < count; ++col) {
        const Eigen::Matrix<double, kPanel, 1> lc = L_.block<1, kPanel>(col, k0).transpose();
        L_.col(col).segment(col, count - col).noalias() -=
            L_.block(col, k0, count - col, kPanel) * lc;
      }
    }
    for (int p = 0; p < count; ++p) set(p, rows[p], sides[p]);
    q_ = count;
    return true;
  }

  /// Removes position p: deletes row p of L, then rotates columns (c, c+1), c = p..q-2, to zero
  /// the one entry above the diagonal each later row gained.
  ///
  /// With `l` = L^{-1} b for a right-hand side b by position (q entries), rotates it along:
  /// its first q-1 entries are then L^{-1} b for the smaller set (b without entry p), its last
  /// the part of b the removal lost (l'l is unchanged), so no new forward substitution.
  void remove(int p, double* l = nullptr) {
    position_[static_cast<std::size_t>(row(p))] = -1;
    for (int i = p; i + 1 < q_; ++i) set(i, row(i + 1), side(i + 1));
    // Column k keeps rows max(p + 1, k)..q-1, one up (contiguous in the column).
    for (int k = 0; k < q_; ++k) {
      const int from = std::max(p + 1, k);
      double* col = L_.col(k).data();
      std::copy(col + from, col + q_, col + from - 1);
    }
    --q_;
    for (int c = p; c < q_; ++c) {
      const double a = L_(c, c), b = L_(c, c + 1);
      // Not std::hypot (a tenth of a drop's cost): the entries are a Cholesky factor's, of the
      // order of the Gram entries' square roots, far from overflow.
      const double h = std::sqrt(a * a + b * b);
      if (h == 0.0) continue;
      const double cs = a / h, sn = b / h;
      auto x = L_.col(c).segment(c, q_ - c);
      auto y = L_.col(c + 1).segment(c, q_ - c);
      for (int i = 0; i < q_ - c; ++i) {
        const double xi = x(i), yi = y(i);
        x(i) = cs * xi + sn * yi;
        y(i) = -sn * xi + cs * yi;
      }
      L_(c, c + 1) = 0.0;
      if (l != nullptr) {
        const double lc = l[c], ln = l[c + 1];
        l[c] = cs * lc + sn * ln;
        l[c + 1] = -sn * lc + cs * ln;
      }
    }
    for (int c = p; c < q_; ++c) inv_diag_(c) = 1.0 / L_(c, c);
    L_.col(q_).head(q_).setZero();
  }

  /// y = L^{-T} l (back substitution): with l = L^{-1} b this completes y = G_WW^{-1} b.
  /// By rows of L from the last (L' y = l column by column): each solved y_i times row i is
  /// taken from the entries still open. Row i is strided here, but the chain from one y_i to the
  /// next is one multiply-add, where the dot-product form (down column i, contiguous) waits on a
  /// whole reduction per step: measured 3x faster on the 20-30 rows of the MCA's short horizons,
  /// as fast at 90.
  void back_substitute(const double* l, double* y) const {
    Eigen::Map<Eigen::VectorXd> open(y, q_);
    open = Eigen::Map<const Eigen::VectorXd>(l, q_);
    for (int i = q_ - 1; i >= 0; --i) {
      y[i] *= inv_diag_(i);
      open.head(i).noalias() -= y[i] * L_.row(i).head(i).transpose();
    }
  }
  /// l = L^{-1} b for a right-hand side b indexed by working-set position.
  void forward_substitute(const double* b, double* l) const {
    for (int i = 0; i < q_; ++i) l[i] = b[i];
    solve_lower(l);
  }

 private:
  void set(int p, int r, int s) {
    row_[static_cast<std::size_t>(p)] = r;
    side_[static_cast<std::size_t>(p)] = s;
    position_[static_cast<std::size_t>(r)] = p;
  }
  // l := L^{-1} l in place, by columns: each solved l_i is taken from the entries below it, a
  // contiguous, vectorised update.
  void solve_lower(double* l) const {
    Eigen::Map<Eigen::VectorXd> v(l, q_);
    for (int i = 0; i < q_; ++i) {
      l[i] *= inv_diag_(i);
      const int tail = q_ - i - 1;
      v.segment(i + 1, tail).noalias() -= l[i] * L_.col(i).segment(i + 1, tail);
    }
  }
  // Lower triangular, leading q_ x q_ block in use; column-major: the substitutions, the
  // rotations and the factorisation's updates all run down columns.
  Eigen::MatrixXd L_;
  // 1 / L_ii: the substitutions are chains of dependent steps, and a product is shorter on
  // that chain than a division.
  Eigen::VectorXd inv_diag_;
  std::vector<int> row_, side_, position_;
  int q_ = 0;
  int capacity_ = 0;
};

}  // namespace mpcue::solver::detail
