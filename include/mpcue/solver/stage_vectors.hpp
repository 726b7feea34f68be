#pragma once
// The per-stage vectors of the QP's data and solution (StageData, Solution): `size()` entries of
// `entry_size()` doubles each, stored back to back in one allocation. Entry k is a view of its
// slice (an Eigen::Map), read and written like a vector of that size but never resized.
//
// Why one run instead of a std::vector of Eigen vectors: a solver copies the bounds and linear
// terms into its own layout and writes the solution back on every solve. From one run that is a
// few vectorised copies; from one heap vector per stage it was scattered short copies, and the
// size check of every entry alone cost as much as a Riccati pass on the MCA's short horizons
// (docs/solver.md, "Data layout"). With the shape held once, the size check is O(1).

#include <Eigen/Dense>
#include <cstddef>
#include <iterator>
#include <type_traits>

namespace mpcue::solver {

class StageVectors {
 public:
  using Entry = Eigen::Map<Eigen::VectorXd>;
  using ConstEntry = Eigen::Map<const Eigen::VectorXd>;

  StageVectors() = default;
  /// `count` entries of `entry_size` doubles, every value `value`.
  StageVectors(Eigen::Index count, Eigen::Index entry_size, double value = 0.0)
      : count_(count),
        entry_size_(entry_size),
        values_(Eigen::VectorXd::Constant(count * entry_size, value)) {}
  /// `count` copies of `entry`.
  static StageVectors repeat(Eigen::Index count, const Eigen::VectorXd& entry) {
    StageVectors v(count, entry.size());
    for (Eigen::Index k = 0; k < count; ++k) v[k] = entry;
    return v;
  }

  /// The number of entries (as std::vector::size()).
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(count_); }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  /// The size of every entry.
  [[nodiscard]] Eigen::Index entry_size() const { return entry_size_; }

  template <typename I>
  [[nodiscard]] Entry operator[](I k) {
    static_assert(std::is_integral_v<I>, "StageVectors: integral index");
    return {values_.data() + static_cast<Eigen::Index>(k) * entry_size_, entry_size_};
  }
  template <typename I>
  [[nodiscard]] ConstEntry operator[](I k) const {
    static_assert(std::is_integral_v<I>, "StageVectors: integral index");
    return {values_.data() + static_cast<Eigen::Index>(k) * entry_size_, entry_size_};
  }
  [[nodiscard]] Entry front() { return (*this)[0]; }
  [[nodiscard]] ConstEntry front() const { return (*this)[0]; }
  [[nodiscard]] Entry back() { return (*this)[count_ - 1]; }
  [[nodiscard]] ConstEntry back() const { return (*this)[count_ - 1]; }

  /// All entries as one vector of size() * entry_size() values, entry by entry.
  [[nodiscard]] Eigen::Map<Eigen::VectorXd> flat() { return {values_.data(), values_.size()}; }
  [[nodiscard]] Eigen::Map<const Eigen::VectorXd> flat() const {
    return {values_.data(), values_.size()};
  }
  [[nodiscard]] double* data() { return values_.data(); }
  [[nodiscard]] const double* data() const { return values_.data(); }

  /// Every value of every entry.
  void set_constant(double value) { values_.setConstant(value); }
  void set_zero() { values_.setZero(); }

  void swap(StageVectors& other) noexcept {
    std::swap(count_, other.count_);
    std::swap(entry_size_, other.entry_size_);
    values_.swap(other.values_);
  }

  /// Entry by entry, for range-based loops.
  template <bool Const>
  class Iterator {
   public:
    using Owner = std::conditional_t<Const, const StageVectors, StageVectors>;
    using iterator_category = std::forward_iterator_tag;
    using value_type = std::conditional_t<Const, ConstEntry, Entry>;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = value_type;
    Iterator(Owner* owner, Eigen::Index k) : owner_(owner), k_(k) {}
    value_type operator*() const { return (*owner_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator==(const Iterator& o) const { return k_ == o.k_; }
    bool operator!=(const Iterator& o) const { return k_ != o.k_; }

   private:
    Owner* owner_;
    Eigen::Index k_;
  };
  [[nodiscard]] Iterator<false> begin() { return {this, 0}; }
  [[nodiscard]] Iterator<false> end() { return {this, count_}; }
  [[nodiscard]] Iterator<true> begin() const { return {this, 0}; }
  [[nodiscard]] Iterator<true> end() const { return {this, count_}; }

 private:
  Eigen::Index count_ = 0, entry_size_ = 0;
  Eigen::VectorXd values_;
};

}  // namespace mpcue::solver
