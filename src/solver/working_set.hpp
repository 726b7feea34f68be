#pragma once
// The working set of the dual active-set method and the Cholesky factor of its block of the
// constraint Gram matrix, G_WW = L L' (docs/solver.md, "Dual active set"). A constraint joins by
// appending a row to L (O(q^2)), leaves by deleting its row and restoring the triangle with
// Givens rotations (O(q^2)): the factor is never recomputed. Sized once at set-up (capacity: the
// number of decision variables, the most linearly independent rows there can be); no member
// allocates after that.

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace mpcue::solver::detail {

class WorkingSet {
 public:
  WorkingSet() = default;
  WorkingSet(int rows, int capacity)
      : L_(decltype(L_)::Zero(capacity, capacity)),
        row_(static_cast<std::size_t>(capacity), -1),
        side_(static_cast<std::size_t>(capacity), 0),
        position_(static_cast<std::size_t>(rows), -1),
        capacity_(capacity) {}

  [[nodiscard]] int size() const { return q_; }
  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] bool full() const { return q_ >= capacity_; }
  /// Constraint row at working-set position p, and its side (+1 lower bound, -1 upper bound).
  [[nodiscard]] int row(int p) const { return row_[static_cast<std::size_t>(p)]; }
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
    double z = gj[j];
    for (int i = 0; i < q_; ++i) {
      l[i] = (gj[row(i)] - dot_row(i, l)) / L_(i, i);
      z -= l[i] * l[i];
    }
    return z;
  }
  /// Appends row j (side s) with l = L^{-1} G_{W,j} and z from project(); z must be > 0.
  void append(int j, int s, const double* l, double z) {
    for (int k = 0; k < q_; ++k) L_(q_, k) = l[k];
    L_(q_, q_) = std::sqrt(z);
    row_[static_cast<std::size_t>(q_)] = j;
    side_[static_cast<std::size_t>(q_)] = s;
    position_[static_cast<std::size_t>(j)] = q_;
    ++q_;
  }

  /// Removes position p: deletes row p of L, then rotates columns (c, c+1), c = p..q-2, to zero
  /// the one entry above the diagonal each later row gained.
  void remove(int p) {
    position_[static_cast<std::size_t>(row(p))] = -1;
    for (int i = p; i + 1 < q_; ++i) {
      for (int k = 0; k <= i + 1; ++k) L_(i, k) = L_(i + 1, k);
      row_[static_cast<std::size_t>(i)] = row_[static_cast<std::size_t>(i) + 1];
      side_[static_cast<std::size_t>(i)] = side_[static_cast<std::size_t>(i) + 1];
      position_[static_cast<std::size_t>(row(i))] = i;
    }
    --q_;
    for (int c = p; c < q_; ++c) {
      const double a = L_(c, c), b = L_(c, c + 1);
      const double h = std::hypot(a, b);
      if (h == 0.0) continue;
      const double cs = a / h, sn = b / h;
      for (int i = c; i < q_; ++i) {
        const double x = L_(i, c), y = L_(i, c + 1);
        L_(i, c) = cs * x + sn * y;
        L_(i, c + 1) = -sn * x + cs * y;
      }
      L_(c, c + 1) = 0.0;
    }
    for (int i = 0; i < q_; ++i) L_(i, q_) = 0.0;
  }

  /// y = L^{-T} l (back substitution): with l = L^{-1} b this completes y = G_WW^{-1} b.
  /// By rows of L from the last (L' y = l column by column): each step subtracts a solved y_i
  /// times row i from the entries still open, a contiguous, vectorised update.
  void back_substitute(const double* l, double* y) const {
    Eigen::Map<Eigen::VectorXd> open(y, q_);
    open = Eigen::Map<const Eigen::VectorXd>(l, q_);
    for (int i = q_ - 1; i >= 0; --i) {
      y[i] /= L_(i, i);
      open.head(i).noalias() -= y[i] * L_.row(i).head(i).transpose();
    }
  }
  /// l = L^{-1} b for a right-hand side b indexed by working-set position.
  void forward_substitute(const double* b, double* l) const {
    for (int i = 0; i < q_; ++i) l[i] = (b[i] - dot_row(i, l)) / L_(i, i);
  }

 private:
  // Row i of L left of the diagonal times l[0..i): Eigen's vectorised dot product.
  [[nodiscard]] double dot_row(int i, const double* l) const {
    return L_.row(i).head(i).dot(Eigen::Map<const Eigen::RowVectorXd>(l, i));
  }
  // Lower triangular, leading q_ x q_ block in use; row-major: the substitutions run along rows.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> L_;
  std::vector<int> row_, side_, position_;
  int q_ = 0;
  int capacity_ = 0;
};

}  // namespace mpcue::solver::detail
