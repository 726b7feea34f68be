#pragma once
// Vestibular models (docs/design.md §3.3): per rotational axis a semicircular canal (angular
// velocity -> perceived angular velocity), per translational axis an otolith (specific force ->
// perceived specific force). Inputs are body-axis signals at the driver's head; specific force with
// the 1 g removed from z (docs/design.md §2). Sources and tags: docs/perception.md.
//
// Set-up code (parameter sets, transfer functions, state space, the VestibularSystem constructor)
// may allocate and throw std::invalid_argument; VestibularSystem::step never allocates.

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "mpcue/signals/lti.hpp"

namespace mpcue {

// Axis indices throughout: 0 = x / roll, 1 = y / pitch, 2 = z / yaw (ISO 8855 body axes).

/// SCC(s) = tau_l tau_a s^2 / ((tau_l s + 1)(tau_a s + 1)(tau_s s + 1)); tau_s = 0 drops the fast
/// pole (the second-order form used in the MATMPC DiM example). Time constants in s.
struct SemicircularCanalParameters {
  double tau_l = 0.0;  ///< long (cupula) time constant
  double tau_a = 0.0;  ///< adaptation time constant
  double tau_s = 0.0;  ///< short time constant; 0 = omitted
};

/// OTO(s) = gain (tau_a s + 1) / ((tau_l s + 1)(tau_s s + 1)) (Young-Meiry form). Time constants
/// in s; gain dimensionless (perceived per actual specific force at DC).
struct OtolithParameters {
  double gain = 0.0;
  double tau_a = 0.0;  ///< lead time constant
  double tau_l = 0.0;  ///< long time constant
  double tau_s = 0.0;  ///< short time constant
};

/// Direction-detection thresholds per axis: below them a motion goes unnoticed.
struct PerceptionThresholds {
  Eigen::Vector3d specific_force{0.0, 0.0, 0.0};    ///< x, y, z; m/s^2
  Eigen::Vector3d angular_velocity{0.0, 0.0, 0.0};  ///< roll, pitch, yaw; rad/s
  double tilt_rate = 0.0;                           ///< rad/s, for tilt coordination

  /// Benson et al. 1986 (linear: 0.063, 0.057, 0.154 m/s^2), Benson et al. 1989 (angular: roll
  /// 2.04, pitch 2.07, yaw 1.5 deg/s), Groen & Bles 2004 (tilt rate 3 deg/s).
  static PerceptionThresholds benson();
};

enum class VestibularModelSet { kTelbanCardullo, kReidNahon };

/// One complete parameter set: canals for roll, pitch, yaw; otoliths for x, y, z; thresholds.
struct VestibularParameters {
  std::string name;
  std::array<SemicircularCanalParameters, 3> canals{};  ///< indexed roll, pitch, yaw
  std::array<OtolithParameters, 3> otoliths{};          ///< indexed x, y, z
  PerceptionThresholds thresholds = PerceptionThresholds::benson();

  /// Telban & Cardullo 2005 as in the MATMPC DiM example: SCC tau_l 5.73, tau_a 80, no fast pole
  /// (set canals[i].tau_s = kTelbanCardulloCanalFastPole for the fuller form); OTO K 0.4,
  /// tau_a 10, tau_l 5, tau_s 0.016. Same on all axes.
  static VestibularParameters telban_cardullo();
  /// Reid & Nahon 1985: SCC tau_l 6.1/5.3/10.2 (roll/pitch/yaw), tau_s 0.1, tau_a 30; OTO K 0.4,
  /// tau_a 13.2, tau_l 5.33, tau_s 0.66.
  static VestibularParameters reid_nahon();
  static VestibularParameters for_set(VestibularModelSet set);
  /// "telban-cardullo" or "reid-nahon"; throws std::invalid_argument naming the valid choices.
  static VestibularParameters from_name(std::string_view name);

  /// Throws std::invalid_argument unless every time constant is positive (tau_s may be 0 for the
  /// canals) and every gain and threshold positive and finite.
  void validate() const;
};

/// Telban & Cardullo's short canal time constant, s (dropped by default, see above).
inline constexpr double kTelbanCardulloCanalFastPole = 0.005;

/// The canal of `rotational_axis` (0 roll, 1 pitch, 2 yaw). Throws on a bad axis.
TransferFunction semicircular_canal(const VestibularParameters& p, int rotational_axis);
/// The otolith of `translational_axis` (0 x, 1 y, 2 z). Throws on a bad axis.
TransferFunction otolith(const VestibularParameters& p, int translational_axis);
/// Controllable canonical realisations of the two (the MPC stacks these into its model).
ContinuousStateSpace semicircular_canal_state_space(const VestibularParameters& p,
                                                    int rotational_axis);
ContinuousStateSpace otolith_state_space(const VestibularParameters& p, int translational_axis);

/// What the vestibular system reports.
struct PerceivedMotion {
  Eigen::Vector3d specific_force = Eigen::Vector3d::Zero();    ///< m/s^2, 1 g removed from z
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, roll/pitch/yaw
};

/// Real-time vestibular system: three otoliths and three canals, each discretised exactly (ZOH).
/// step() is allocation-free and exception-free.
class VestibularSystem {
 public:
  /// An empty system: step() reports zero until a constructed one is assigned.
  VestibularSystem() = default;
  /// Throws std::invalid_argument for invalid parameters or sample_time <= 0.
  VestibularSystem(const VestibularParameters& parameters, double sample_time);

  /// One tick. `specific_force` in body axes at the head with the 1 g removed from z (at rest,
  /// zero); `angular_velocity` body rates (p, q, r). Returns the perceived signals; the output at
  /// tick k depends on inputs up to and including tick k (direct feedthrough of the canals).
  PerceivedMotion step(const Eigen::Vector3d& specific_force,
                       const Eigen::Vector3d& angular_velocity);

  /// All states to zero (the head at rest, having been at rest for ever).
  void reset();
  /// All states to the equilibrium of constant inputs (a sustained turn, say). Set-up time only.
  void reset_to_steady_state(const Eigen::Vector3d& specific_force,
                             const Eigen::Vector3d& angular_velocity);

  [[nodiscard]] double sample_time() const { return sample_time_; }
  [[nodiscard]] const VestibularParameters& parameters() const { return parameters_; }

 private:
  VestibularParameters parameters_;
  std::array<DiscreteLti, 3> otoliths_;
  std::array<DiscreteLti, 3> canals_;
  double sample_time_ = 0.0;
};

}  // namespace mpcue
