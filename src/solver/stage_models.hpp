#pragma once
// The block types of one (NX, NU) shape and the stage models in that form, shared by both solver
// cores: each distinct stage model (one if the problem is time-invariant) once, stage k's by
// at(k), and the objective of a trajectory evaluated from them.

#include <vector>

#include "mpcue/solver/qp_problem.hpp"
#include "small_blocks.hpp"

namespace mpcue::solver::detail {

// Compile-time sizes for the MCA shapes, Eigen::Dynamic (with the fixed capacities kMaxStates /
// kMaxInputs) for everything else. Every shape has capacity kMaxGeneralConstraints for the
// general rows.
template <int NX, int NU>
struct Blocks {
  static constexpr bool kFixed = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  static constexpr int MX = NX == Eigen::Dynamic ? kMaxStates : NX;
  static constexpr int MU = NU == Eigen::Dynamic ? kMaxInputs : NU;
  static constexpr int NZ = kFixed ? NX + NU : Eigen::Dynamic;
  static constexpr int MZ = MX + MU;
  static constexpr int MG = kMaxGeneralConstraints;
  using VecX = Mat<NX, 1, MX, 1>;
  using VecU = Mat<NU, 1, MU, 1>;
  using VecG = Mat<Eigen::Dynamic, 1, MG, 1>;
  using MatXX = Mat<NX, NX, MX, MX>;
  using MatXU = Mat<NX, NU, MX, MU>;
  using MatUX = Mat<NU, NX, MU, MX>;
  using MatUU = Mat<NU, NU, MU, MU>;
  using MatXZ = Mat<NX, NZ, MX, MZ>;
  using MatZZ = Mat<NZ, NZ, MZ, MZ>;
  using MatZX = Mat<NZ, NX, MZ, MX>;
  using MatGX = Mat<Eigen::Dynamic, NX, MG, MX>;
  using MatGU = Mat<Eigen::Dynamic, NU, MG, MU>;
};

template <int NX, int NU>
class StageModels {
 public:
  using Bk = Blocks<NX, NU>;
  // One stage's dynamics and cost in fixed-size (or fixed-capacity) form.
  struct Model {
    typename Bk::MatXX A, Q;
    typename Bk::MatXU B, S;
    typename Bk::MatUX St;  // S'
    typename Bk::MatUU R;
    typename Bk::MatXZ BA;  // [B A]
    // Explicit column-major transposes: Eigen's coefficient-based products vectorise along the
    // columns of the left factor, so A'v, B'v and [B A]'M are cheaper with A', B', [B A]' stored.
    typename Bk::MatXX At;
    typename Bk::MatUX Bt;
    typename Bk::MatZX BAt;
    typename Bk::MatZZ Hcost;  // [R S'; S Q]
  };

  StageModels() = default;
  StageModels(const LqProblemData& d, int horizon) {
    // Built in place: a Model of the generic core has the full capacities (about 35 KiB),
    // too much for a temporary on the stack.
    if (d.time_varying()) {
      models_.resize(d.stage_models.size());
      for (std::size_t i = 0; i < models_.size(); ++i) fill(d.stage_models[i], models_[i]);
      model_of_ = d.stage_model;
    } else {
      models_.resize(1);
      fill({d.A, d.B, d.Q, d.S, d.R}, models_[0]);
      model_of_.assign(static_cast<std::size_t>(horizon), 0);
    }
  }

  [[nodiscard]] const Model& at(int k) const {
    return models_[static_cast<std::size_t>(model_of_[static_cast<std::size_t>(k)])];
  }

  /// sum_k [1/2 x'Qx + x'Su + 1/2 u'Ru + q'x + r'u] + 1/2 x_N'P x_N + p'x_N, allocation-free.
  /// The stage-wise arguments are StageData's StageVectors or the core's std::vectors of
  /// fixed-size copies: anything indexed by stage whose entries are vectors.
  template <typename CQ, typename CR, typename VP, typename CX, typename CU>
  [[nodiscard]] double objective(const typename Bk::MatXX& P, const CQ& q, const CR& r, const VP& p,
                                 const CX& x, const CU& u) const {
    // The linear terms by a scalar loop: Eigen's vectorised dot product of a heap vector peels
    // according to its address, which with AVX (32-byte packets, 16-byte heap alignment) would
    // make the objective of identical problems differ in the last bits.
    auto dot = [](const auto& a, const auto& b) {
      double v = 0.0;
      for (Eigen::Index i = 0; i < a.size(); ++i) v += a(i) * b(i);
      return v;
    };
    const int N = static_cast<int>(u.size());
    double J = 0.0;
    for (int k = 0; k < N; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const Model& sm = at(k);
      J += 0.5 * x[ku].dot(sm.Q.lazyProduct(x[ku])) + x[ku].dot(sm.S.lazyProduct(u[ku])) +
           0.5 * u[ku].dot(sm.R.lazyProduct(u[ku])) + dot(q[ku], x[ku]) + dot(r[ku], u[ku]);
    }
    const auto uN = static_cast<std::size_t>(N);
    J += 0.5 * x[uN].dot(P.lazyProduct(x[uN])) + dot(p, x[uN]);
    return J;
  }

 private:
  static void fill(const LqStageModel& sm, Model& m) {
    const auto nx = sm.A.rows(), nu = sm.B.cols();
    m.A = sm.A;
    m.Q = sm.Q;
    m.B = sm.B;
    m.S = sm.S;
    m.St = sm.S.transpose();
    m.R = sm.R;
    m.BA.resize(nx, nu + nx);
    m.BA.leftCols(nu) = sm.B;
    m.BA.rightCols(nx) = sm.A;
    m.At = sm.A.transpose();
    m.Bt = sm.B.transpose();
    m.BAt = m.BA.transpose();
    m.Hcost.resize(nu + nx, nu + nx);
    m.Hcost.topLeftCorner(nu, nu) = sm.R;
    m.Hcost.topRightCorner(nu, nx) = sm.S.transpose();
    m.Hcost.bottomLeftCorner(nx, nu) = sm.S;
    m.Hcost.bottomRightCorner(nx, nx) = sm.Q;
  }

  std::vector<Model> models_;
  std::vector<int> model_of_;
};

}  // namespace mpcue::solver::detail
