#pragma once
// The platform output stage: the one tail every run uses, offline (`mpcue run`) and live
// (`mpcue serve`). It takes the final-limited command of the cueing chain and returns what goes
// to the platform, with the pose the platform really takes (docs/platform.md, "The platform
// output stage"):
//
//   Cartesian platform: final-limited command -> actuator command (the pose, no legs)
//   hexapod:            final-limited command -> motion supervisor (start, park, stop)
//                       -> actuator envelope -> legs, and the pose of those legs
//
// A live hexapod starts parked and is started, parked and stopped through the supervisor; an
// offline run starts cueing at neutral (PlatformStart::kCueing), where a start ramp would end, so
// every tick is the envelope's limit() of the command.

#include <optional>

#include "mpcue/platform/actuator_envelope.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/motion_supervisor.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// Where a hexapod begins.
enum class PlatformStart {
  kParked,  ///< at the park pose, until request_start() (a rig)
  kCueing,  ///< at neutral, cueing from the first tick (an offline run)
};

class PlatformOutput {
 public:
  /// Throws std::invalid_argument for invalid limits, an invalid geometry or sample time
  /// (finite in (0, 1] s) or invalid supervisor settings.
  PlatformOutput(const PlatformLimits& limits, const std::optional<HexapodGeometry>& hexapod,
                 double sample_time, PlatformStart start = PlatformStart::kParked,
                 const SupervisorConfig& supervisor = {}, const EnvelopeConfig& envelope = {});

  /// Whether the stage takes a command this tick: always on a Cartesian platform; a hexapod
  /// only while its supervisor is cueing (the chain is not run, and is reset, otherwise).
  [[nodiscard]] bool accepts_command() const noexcept;

  /// One tick with the chain's final-limited `command` (nullptr: none this tick; a hexapod then
  /// follows its supervisor: ramps, holds or brakes). `final_limited` is whether the final
  /// limiter altered it: a Cartesian platform reports that as `limited`, a hexapod the envelope's
  /// intervention. Real-time: no allocation, no exceptions, no I/O. Every output is finite;
  /// a hexapod's legs are inside their limits and its pose is the one they give.
  const ActuatorCommand& tick(const PlatformCommand* command, bool final_limited = false) noexcept;

  /// The supervisor's operator requests; no effect on a Cartesian platform.
  void request_start() noexcept;
  void request_park() noexcept;
  void emergency_stop() noexcept;

  [[nodiscard]] bool has_hexapod() const noexcept { return supervisor_.has_value(); }
  /// The supervisor's state; kCueing on a Cartesian platform (its stop and park are the
  /// cueing chain's wash-out to neutral).
  [[nodiscard]] MotionState state() const noexcept;
  /// The last output (neutral, or the park pose, at rest before the first tick).
  [[nodiscard]] const ActuatorCommand& command() const noexcept;
  /// The actuator envelope (nullptr on a Cartesian platform).
  [[nodiscard]] const ActuatorEnvelope* envelope() const noexcept;
  /// The envelope's interventions (all zero on a Cartesian platform, whose interventions are the
  /// final limiter's, counted by the chain).
  [[nodiscard]] const ActuatorHits& interventions() const noexcept;

 private:
  std::optional<MotionSupervisor> supervisor_;  // hexapods only
  ActuatorCommand cartesian_;                   // a Cartesian platform's last output
  ActuatorHits no_hits_;
};

}  // namespace mpcue
