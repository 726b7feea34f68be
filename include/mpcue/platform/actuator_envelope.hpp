#pragma once
// The actuator-space safety envelope: the last stage before a hexapod. Whatever pose command
// arrives, the leg lengths, velocities and accelerations it sends stay inside the actuator
// limits and finite, and a leg moving towards a limit is braked with bounded jerk rather than
// clipped. Algorithm and guarantee: docs/platform.md, "Actuator envelope".
//
// Each leg is a discrete triple integrator with the jerk j held over the tick T:
//
//   a+ = a + j T,   v+ = v + a T + j T^2 / 2,   p+ = p + v T + a T^2 / 2 + j T^3 / 6.     (E1)
//
// A fixed braking policy pi(p, v, a) (jerk-limited: |j| <= J, aiming the acceleration at the
// one that stops the leg, a two-tick dead-beat stop at the end) brings a leg to rest. The viable
// set is
//
//   S = { s : the trajectory of (E1) under pi from s stays inside the limits (stroke, |v| <= V,
//         |a| <= A) and reaches rest within a bounded number of ticks },                  (E2)
//
// decided by simulating that trajectory. S is invariant under pi *exactly, in floating point*:
// the trajectory from pi's next state is the tail of the one already checked, computed by the
// same function. So from a state in S braking is always admissible, and the envelope only ever
// moves to states in S (a desired state it checked, a tracking step it checked, or pi's step).

#include <array>
#include <cstdint>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/intervention_counter.hpp"
#include "mpcue/signals/units.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

struct EnvelopeConfig {
  /// Natural frequency (rad/s) of the jerk tracker (triple pole) that follows the desired legs
  /// while the envelope intervenes.
  double tracking_frequency = hz_to_rad_s(2.0);
  /// Natural frequency (rad/s) of the gentle return to neutral after a non-finite command.
  double neutral_frequency = hz_to_rad_s(0.25);
  /// Bisection steps between the tracking jerk and the braking jerk when the first is not
  /// admissible (each costs one viability check).
  int bisection_steps = 6;
};

/// One leg's limits and model: eq. (E1), the braking policy and the viable set (E2).
class LegEnvelope {
 public:
  LegEnvelope() = default;
  /// `limits` from a validated geometry; sample_time finite and > 0 (ActuatorEnvelope checks).
  LegEnvelope(const ActuatorLimits& limits, double sample_time) noexcept;

  /// Eq. (E1). A velocity and acceleration both within rounding of zero (1e-12 of V, A T) are
  /// set to exactly zero, so that braking ends exactly at rest.
  [[nodiscard]] LegState advance(const LegState& s, double jerk) const noexcept;
  /// The braking policy pi: 0 at rest; the two-tick dead-beat stop (a = v = 0 after two ticks)
  /// when its jerks are within J; otherwise the jerk (clamped to J) that moves the acceleration
  /// towards -sign(v_e) min(A, sqrt(2 J |v_e|)), v_e = v + a|a|/(2J) the velocity left once the
  /// acceleration is ramped to zero.
  [[nodiscard]] double braking_jerk(const LegState& s) const noexcept;
  /// Finite, min_length <= length <= max_length, |velocity| <= V, |acceleration| <= A.
  [[nodiscard]] bool within_limits(const LegState& s) const noexcept;
  /// s in S, eq. (E2): simulates pi from s for at most max_braking_ticks().
  [[nodiscard]] bool viable(const LegState& s) const noexcept;
  /// The bound on the braking simulation: twice the time of a full-speed jerk-limited stop,
  /// 2 (V/A + 2 A/J) / T, plus 20 ticks.
  [[nodiscard]] int max_braking_ticks() const noexcept { return max_ticks_; }
  /// Some acceleration profile |a(t)| <= A over one tick joins the two states (positions and
  /// velocities; the bang-bang extremes, as BrakingEnvelope::reachable).
  [[nodiscard]] bool reachable(const LegState& from, const LegState& to) const noexcept;

  [[nodiscard]] const ActuatorLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] double sample_time() const noexcept { return T_; }

 private:
  ActuatorLimits limits_{};
  double T_ = 1.0;
  int max_ticks_ = 0;
};

/// Counts of interventions. A limit hit on a leg is a tick in which the envelope's command for
/// that leg differs from the one the desired pose asks for; an episode is a run of such ticks.
struct ActuatorHits {
  std::array<std::uint64_t, kLegs> leg_ticks{};
  std::array<std::uint64_t, kLegs> leg_episodes{};
  std::uint64_t ticks = 0;     ///< ticks with a hit on any leg
  std::uint64_t episodes = 0;  ///< runs of such ticks
  /// Ticks whose desired command was not finite (all legs then return to neutral).
  std::uint64_t invalid_ticks = 0;
  /// Ticks of brake() (emergency stop), not counted as hits.
  std::uint64_t braking_ticks = 0;
  /// Ticks in which the pose of the limited legs could not be found (the pose is then held).
  std::uint64_t forward_kinematics_failures = 0;
};

class ActuatorEnvelope {
 public:
  /// Throws std::invalid_argument for an invalid geometry, a sample time not finite in (0, 1] s
  /// or a configured frequency not finite and > 0, or bisection_steps outside 0..30. Starts at
  /// neutral, at rest.
  ActuatorEnvelope(const HexapodGeometry& geometry, double sample_time,
                   const EnvelopeConfig& config = {});

  /// One tick. Real-time: no allocation, no exceptions, no I/O, bounded time. For any input,
  /// every leg of the result is finite and inside its limits, and viable (eq. (E2)). Per leg,
  /// the desired leg state (inverse kinematics of `desired`) passes unchanged when it is viable
  /// and reachable from the last command within one tick (after an intervention also within
  /// one tick of jerk J of its acceleration); otherwise the leg tracks it with a jerk in [-J, J]
  /// checked to keep it viable, or brakes.
  const ActuatorCommand& limit(const PlatformCommand& desired) noexcept;
  /// One tick of an emergency stop: every leg brakes under the braking policy, as hard as its
  /// jerk and acceleration limits allow. Real-time like limit().
  const ActuatorCommand& brake() noexcept;

  /// Neutral at rest, counts cleared.
  void reset() noexcept;
  /// At rest at `pose`, counts cleared; false (and neutral) if the pose is not reachable.
  bool reset(const PoseVector& pose) noexcept;

  [[nodiscard]] bool at_rest() const noexcept;
  [[nodiscard]] const ActuatorCommand& command() const noexcept { return command_; }
  [[nodiscard]] const ActuatorHits& hits() const noexcept { return hits_; }
  [[nodiscard]] const HexapodKinematics& kinematics() const noexcept { return kinematics_; }
  [[nodiscard]] const LegEnvelope& leg(int i) const noexcept { return legs_[i]; }
  [[nodiscard]] double sample_time() const noexcept { return T_; }

 private:
  /// A jerk in [-J, J] towards `target` from the leg's state, checked for viability (bisection
  /// towards the braking jerk when not).
  LegState intervene(int leg, const LegState& target, double frequency) const noexcept;
  void update_pose(const PlatformCommand* unaltered) noexcept;

  HexapodKinematics kinematics_;
  double T_;
  EnvelopeConfig config_;
  std::array<LegEnvelope, kLegs> legs_{};
  InterventionCounter<kLegs> counter_;  // altered last tick: counts episodes, re-joins smoothly
  bool braked_ = false;                 // the last tick braked every leg: all re-join smoothly
  ActuatorCommand command_;
  ActuatorHits hits_;
};

}  // namespace mpcue
