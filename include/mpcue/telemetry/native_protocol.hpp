#pragma once
// mpcue's own UDP protocol (docs/protocol.md): an input packet a vehicle simulation sends (one
// VehicleSample; version 2 adds the position, version 1 is still accepted), and an output packet
// mpcue sends to the platform's controller (pose, per-axis velocity and acceleration, leg lengths,
// the start/park/stop state, status bits).
//
// Both are little-endian with fixed offsets (the kIn* / kOut* constants below are the
// documentation's table), encoded and decoded field by field. Decoding and encoding are
// real-time safe: no allocation, no exceptions, bounded time, any input bytes. The input packet's
// decoder as a telemetry format, the adapter "mpcue", is decode_native_telemetry() at the end.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mpcue/platform/motion_supervisor.hpp"
#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"
#include "mpcue/types.hpp"

namespace mpcue::native {

/// The output packet's version, and the input packet's oldest one (still accepted).
inline constexpr std::uint16_t kProtocolVersion = 1;
/// The input packet's newest version: version 1 followed by the position and the distances.
inline constexpr std::uint16_t kInputVersion2 = 2;

// ---- Input packet: simulator -> mpcue (144 bytes) ----
inline constexpr std::array<std::uint8_t, 4> kInputMagic{'M', 'P', 'C', 'I'};
inline constexpr std::size_t kInMagic = 0;                 // char[4] "MPCI"
inline constexpr std::size_t kInVersion = 4;               // u16
inline constexpr std::size_t kInFlags = 6;                 // u16, InputFlags
inline constexpr std::size_t kInSequence = 8;              // u32, +1 per packet sent
inline constexpr std::size_t kInReserved = 12;             // u32, 0
inline constexpr std::size_t kInTime = 16;                 // f64 t, s
inline constexpr std::size_t kInSpecificForce = 24;        // f64 x3, m/s^2, body axes
inline constexpr std::size_t kInAngularVelocity = 48;      // f64 x3 p q r, rad/s
inline constexpr std::size_t kInVelocity = 72;             // f64 x3, m/s, body axes
inline constexpr std::size_t kInAngularAcceleration = 96;  // f64 x3, rad/s^2
inline constexpr std::size_t kInAttitude = 120;            // f64 x3 roll pitch yaw, rad
inline constexpr std::size_t kInputPacketSize = 144;       // version 1
// Version 2 appends (each read only if its flag is set, else taken as 0):
inline constexpr std::size_t kInPosition = 144;           // f64 x3 world x y z, m (ISO axes)
inline constexpr std::size_t kInLapDistance = 168;        // f64, m from the start/finish line
inline constexpr std::size_t kInDistanceTravelled = 176;  // f64, m since the race start
inline constexpr std::size_t kInputPacketSizeV2 = 184;

/// Bits of the input flags field. Bits not listed are reserved: senders set them to 0 and v1
/// receivers ignore them (so a v1 extension may use them without a version change).
enum InputFlags : std::uint16_t {
  kPaused = 1u << 0,
  kHasAttitude = 1u << 1,
  kHasAngularAcceleration = 1u << 2,
  // Version 2 only (a version 1 packet's bits 3-5 are reserved and ignored):
  kHasPosition = 1u << 3,
  kHasLapDistance = 1u << 4,
  kHasDistanceTravelled = 1u << 5,
};

struct InputPacket {
  std::uint32_t sequence = 0;
  VehicleSample sample;
};

/// Version 1: always exactly kInputPacketSize bytes into `out` (position and distances are not
/// sent: a version 1 receiver would refuse the longer packet).
void encode_input(const InputPacket& packet,
                  std::span<std::uint8_t, kInputPacketSize> out) noexcept;

/// Version 2: always exactly kInputPacketSizeV2 bytes into `out`, with the position and distances
/// the sample has (has_position, has_lap_distance, has_distance_travelled).
void encode_input(const InputPacket& packet,
                  std::span<std::uint8_t, kInputPacketSizeV2> out) noexcept;

/// Either version (its size is the version's: 144 or 184 bytes). kOk and `out` filled, or the
/// reason and `out` untouched. Checks, in this order: size (below 144: kTooShort, above 184:
/// kTooLong), magic, version (not 1 or 2: kBadVersion), the version's exact size, finiteness,
/// bounds (check_sample).
[[nodiscard]] DecodeStatus decode_input(std::span<const std::uint8_t> bytes,
                                        InputPacket& out) noexcept;

// ---- Output packet: mpcue -> platform controller (216 bytes) ----
inline constexpr std::array<std::uint8_t, 4> kOutputMagic{'M', 'P', 'C', 'O'};
inline constexpr std::size_t kOutMagic = 0;         // char[4] "MPCO"
inline constexpr std::size_t kOutVersion = 4;       // u16
inline constexpr std::size_t kOutStatus = 6;        // u16, OutputStatus bits
inline constexpr std::size_t kOutSequence = 8;      // u32, +1 per packet sent
inline constexpr std::size_t kOutMotionState = 12;  // u8, WireMotionState
inline constexpr std::size_t kOutReserved = 13;     // u8 x3, 0
inline constexpr std::size_t kOutTime = 16;         // f64, s (the server's clock)
inline constexpr std::size_t kOutAxes = 24;  // 6 axes (x y z roll pitch yaw) x f64 (pos, vel, acc)
inline constexpr std::size_t kOutAxisStride = 24;
inline constexpr std::size_t kOutLegLengths = 168;  // f64 x6, m
inline constexpr std::size_t kOutputPacketSize = 216;

/// Status bits of the output packet.
enum OutputStatus : std::uint16_t {
  kEnvelopeLimited = 1u << 0,  ///< the actuator envelope altered a leg this tick
  kInputStale = 1u << 1,       ///< no valid input within the server's timeout
  kInputPaused = 1u << 2,      ///< the simulator says it is paused
  kDeadlineMissed = 1u << 3,   ///< this tick started late
  kExtrapolated = 1u << 4,     ///< a packet between control ticks (serve --output-rate)
};

/// Motion states on the wire: fixed numbers, independent of the C++ enum's order.
enum class WireMotionState : std::uint8_t {
  kParked = 0,
  kStarting = 1,
  kCueing = 2,
  kParking = 3,
  kEmergencyStop = 4,
  kStopped = 5,
};
[[nodiscard]] WireMotionState to_wire(MotionState s) noexcept;
[[nodiscard]] MotionState from_wire(WireMotionState s) noexcept;

struct OutputPacket {
  std::uint32_t sequence = 0;
  double t = 0.0;
  PlatformCommand pose;                     ///< per axis position, velocity, acceleration
  std::array<double, kLegs> leg_lengths{};  ///< m
  MotionState state = MotionState::kParked;
  std::uint16_t status = 0;  ///< OutputStatus bits
};

/// The packet for one tick: the legs and pose the actuators get (ActuatorCommand) and the state.
[[nodiscard]] OutputPacket make_output(std::uint32_t sequence, double t,
                                       const ActuatorCommand& command, MotionState state,
                                       std::uint16_t status) noexcept;

void encode_output(const OutputPacket& packet,
                   std::span<std::uint8_t, kOutputPacketSize> out) noexcept;

/// For clients and tests: kOk and `out` filled, or the reason and `out` untouched (non-finite
/// values, or a motion state number not in WireMotionState -> kAbsurd).
[[nodiscard]] DecodeStatus decode_output(std::span<const std::uint8_t> bytes,
                                         OutputPacket& out) noexcept;

}  // namespace mpcue::native

namespace mpcue {

/// The adapter "mpcue": decode_input() as a telemetry decoder; sequence = the packet's sequence
/// number.
[[nodiscard]] DecodeStatus decode_native_telemetry(std::span<const std::uint8_t> bytes,
                                                   TelemetrySample& out) noexcept;

}  // namespace mpcue
