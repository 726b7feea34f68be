#pragma once
// The interface every motion cueing algorithm implements: one tick in, one platform command out.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "mpcue/types.hpp"

namespace mpcue {

/// What the cueing algorithm is asked to reproduce this tick: the pre-processed (scaled,
/// filtered, side-slip-decomposed) specific force and angular velocity at the motion reference
/// point, body axes, SI. The 1 g is removed from f_z (at rest the reference is zero).
struct CueingReference {
  double t = 0.0;
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  /// The simulator is paused: wash out to neutral.
  bool paused = false;
};

/// The reference as one vector (f_x, f_y, f_z, omega_x, omega_y, omega_z), a non-finite entry
/// read as 0: what the predictions of the reference (decay, lap memory, linear guess) start from.
[[nodiscard]] inline Eigen::Matrix<double, 6, 1> finite_channels(
    const CueingReference& r) noexcept {
  Eigen::Matrix<double, 6, 1> v;
  v << r.specific_force, r.angular_velocity;
  for (int i = 0; i < 6; ++i) v(i) = std::isfinite(v(i)) ? v(i) : 0.0;
  return v;
}

/// What a preview of the reference's future is: what will happen (the true future, offline; the
/// lap memory where it previews) or a live guess of it (the linear guess, decay, the vehicle's
/// prediction). The MPC plans a guessed future with its own weights ([mpc.guess.*]).
enum class Foresight : std::uint8_t { kKnown, kGuessed };

class SolverDiagnostics;      // solver_diagnostics.hpp
struct TrackPreviewSettings;  // track_preview.hpp

class CueingAlgorithm {
 public:
  virtual ~CueingAlgorithm() = default;
  /// One control period. Real-time: no allocation, no exceptions, no I/O.
  virtual PlatformCommand step(const CueingReference& reference) noexcept = 0;
  /// Back to neutral with all internal states cleared.
  virtual void reset() noexcept = 0;
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  /// The pre-processed references of the ticks after this one: offline the true future (for an
  /// "oracle" prediction), live the chain's prediction, and which of the two it is. Algorithms
  /// that do not predict ignore it. The span must outlive the next step.
  virtual void preview(std::span<const CueingReference> /*future*/,
                       Foresight /*foresight*/) noexcept {}
  /// The command actually sent this tick (after the final limiter), so that an algorithm with
  /// internal platform states can follow what the platform really does.
  virtual void track_actual(const PlatformCommand& /*command*/) noexcept {}
  /// How many future references the algorithm wants predicted from the vehicle's state by the
  /// pre-processing every tick (0: none), and the decay time of the side-slip transients in that
  /// prediction (Preprocessor::predict). They arrive through preview() before step().
  [[nodiscard]] virtual std::size_t prediction_length() const noexcept { return 0; }
  /// Those references come from the chain's LinearGuess (linear_guess.hpp): as they are, or, with
  /// a track preview, as its live guess wherever the memory has nothing.
  [[nodiscard]] virtual bool wants_linear_guess() const noexcept { return false; }
  /// The decay time of the guess the linear guess blends back to where the side slip is
  /// implausible, s.
  [[nodiscard]] virtual double live_decay_time() const noexcept { return 0.5; }
  [[nodiscard]] virtual double prediction_transient_time() const noexcept { return 0.0; }
  /// The settings of a track preview (lap memory) the algorithm wants its prediction_length()
  /// references from instead (the chain keeps the memory, track_preview.hpp); nullptr: none.
  [[nodiscard]] virtual const TrackPreviewSettings* track_preview_settings() const noexcept {
    return nullptr;
  }
  /// The solver's diagnostics of an algorithm that solves optimisation problems (the MPC), so
  /// that runs and reports need not know the algorithm's type; nullptr for one that solves none
  /// (the washout). Valid as long as the algorithm.
  [[nodiscard]] virtual const SolverDiagnostics* solver_diagnostics() const noexcept {
    return nullptr;
  }
};

}  // namespace mpcue
