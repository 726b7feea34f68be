#pragma once
// The linear guess: the reference over the horizon without a lap memory, as the least-squares
// predictor (fitted on the corpus's training drives, side-slip pre-processing) from what the
// chain knows now: the reference's recent history, the speed, the yaw rate and the side-slip
// terms the pre-processing cues (docs/mpc.md, "The linear guess"). It is the MPC's live guess
// (`[mpc] live_guess = "linear"`): with `prediction = "linear"` everywhere, with `"track"`
// wherever the lap memory has nothing.

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/cueing/preprocessing.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

class LinearGuess {
 public:
  /// History the guess reads, s: the reference now and this long ago.
  static constexpr std::array<double, 4> kLags{0.0, 0.1, 0.3, 0.6};
  /// Lead times with coefficients: node k at (k + 1) kNodeStep s; linear in between, from the
  /// reference now at lead 0; beyond the last node, the last node's guess.
  static constexpr double kNodeStep = 0.05;
  static constexpr int kNodes = 60;
  /// Per channel and node, the coefficients of: the channel's reference at kLags, the speed v_x
  /// times it, and the washed-out (kWashoutTime) v_x r, yaw rate r, cued v_y'* and beta'*
  /// (PlausibleSideSlip), v_x, v_x^2, |v_x r| and |r|. Mirrored driving (left for right)
  /// mirrors the guess: the lateral channels (f_y, omega_x, omega_z) use only the first nine,
  /// the others none of v_x r, r, v_y'* and beta'*. No constant: at rest the guess is zero.
  static constexpr int kFeatures = 13;
  /// s: the vehicle's signals enter through a first-order high-pass, so that a sustained state
  /// (a long steady turn, a cruise) is not anticipated to end forever: its guess returns to the
  /// reference's own (chosen on the corpus's training drives, docs/mpc.md).
  static constexpr double kWashoutTime = 10.0;
  static constexpr int kContext = 8;

  /// Set-up (allocates the history); throws std::invalid_argument for a sample time or decay
  /// time not > 0. Where the pre-processing finds the side slip implausible the guess blends
  /// back, with PlausibleSideSlip::weight, to the reference decaying with `decay_time`.
  LinearGuess(double sample_time, double decay_time);

  /// One control period: the pre-processed reference, the validated vehicle sample (its v_x and
  /// yaw rate) and what the side-slip pre-processing cued of v_y' and beta' this tick.
  /// Real-time: no allocation, no exceptions.
  void observe(const CueingReference& reference, const VehicleSample& vehicle,
               const PlausibleSideSlip& cued) noexcept;
  /// The reference of the ticks after the last observed one: future[k] at t + (k + 1) T.
  void predict(std::span<CueingReference> future) const noexcept;
  /// Forgets the history (a new drive).
  void reset() noexcept;

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  [[nodiscard]] const Vector6& ago(int samples) const noexcept;

  double sample_time_;
  double decay_time_;
  double washout_;  // the high-pass's pole, kWashoutTime / (kWashoutTime + T)
  std::array<int, kLags.size()> lag_samples_{};
  std::vector<Vector6> history_;  // ring of the last lag_samples_.back() + 1 references
  std::size_t newest_ = 0;
  std::size_t observed_ = 0;
  double speed_ = 0.0;
  std::array<double, kContext> last_raw_{};  // the context's inputs, last tick
  std::array<double, kContext> context_{};   // washed out, in feature order
  double plausible_ = 1.0;
  bool paused_ = false;
  double t_ = 0.0;
};

}  // namespace mpcue
