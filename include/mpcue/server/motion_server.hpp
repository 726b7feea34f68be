#pragma once
// The deterministic core of `mpcue serve` (issue 5): datagrams in as they arrive, one tick per
// control period out, no sockets and no clock. The real-time loop around it only receives,
// keeps time and sends; everything that decides what the platform does is here, so that it is
// tested tick by tick.
//
//   datagram -> telemetry adapter -> valid samples (duplicates, out-of-order dropped; a
//               restarted sender followed again) -> anti-alias filter (AntiAliasDecimator: a
//               sender faster than the control rate does not alias; one packet per tick passes
//               unchanged)
//   tick     -> watchdog -> cueing chain -> platform output stage (PlatformOutput: a hexapod's
//               start/park/stop machine and actuator envelope) -> output packet (docs/protocol.md)
//
// Watchdog: no valid input for `input_timeout` -> the chain is fed the last sample marked
// paused, so the cueing algorithm washes the platform out to neutral; a hexapod then parks
// after `park_after`. The simulator's paused flag, once it has lasted `pause_after`, washes out
// and parks a hexapod; shorter (a menu flicker), the samples are cued as if not paused. Input
// resuming (not paused) resumes: a parked hexapod ramps to neutral and cueing starts again. A
// sender that restarts its sequence is followed again (SequenceFilter, input_guards.hpp).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "mpcue/config/configuration.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/platform/platform_description.hpp"
#include "mpcue/platform/platform_output.hpp"
#include "mpcue/server/input_guards.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/vehicle/anti_alias_decimator.hpp"

namespace mpcue {

struct ServerSettings {
  std::string format = "mpcue";  ///< telemetry_format_names()
  double input_timeout = 0.5;    ///< s without a valid sample: wash out to neutral
  double park_after = 5.0;       ///< s without a valid sample: a hexapod parks
  /// s the simulator's paused flag must persist before it counts (0 .. park_after); shorter,
  /// the samples are cued as if not paused (a menu flicker does not park a rig)
  double pause_after = 0.5;
};

struct ServerCounters {
  DecodeCounters decode;               ///< every datagram, by decode status
  std::uint64_t stale_sequence = 0;    ///< valid but a duplicate or older than the last one
  std::uint64_t sequence_resyncs = 0;  ///< the sender restarted: its sequence followed again
  std::uint64_t ticks = 0;             ///< control periods
  std::uint64_t ticks_without_input = 0;
  std::uint64_t watchdog_trips = 0;   ///< times the input went stale
  std::uint64_t deadline_misses = 0;  ///< ticks the loop reported late
};

class MotionServer {
 public:
  /// Set-up: throws std::invalid_argument (unknown format or algorithm, invalid settings).
  MotionServer(const RunConfiguration& config, const std::string& algorithm,
               const PlatformDescription& platform, const ServerSettings& settings);

  /// One datagram as it arrives (any bytes). Real-time: no allocation, no exceptions.
  void receive(std::span<const std::uint8_t> datagram) noexcept;

  /// One control period at server time `t`. Real-time. Whatever was received, the packet is
  /// finite and keeps the guarantee of docs/platform.md ("What every output guarantees"): legs
  /// inside their limits, a hexapod's pose that of its legs (inside the Cartesian box while
  /// cueing and unaltered by the envelope); a Cartesian platform's pose inside its limits.
  const native::OutputPacket& tick(double t, bool deadline_missed = false) noexcept;

  /// Between two ticks, for a platform that wants packets faster than the control rate (`serve
  /// --output-rate`): the last tick's command carried `tau` s forward (0 <= tau <= the control
  /// period) with its own velocity and acceleration, p + v tau + a tau^2 / 2, v + a tau, never
  /// past the rest an axis or leg is braking to; legs clamped into their strokes and velocity
  /// limits, the pose into the Cartesian box, except that a hexapod's pose is the forward
  /// kinematics of its carried-forward legs. Same state and status as that tick, plus
  /// native::kExtrapolated. Real-time.
  const native::OutputPacket& extrapolate(double t, double tau) noexcept;

  /// Operator commands (the control port): park and stay parked, resume cueing, emergency stop.
  void request_park() noexcept;
  void request_resume() noexcept;
  void emergency_stop() noexcept;

  [[nodiscard]] MotionState state() const noexcept;
  [[nodiscard]] bool input_stale() const noexcept { return stale_; }
  [[nodiscard]] bool has_hexapod() const noexcept { return platform_.has_hexapod(); }
  [[nodiscard]] const ServerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const MotionCueingChain& chain() const noexcept { return chain_; }
  /// Set-up only, before serving: the chain, to give it a lap memory kept between drives.
  [[nodiscard]] MotionCueingChain& chain_for_set_up() noexcept { return chain_; }
  /// What the cueing chain produced in the last tick, stage by stage; null when the chain did
  /// not run in it (a hexapod starting, parking, parked or stopped). For the live view.
  [[nodiscard]] const ChainTick* last_chain_tick() const noexcept { return cued_; }
  /// The newest control-rate sample the intake gave (at rest before any arrived).
  [[nodiscard]] const VehicleSample& last_sample() const noexcept { return last_sample_; }
  [[nodiscard]] double sample_time() const noexcept { return chain_.sample_time(); }

 private:
  void remember(const ActuatorCommand& command, std::uint16_t status) noexcept;

  std::unique_ptr<TelemetryAdapter> adapter_;
  ServerSettings settings_;
  MotionCueingChain chain_;
  PlatformOutput platform_;         // the tail offline runs use too
  AntiAliasDecimator intake_;       // the valid samples since the last tick
  SequenceFilter sequence_filter_;  // newest wins; follows a restarted sender
  PauseDebounce pause_;             // the paused flag counts once it has lasted pause_after
  VehicleSample last_sample_;       // the last control-rate sample the intake gave
  bool has_sample_ = false;
  double input_age_ = 0.0;  // s since the last tick that had a valid sample
  bool stale_ = true;
  bool parked_by_operator_ = false;
  bool stopped_ = false;  // emergency stop (Cartesian platforms: washed out and held)
  std::uint32_t sequence_ = 0;
  ActuatorCommand last_command_;     // what the last tick sent, for extrapolate()
  const ChainTick* cued_ = nullptr;  // the chain's output in the last tick, if it ran
  MotionState last_state_ = MotionState::kParked;
  std::uint16_t last_status_ = 0;
  ServerCounters counters_;
  native::OutputPacket out_;
};

}  // namespace mpcue
