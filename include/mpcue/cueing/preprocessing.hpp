#pragma once
// Pre-processing (docs/design.md §3.2, paper eqs. 12-14 and Table 1): turns a validated vehicle
// sample into the reference the cueing algorithm tracks, by scaling and filtering, and, with the
// side-slip feature, by splitting the lateral acceleration and the yaw rate into their side-slip
// parts; or, in the perceived unscaled vehicle mode, hands the vehicle's own motion on unchanged.

#include <span>
#include <string_view>

#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/signals/filters.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// kBaseline, kSideSlip: the paper's Table 1 (scaled and high-passed; eq. 14 for side slip).
/// kVehicle: the perceived unscaled vehicle. The reference is the vehicle's specific force (1 g
/// removed from z) and angular velocity as they are, no gain, no filter, so the sustained force
/// of a long corner stays in it; only the cueing algorithm (the MPC's optimisation, inside the
/// workspace) decides what it cannot follow. The channel shapings and side-slip keys do not apply.
enum class PreprocessingMode { kBaseline, kSideSlip, kVehicle };
[[nodiscard]] std::string_view to_string(PreprocessingMode mode) noexcept;
/// "baseline", "side-slip" or "vehicle"; throws std::invalid_argument otherwise.
[[nodiscard]] PreprocessingMode preprocessing_mode_from_string(std::string_view name);

/// The side-slip decomposition of one sample, computed algebraically (no differentiation).
struct SideSlipSignals {
  double centrifugal_acceleration = 0.0;     ///< v_x r, m/s^2 (eq. 12)
  double direct_lateral_acceleration = 0.0;  ///< v_y' = a_y - v_x r, m/s^2 (eq. 12)
  double side_slip_angle = 0.0;              ///< beta = atan2(v_y, v_x), rad
  double side_slip_rate = 0.0;  ///< beta' = (v_x v_y' - v_y v_x') / (v_x^2 + v_y^2), rad/s
  double course_rate = 0.0;     ///< nu' = r + beta' (eq. 13: psi' = nu' - beta'), rad/s
  /// 0 below the fade band (beta undefined at standstill), 1 above it, smooth in between.
  double weight = 0.0;
};

/// The share of v_y' and beta' that the side-slip path cues (Preprocessor): washed out, bounded
/// and faded when implausible. The rest stays in the scaled, high-passed channels (eq. 12:
/// a_y - v_y'*, eq. 13: nu'* = r + beta'*), so with unit gains and no filters a_y and r are still
/// reproduced exactly.
struct PlausibleSideSlip {
  double direct_lateral_acceleration = 0.0;  ///< v_y'*, m/s^2
  double side_slip_rate = 0.0;               ///< beta'*, rad/s
  /// beta' integrated with the washout's leak: the side-slip angle the signals imply, rad.
  double implied_side_slip_angle = 0.0;
  /// 1 while the implied angle is plausible, 0 beyond side_slip_fade_angle_high.
  double weight = 1.0;
};

/// Eqs. 12-13. Kinematic acceleration a = f + g_body, using the attitude when the sample has one
/// (a banked or sloped road), else assuming flat ground. The fade weight is a smoothstep of the
/// planar speed between fade_speed_low and fade_speed_high.
[[nodiscard]] SideSlipSignals side_slip_decomposition(const VehicleSample& sample,
                                                      double fade_speed_low,
                                                      double fade_speed_high) noexcept;

/// Gain and optional first-order high-pass / low-pass of one channel (cut-offs in Hz, 0 = off).
struct ChannelShaping {
  double gain = 1.0;
  double high_pass_hz = 0.0;
  double low_pass_hz = 0.0;
};

struct PreprocessingParameters {
  PreprocessingMode mode = PreprocessingMode::kSideSlip;
  // Table 1, baseline (w/o yaw dynamics): a_y^p = k_ay HP a_y, psi'^p = k_psi' HP psi'.
  ChannelShaping lateral{.gain = 0.5, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  ChannelShaping yaw_rate{.gain = 1.0, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  // Table 1, side-slip feature (w/i yaw dynamics), eq. 14.
  double k_direct_lateral = 0.5;  ///< k_vy
  /// k_vxpsi, HP_vxpsi
  ChannelShaping centrifugal{.gain = 0.5, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  /// k_nu, HP_nu
  ChannelShaping course_rate{.gain = 1.0, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  double k_side_slip_rate = 1.0;  ///< k_beta
  /// Below fade_speed_low the side-slip path fades into the baseline path (m/s).
  double fade_speed_low = 3.0;
  double fade_speed_high = 6.0;
  /// Valid ranges of the plausibility settings below: checked by Preprocessor and, with the key
  /// names, by the configuration (one place for the numbers).
  static constexpr double kSideSlipWashoutTimeMin = 0.05, kSideSlipWashoutTimeMax = 10.0;  // s
  static constexpr double kMaxDirectLateralAccelerationLimit = 50.0;  ///< m/s^2; and > 0
  static constexpr double kMaxSideSlipRateLimit = 10.0;               ///< rad/s; and > 0
  static constexpr double kSideSlipFadeAngleLimit = 1.5;              ///< rad; 0 < low < high
  // Plausibility of the side-slip transients (docs/preprocessing.md). A car's v_y and beta are
  // bounded, so v_y' and beta' are transients; a lasting mismatch between a_y and v_x r (a wrong
  // yaw-rate sign, a banked road sent without attitude) is not side slip and must not be cued.
  /// Washout (first-order high-pass) time constant of v_y' and beta', s: a sustained v_y' decays.
  double side_slip_washout_time = 3.0;
  /// Bounds of the washed v_y' (m/s^2) and beta' (rad/s): a little above the shipped drives'.
  double max_direct_lateral_acceleration = 6.0;
  double max_side_slip_rate = 0.5;
  /// The implied side-slip angle (beta' integrated over the washout time) beyond which a car
  /// cannot be: the side-slip terms fade out between these two, rad.
  double side_slip_fade_angle_low = 0.08;
  double side_slip_fade_angle_high = 0.15;
  // Other axes: scaling and filtering as in the MPC MCA literature.
  /// The low-pass takes the ABS pulsing (~12 Hz) out.
  ChannelShaping longitudinal{.gain = 0.5, .high_pass_hz = 0.0, .low_pass_hz = 5.0};
  ChannelShaping vertical{.gain = 0.5, .high_pass_hz = 0.5, .low_pass_hz = 5.0};  ///< on f_z - g
  ChannelShaping roll_rate{.gain = 0.5, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  ChannelShaping pitch_rate{.gain = 0.5, .high_pass_hz = 0.5, .low_pass_hz = 0.0};
  /// Table 1 presets (the paper's).
  static PreprocessingParameters baseline();
  static PreprocessingParameters side_slip();
  /// The perceived unscaled vehicle (PreprocessingMode::kVehicle).
  static PreprocessingParameters vehicle();
};

/// A channel's shaping as a real-time filter.
class ShapedChannel {
 public:
  ShapedChannel() = default;
  ShapedChannel(const ChannelShaping& shaping, double sample_time);
  double step(double u) noexcept;
  void reset() noexcept;

 private:
  double gain_ = 1.0;
  bool has_high_pass_ = false;
  bool has_low_pass_ = false;
  LinearFilter high_pass_;
  LinearFilter low_pass_;
};

/// The pre-processing stage. Real-time: no allocation, no exceptions.
class Preprocessor {
 public:
  Preprocessor(const PreprocessingParameters& parameters, double sample_time);
  /// The reference for this tick. The sample must be validated (finite).
  [[nodiscard]] CueingReference step(const VehicleSample& sample) noexcept;
  void reset() noexcept;
  [[nodiscard]] const SideSlipSignals& side_slip() const noexcept { return side_slip_; }
  /// What the side-slip path cued at the last step() (zero in the other modes).
  [[nodiscard]] const PlausibleSideSlip& plausible_side_slip() const noexcept { return plausible_; }
  [[nodiscard]] const PreprocessingParameters& parameters() const noexcept { return parameters_; }
  /// Predicts the references of the next ticks from the vehicle's state at the last step(): the
  /// vehicle's motion persists (held inputs through the filters: the centrifugal part and the
  /// course rate persist, their high-passed references decay as the filters do), while the
  /// side-slip transients v_y' and beta' decay exponentially with `transient_time` (s; 0: at
  /// once). Real-time: no allocation.
  void predict(std::span<CueingReference> future, double transient_time) const noexcept;

 private:
  struct Channels {
    ShapedChannel longitudinal, lateral, vertical, roll_rate, pitch_rate, yaw_rate;
    ShapedChannel centrifugal, course_rate;
  };
  /// What each channel's filter receives for one sample (eq. 14 split into its parts).
  struct ChannelInputs {
    double longitudinal = 0.0, vertical = 0.0, roll_rate = 0.0, pitch_rate = 0.0;
    double lateral = 0.0;         ///< a_y (baseline) or a_y - v_y'* (side slip)
    double yaw = 0.0;             ///< r (baseline) or nu'* = r + beta'* (side slip)
    double direct_lateral = 0.0;  ///< k_vy v_y'* (side slip; not high-passed again)
    double side_slip_rate = 0.0;  ///< k_beta beta'* (side slip; not high-passed again)
  };
  /// Washes out, bounds and fades this tick's v_y' and beta' (side_slip_ must be current).
  void update_plausible_side_slip() noexcept;
  [[nodiscard]] ChannelInputs channel_inputs(const VehicleSample& in) const noexcept;
  CueingReference apply(Channels& channels, const ChannelInputs& inputs,
                        double transient_scale) const noexcept;

  PreprocessingParameters parameters_;
  double sample_time_;
  Channels channels_;
  Channels initial_channels_;
  ChannelInputs last_inputs_;
  SideSlipSignals side_slip_;
  PlausibleSideSlip plausible_;
  // Washout states: the leaky integrals of the speed-faded v_y' (m/s) and beta' (rad).
  double implied_lateral_velocity_ = 0.0;
  double implied_side_slip_angle_ = 0.0;
  double washout_decay_ = 0.0;  ///< exp(-T / side_slip_washout_time)
};

}  // namespace mpcue
