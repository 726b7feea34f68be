#pragma once
// Classical washout (docs/design.md §3.5, Reid & Nahon structure), done correctly:
//  - translation: third-order high-pass then double integration, realised as ONE strictly proper
//    transfer function from specific force to position, X/F = s / ((s^2 + 2 zeta w s + w^2)(s +
//    w_b)), discretised exactly (ZOH). It has no pole at the origin, so a sustained step of
//    specific force leaves no residual offset (a high-pass discretised on its own and then
//    integrated twice drifts);
//  - tilt coordination: second-order low-pass of the sustained specific force, turned into a tilt
//    angle (f_x = -g sin(theta), f_y = g sin(phi) cos(theta)), with tilt-rate (~3 deg/s, below the
//    perception threshold) and tilt-acceleration limits;
//  - rotation: high-pass of the angular rate integrated to an angle, again as one transfer function
//    A/Omega = HP(s)/s / (tau s + 1) with no pole at the origin;
//  - roll and pitch (tilt plus rotational channel) then follow their sum through a rate- and
//    acceleration-limited tracker, so the whole roll and pitch rate stays below the tilt-rate
//    threshold, the same bound the MPC keeps (mpc.max_tilt_rate).
// Signs (docs/design.md §2): a sustained f_x > 0 is cued nose up (theta < 0); f_y > 0 by phi > 0.

#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/signals/lti.hpp"

namespace mpcue {

struct WashoutParameters {
  /// One translational channel: gain, then s^2/(s^2+2 zeta w s+w^2) * s/(s+w_b) (rad/s).
  struct Translation {
    double gain = 1.0;
    double omega_n = 2.5;
    double zeta = 1.0;
    double omega_b = 0.5;
  };
  /// One rotational channel: gain, then s^2/(s^2 + 2 zeta w s + w^2) (rad/s), smoothed by
  /// 1/(tau s + 1) so that the angular rate is continuous and the angular acceleration bounded
  /// (a rate that jumps at every sample is no command a platform can follow).
  struct Rotation {
    double gain = 1.0;
    double omega_n = 1.0;
    double zeta = 1.0;
    double smoothing_time = 0.02;  ///< tau, s
  };
  /// Tilt coordination: gain, low-pass w^2/(s^2 + 2 zeta w s + w^2), limits. max_rate and
  /// max_acceleration bound the tilt and also the whole roll and pitch motion (tilt plus
  /// rotational channel), as mpc.max_tilt_rate bounds the MPC's.
  struct Tilt {
    double longitudinal_gain = 0.6;  ///< on f_x -> pitch
    /// On f_y -> roll. Half: with the side-slip reference and the whole roll rate held to
    /// 3 deg/s it improves f_y tracking on the corpus training drives (docs/washout.md).
    double lateral_gain = 0.5;
    double omega_n = 3.0;
    double zeta = 1.0;
    double max_angle = 0.2;          ///< rad
    double max_rate = 0.0523598776;  ///< rad/s (3 deg/s, = MpcParameters::max_tilt_rate)
    double max_acceleration = 0.5;   ///< rad/s^2
  };
  // Shipped tuning, a fair baseline: the best tracking on the corpus TRAINING drives that stays
  // inside the generic-mid limits without the final limiter there and on the scenarios and the
  // forza lap; `nice -n 19 /usr/bin/python3 tools/tune_washout.py build/mpcue` (docs/washout.md).
  Translation surge{.gain = 0.1, .omega_n = 2.0, .zeta = 1.0, .omega_b = 0.5};
  Translation sway{.gain = 0.3, .omega_n = 2.5, .zeta = 1.0, .omega_b = 0.5};
  Translation heave{.gain = 0.5, .omega_n = 4.0, .zeta = 1.0, .omega_b = 1.0};
  Rotation roll, pitch;
  Rotation yaw{.gain = 0.1, .omega_n = 0.6, .zeta = 1.0, .smoothing_time = 0.02};
  Tilt tilt;
};

/// Real-time classical washout: no allocation, no exceptions in step().
class ClassicalWashout final : public CueingAlgorithm {
 public:
  ClassicalWashout(const WashoutParameters& parameters, double sample_time);
  PlatformCommand step(const CueingReference& reference) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] std::string_view name() const noexcept override { return "washout"; }
  [[nodiscard]] const WashoutParameters& parameters() const noexcept { return parameters_; }

  /// The transfer functions it realises (for tests and documentation).
  [[nodiscard]] static TransferFunction translation_to_position(
      const WashoutParameters::Translation& t);
  [[nodiscard]] static TransferFunction rotation_to_angle(const WashoutParameters::Rotation& r);

 private:
  /// Second-order limited tracker: follows a target angle (moving at target_rate) with
  /// |angle| <= max_angle, |rate| <= max_rate, |acceleration| <= max_acceleration.
  struct LimitedTracker {
    double angle = 0.0, rate = 0.0, acceleration = 0.0;
    void step(double target, double target_rate, double max_angle,
              const WashoutParameters::Tilt& limits, double dt) noexcept;
  };

  WashoutParameters parameters_;
  double sample_time_;
  DiscreteLti translation_[3];      // outputs: position, velocity, acceleration
  DiscreteLti rotation_[3];         // outputs: angle, rate, acceleration
  DiscreteLti tilt_low_pass_[2];    // x, y sustained specific force
  LimitedTracker tilt_[2];          // pitch (from f_x), roll (from f_y)
  LimitedTracker rate_limited_[2];  // roll, pitch: tilt plus rotational channel
};

}  // namespace mpcue
