// Forza "Data Out" (Turn 10: Forza Motorsport 7 / 2023 and Forza Horizon 4/5/6 Data Out
// documentation). Only the Sled part, which every variant starts with, is read. The game's local
// frame is X right, Y up, Z forward (left-handed); docs/protocol.md explains the mapping below.

#include "mpcue/telemetry/forza.hpp"

#include <array>
#include <cmath>

#include "little_endian.hpp"
#include "mpcue/signals/attitude.hpp"

namespace mpcue {

namespace {

// Sled offsets (Data Out documentation).
constexpr std::size_t kIsRaceOn = 0;          // s32: 1 racing, 0 in menus / stopped
constexpr std::size_t kTimestampMs = 4;       // u32
constexpr std::size_t kAcceleration = 20;     // f32 x3, m/s^2, local X right, Y up, Z forward
constexpr std::size_t kVelocity = 32;         // f32 x3, m/s, local
constexpr std::size_t kAngularVelocity = 44;  // f32 x3, rad/s, local: X pitch, Y yaw, Z roll
constexpr std::size_t kYawPitchRoll = 56;     // f32 x3, rad
constexpr std::size_t kFloatsEnd = 68;

// Sled, FM7 Dash, FH4/FH5/FH6, FM2023 Dash.
constexpr std::array<std::size_t, 4> kKnownSizes{kForzaSledSize, 311, 324, 331};

// The Dash tail follows the Sled part directly (FM7, FM2023) or after 12 undocumented bytes
// (Forza Horizon's 324-byte packet). Offsets within the tail:
constexpr std::size_t kHorizonSize = 324;
constexpr std::size_t kHorizonGap = 12;
constexpr std::size_t kDashPosition = 0;            // f32 x3 PositionX, Y, Z, m, world
constexpr std::size_t kDashDistanceTravelled = 48;  // f32 DistanceTraveled, m

// Where the Dash tail starts, or 0 for the Sled packet (which has none).
std::size_t dash_offset(std::size_t size) noexcept {
  if (size == kForzaSledSize) return 0;
  return size == kHorizonSize ? kForzaSledSize + kHorizonGap : kForzaSledSize;
}

}  // namespace

DecodeStatus decode_forza_telemetry(std::span<const std::uint8_t> bytes,
                                    TelemetrySample& out) noexcept {
  if (bytes.size() < kForzaSledSize) return DecodeStatus::kTooShort;
  if (bytes.size() > kKnownSizes.back()) return DecodeStatus::kTooLong;
  // The format has no magic and no version: its size says which variant it is.
  bool known = false;
  for (std::size_t size : kKnownSizes) known = known || bytes.size() == size;
  if (!known) return DecodeStatus::kBadVersion;

  const std::uint8_t* p = bytes.data();
  std::array<double, (kFloatsEnd - kAcceleration) / 4> f{};
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = detail::read_f32(p + kAcceleration + 4 * i);
    if (!std::isfinite(f[i])) return DecodeStatus::kNonFinite;
  }
  const std::int32_t race_on = detail::read_i32(p + kIsRaceOn);
  if (race_on != 0 && race_on != 1) return DecodeStatus::kAbsurd;
  auto at = [&](std::size_t offset) { return f[(offset - kAcceleration) / 4]; };

  // Left-handed (X right, Y up, Z forward) -> ISO (x forward, y left, z up): x = Z, y = -X,
  // z = Y. Rotations follow the left-hand rule about the game's axes, so about the same physical
  // axis a rotation has the opposite sense to ISO's right-hand rule; of the three, only pitch's
  // axis also flips (X right = -y), so pitch keeps its sign and roll and yaw change theirs.
  const double roll = -at(kYawPitchRoll + 8);
  const double pitch = at(kYawPitchRoll + 4);
  const double yaw = -at(kYawPitchRoll);

  TelemetrySample sample;
  VehicleSample& s = sample.vehicle;
  s.t = 1e-3 * static_cast<double>(detail::read_u32(p + kTimestampMs));
  const Eigen::Vector3d acceleration(at(kAcceleration + 8), -at(kAcceleration),
                                     at(kAcceleration + 4));
  // The game reports kinematic acceleration (zero at rest): add gravity's reaction.
  s.specific_force = acceleration + gravity_reaction_in_body(roll, pitch);
  s.velocity = {at(kVelocity + 8), -at(kVelocity), at(kVelocity + 4)};
  s.angular_velocity = {-at(kAngularVelocity + 8), at(kAngularVelocity), -at(kAngularVelocity + 4)};
  s.attitude = {roll, pitch, yaw};
  s.has_attitude = true;
  s.has_angular_acceleration = false;
  s.paused = race_on == 0;
  // The Dash tail's position and distance: not cueing channels, so a bad value drops the field
  // and keeps the sample (it was accepted before they were read).
  if (const std::size_t dash = dash_offset(bytes.size()); dash != 0) {
    const Eigen::Vector3d position(detail::read_f32(p + dash + kDashPosition),
                                   detail::read_f32(p + dash + kDashPosition + 4),
                                   detail::read_f32(p + dash + kDashPosition + 8));
    // The world frame is the game's left-handed one (Y up): to ISO as the local axes are.
    s.position = {position.z(), -position.x(), position.y()};
    s.has_position = is_plausible_position(s.position);
    if (!s.has_position) s.position.setZero();
    s.distance_travelled = detail::read_f32(p + dash + kDashDistanceTravelled);
    s.has_distance_travelled = std::isfinite(s.distance_travelled) &&
                               std::abs(s.distance_travelled) <= kSampleBounds.max_distance;
    if (!s.has_distance_travelled) s.distance_travelled = 0.0;
  }
  sample.sequence = detail::read_u32(p + kTimestampMs);
  sample.has_sequence = true;
  if (const DecodeStatus check = check_sample(s); check != DecodeStatus::kOk) return check;
  out = sample;
  return DecodeStatus::kOk;
}

}  // namespace mpcue
