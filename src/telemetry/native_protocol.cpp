#include "mpcue/telemetry/native_protocol.hpp"

#include <algorithm>
#include <cmath>

#include "little_endian.hpp"
#include "mpcue/platform/limits.hpp"

namespace mpcue::native {

namespace {

using detail::read_f64;
using detail::write_f64;

Eigen::Vector3d read_vector(const std::uint8_t* p) noexcept {
  return {read_f64(p), read_f64(p + 8), read_f64(p + 16)};
}
void write_vector(std::uint8_t* p, const Eigen::Vector3d& v) noexcept {
  for (int i = 0; i < 3; ++i) write_f64(p + 8 * i, v[i]);
}

bool has_magic(std::span<const std::uint8_t> bytes, const std::array<std::uint8_t, 4>& magic) {
  return std::equal(magic.begin(), magic.end(), bytes.begin());
}

// Size, magic, version: the output packet's frame (the input's has two versions).
DecodeStatus check_frame(std::span<const std::uint8_t> bytes, std::size_t size,
                         const std::array<std::uint8_t, 4>& magic) noexcept {
  // A packet too short to hold a magic is "too short", not "bad magic".
  if (bytes.size() < size) return DecodeStatus::kTooShort;
  if (bytes.size() > size) return DecodeStatus::kTooLong;
  if (!has_magic(bytes, magic)) return DecodeStatus::kBadMagic;
  if (detail::read_u16(bytes.data() + 4) != kProtocolVersion) return DecodeStatus::kBadVersion;
  return DecodeStatus::kOk;
}

// The version 1 part, which version 2 starts with; `flags` are the version's own.
void encode_input_common(const InputPacket& packet, std::uint16_t version, std::uint16_t flags,
                         std::uint8_t* p) noexcept {
  std::copy(kInputMagic.begin(), kInputMagic.end(), p + kInMagic);
  detail::write_u16(p + kInVersion, version);
  const VehicleSample& s = packet.sample;
  if (s.paused) flags |= kPaused;
  if (s.has_attitude) flags |= kHasAttitude;
  if (s.has_angular_acceleration) flags |= kHasAngularAcceleration;
  detail::write_u16(p + kInFlags, flags);
  detail::write_u32(p + kInSequence, packet.sequence);
  detail::write_u32(p + kInReserved, 0);
  write_f64(p + kInTime, s.t);
  write_vector(p + kInSpecificForce, s.specific_force);
  write_vector(p + kInAngularVelocity, s.angular_velocity);
  write_vector(p + kInVelocity, s.velocity);
  write_vector(p + kInAngularAcceleration,
               s.has_angular_acceleration ? s.angular_acceleration : Eigen::Vector3d::Zero());
  write_vector(p + kInAttitude, s.has_attitude ? s.attitude : Eigen::Vector3d::Zero());
}

}  // namespace

void encode_input(const InputPacket& packet,
                  std::span<std::uint8_t, kInputPacketSize> out) noexcept {
  encode_input_common(packet, kProtocolVersion, 0, out.data());
}

void encode_input(const InputPacket& packet,
                  std::span<std::uint8_t, kInputPacketSizeV2> out) noexcept {
  const VehicleSample& s = packet.sample;
  std::uint16_t flags = 0;
  if (s.has_position) flags |= kHasPosition;
  if (s.has_lap_distance) flags |= kHasLapDistance;
  if (s.has_distance_travelled) flags |= kHasDistanceTravelled;
  std::uint8_t* p = out.data();
  encode_input_common(packet, kInputVersion2, flags, p);
  write_vector(p + kInPosition, s.has_position ? s.position : Eigen::Vector3d::Zero());
  write_f64(p + kInLapDistance, s.has_lap_distance ? s.lap_distance : 0.0);
  write_f64(p + kInDistanceTravelled, s.has_distance_travelled ? s.distance_travelled : 0.0);
}

DecodeStatus decode_input(std::span<const std::uint8_t> bytes, InputPacket& out) noexcept {
  // The size bounds of both versions first (a 2-byte datagram is too short, not a bad magic).
  if (bytes.size() < kInputPacketSize) return DecodeStatus::kTooShort;
  if (bytes.size() > kInputPacketSizeV2) return DecodeStatus::kTooLong;
  if (!has_magic(bytes, kInputMagic)) return DecodeStatus::kBadMagic;
  const std::uint16_t version = detail::read_u16(bytes.data() + kInVersion);
  if (version != kProtocolVersion && version != kInputVersion2) return DecodeStatus::kBadVersion;
  const std::size_t size = version == kInputVersion2 ? kInputPacketSizeV2 : kInputPacketSize;
  if (bytes.size() < size) return DecodeStatus::kTooShort;
  if (bytes.size() > size) return DecodeStatus::kTooLong;
  const std::uint8_t* p = bytes.data();
  const std::uint16_t flags = detail::read_u16(p + kInFlags);
  InputPacket packet;
  packet.sequence = detail::read_u32(p + kInSequence);
  VehicleSample& s = packet.sample;
  s.t = read_f64(p + kInTime);
  s.specific_force = read_vector(p + kInSpecificForce);
  s.angular_velocity = read_vector(p + kInAngularVelocity);
  s.velocity = read_vector(p + kInVelocity);
  s.paused = (flags & kPaused) != 0;
  s.has_attitude = (flags & kHasAttitude) != 0;
  s.has_angular_acceleration = (flags & kHasAngularAcceleration) != 0;
  // Fields the flags do not declare valid are zero, whatever the sender put there.
  if (s.has_angular_acceleration) s.angular_acceleration = read_vector(p + kInAngularAcceleration);
  if (s.has_attitude) s.attitude = read_vector(p + kInAttitude);
  if (version == kInputVersion2) {
    s.has_position = (flags & kHasPosition) != 0;
    s.has_lap_distance = (flags & kHasLapDistance) != 0;
    s.has_distance_travelled = (flags & kHasDistanceTravelled) != 0;
    if (s.has_position) s.position = read_vector(p + kInPosition);
    if (s.has_lap_distance) s.lap_distance = read_f64(p + kInLapDistance);
    if (s.has_distance_travelled) s.distance_travelled = read_f64(p + kInDistanceTravelled);
  }
  if (const DecodeStatus check = check_sample(s); check != DecodeStatus::kOk) return check;
  out = packet;
  return DecodeStatus::kOk;
}

WireMotionState to_wire(MotionState s) noexcept {
  switch (s) {
    case MotionState::kParked:
      return WireMotionState::kParked;
    case MotionState::kStarting:
      return WireMotionState::kStarting;
    case MotionState::kCueing:
      return WireMotionState::kCueing;
    case MotionState::kParking:
      return WireMotionState::kParking;
    case MotionState::kEmergencyStop:
      return WireMotionState::kEmergencyStop;
    case MotionState::kStopped:
      return WireMotionState::kStopped;
  }
  return WireMotionState::kStopped;
}

MotionState from_wire(WireMotionState s) noexcept {
  switch (s) {
    case WireMotionState::kParked:
      return MotionState::kParked;
    case WireMotionState::kStarting:
      return MotionState::kStarting;
    case WireMotionState::kCueing:
      return MotionState::kCueing;
    case WireMotionState::kParking:
      return MotionState::kParking;
    case WireMotionState::kEmergencyStop:
      return MotionState::kEmergencyStop;
    case WireMotionState::kStopped:
      return MotionState::kStopped;
  }
  return MotionState::kStopped;
}

OutputPacket make_output(std::uint32_t sequence, double t, const ActuatorCommand& command,
                         MotionState state, std::uint16_t status) noexcept {
  OutputPacket packet;
  packet.sequence = sequence;
  packet.t = t;
  packet.pose = command.pose;
  for (int i = 0; i < kLegs; ++i) packet.leg_lengths[i] = command.legs[i].length;
  packet.state = state;
  packet.status = static_cast<std::uint16_t>(status | (command.limited ? kEnvelopeLimited : 0));
  return packet;
}

void encode_output(const OutputPacket& packet,
                   std::span<std::uint8_t, kOutputPacketSize> out) noexcept {
  std::uint8_t* p = out.data();
  std::copy(kOutputMagic.begin(), kOutputMagic.end(), p + kOutMagic);
  detail::write_u16(p + kOutVersion, kProtocolVersion);
  detail::write_u16(p + kOutStatus, packet.status);
  detail::write_u32(p + kOutSequence, packet.sequence);
  p[kOutMotionState] = static_cast<std::uint8_t>(to_wire(packet.state));
  p[kOutReserved] = p[kOutReserved + 1] = p[kOutReserved + 2] = 0;
  write_f64(p + kOutTime, packet.t);
  for (int a = 0; a < kAxes; ++a) {
    std::uint8_t* axis = p + kOutAxes + kOutAxisStride * a;
    write_f64(axis, packet.pose.axes[a].position);
    write_f64(axis + 8, packet.pose.axes[a].velocity);
    write_f64(axis + 16, packet.pose.axes[a].acceleration);
  }
  for (int i = 0; i < kLegs; ++i) write_f64(p + kOutLegLengths + 8 * i, packet.leg_lengths[i]);
}

DecodeStatus decode_output(std::span<const std::uint8_t> bytes, OutputPacket& out) noexcept {
  if (const DecodeStatus frame = check_frame(bytes, kOutputPacketSize, kOutputMagic);
      frame != DecodeStatus::kOk) {
    return frame;
  }
  const std::uint8_t* p = bytes.data();
  OutputPacket packet;
  packet.status = detail::read_u16(p + kOutStatus);
  packet.sequence = detail::read_u32(p + kOutSequence);
  packet.t = read_f64(p + kOutTime);
  for (int a = 0; a < kAxes; ++a) {
    const std::uint8_t* axis = p + kOutAxes + kOutAxisStride * a;
    AxisState& s = packet.pose.axes[a];
    s.position = read_f64(axis);
    s.velocity = read_f64(axis + 8);
    s.acceleration = read_f64(axis + 16);
  }
  bool finite = std::isfinite(packet.t) && is_finite(packet.pose);
  for (int i = 0; i < kLegs; ++i) {
    packet.leg_lengths[i] = read_f64(p + kOutLegLengths + 8 * i);
    finite = finite && std::isfinite(packet.leg_lengths[i]);
  }
  if (!finite) return DecodeStatus::kNonFinite;
  const std::uint8_t state = p[kOutMotionState];
  if (state > static_cast<std::uint8_t>(WireMotionState::kStopped)) return DecodeStatus::kAbsurd;
  packet.state = from_wire(static_cast<WireMotionState>(state));
  out = packet;
  return DecodeStatus::kOk;
}

}  // namespace mpcue::native

namespace mpcue {

DecodeStatus decode_native_telemetry(std::span<const std::uint8_t> bytes,
                                     TelemetrySample& out) noexcept {
  native::InputPacket packet;
  const DecodeStatus status = native::decode_input(bytes, packet);
  if (status != DecodeStatus::kOk) return status;
  out.vehicle = packet.sample;
  out.sequence = packet.sequence;
  out.has_sequence = true;
  return status;
}

}  // namespace mpcue
