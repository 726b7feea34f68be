#pragma once
// What a cueing algorithm that solves optimisation problems reports about its solver, reached
// through CueingAlgorithm::solver_diagnostics() (nullptr for one that solves none, the
// washout): per tick the iterations, status and solve time of its QPs, counts over the run, and
// the last QPs themselves (for --dump-qp). For evaluation and debugging; reading it is
// real-time safe, the dumps made from it are not.

#include <array>
#include <cstdint>

#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/solver/qp_solver.hpp"

namespace mpcue {

/// What one tick of the MPC did.
struct MpcTickStatistics {
  std::array<int, kMpcSubsystems> iterations{};
  std::array<solver::Status, kMpcSubsystems> status{};
  std::array<bool, kMpcSubsystems> fallback{};
  std::array<bool, kMpcSubsystems> relaxed{};  ///< solved only with the state bounds relaxed
  double solve_time_s = 0.0;                   ///< all four QPs and their set-up, wall clock
};

struct MpcCounters {
  std::uint64_t ticks = 0;
  std::uint64_t fallbacks = 0;          ///< subsystem-ticks on the shifted plan or braking
  std::uint64_t braking_fallbacks = 0;  ///< of those, with no previous plan to shift
  /// QPs whose state bounds could not all hold, solved again with them relaxed (MpcCueing).
  std::uint64_t relaxed_solves = 0;
  /// Ticks whose QPs the leg boxes about the last plan made infeasible, solved again about the
  /// last plan re-blocked onto the new stages (MpcCueing on a hexapod; docs/mpc.md).
  std::uint64_t leg_relinearisations = 0;
  /// Ticks planned on a guess of the future, with the guess weights (MpcParameters::
  /// guess_longitudinal ...).
  std::uint64_t guessed_ticks = 0;
  std::uint64_t iteration_limit_hits = 0;  ///< QPs that stopped at the iteration cap
  std::uint64_t time_limit_hits = 0;
  /// Leg constraints (MpcCueing on a hexapod): the linearised leg lengths of each solved plan's
  /// stage ends against their true lengths there (inverse kinematics), m.
  struct LegLinearisation {
    double squared_sum = 0.0;   ///< sum of squared errors over every leg and stage end
    std::uint64_t samples = 0;  ///< legs x stage ends in squared_sum
    double max = 0.0;           ///< largest |error|
  } leg_linearisation;
};

/// The QP a subsystem solved last tick (for --dump-qp): its data, x0, stage data and solution.
struct MpcQpView {
  int stages;  ///< the QP's horizon in stages
  /// The model at the control period (the QP's data holds it discretised at the stage length).
  const MpcSubsystemModel* model;
  const solver::LqProblemData* data;
  const Eigen::VectorXd* x0;
  const solver::StageData* stage;
  const solver::Solution* solution;
  const solver::Info* info;
};

class SolverDiagnostics {
 public:
  virtual ~SolverDiagnostics() = default;
  /// What the last tick's solves did.
  [[nodiscard]] virtual const MpcTickStatistics& last_tick() const noexcept = 0;
  /// Counts since set-up or the last reset.
  [[nodiscard]] virtual const MpcCounters& counters() const noexcept = 0;
  /// The QP subsystem `kind` solved last tick.
  [[nodiscard]] virtual MpcQpView last_qp(MpcSubsystemKind kind) const noexcept = 0;
};

}  // namespace mpcue
