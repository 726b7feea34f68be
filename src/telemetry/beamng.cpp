// BeamNG MotionSim "BNG1" (BeamNG's lua/vehicle/protocols/motionSim.lua; BeamNG staff: SI units,
// no scaling). 88 bytes of float32 after the 4-byte magic; docs/protocol.md explains the
// mapping below and what is not yet confirmed against a running game.

#include "mpcue/telemetry/beamng.hpp"

#include <array>
#include <cmath>

#include "little_endian.hpp"
#include "mpcue/signals/attitude.hpp"

namespace mpcue {

namespace {

constexpr std::array<std::uint8_t, 4> kMagic{'B', 'N', 'G', '1'};
constexpr std::size_t kPosition = 4;               // f32 x3, m, world frame
constexpr std::size_t kVelocity = 16;              // f32 x3, m/s, world frame
constexpr std::size_t kAcceleration = 28;          // f32 x3, m/s^2, vehicle X right, Y fwd, Z up
constexpr std::size_t kAngles = 52;                // roll, pitch, yaw, rad
constexpr std::size_t kRates = 64;                 // rad/s
constexpr std::size_t kAngularAccelerations = 76;  // rad/s^2

}  // namespace

DecodeStatus decode_beamng_telemetry(std::span<const std::uint8_t> bytes,
                                     TelemetrySample& out) noexcept {
  if (bytes.size() < kBeamngPacketSize) return DecodeStatus::kTooShort;
  if (bytes.size() > kBeamngPacketSize) return DecodeStatus::kTooLong;
  for (std::size_t i = 0; i < kMagic.size(); ++i) {
    if (bytes[i] != kMagic[i]) return DecodeStatus::kBadMagic;
  }
  std::array<double, (kBeamngPacketSize - 4) / 4> f{};
  for (std::size_t i = 0; i < f.size(); ++i) {
    f[i] = detail::read_f32(bytes.data() + 4 + 4 * i);
    if (!std::isfinite(f[i])) return DecodeStatus::kNonFinite;
  }
  auto at = [&](std::size_t offset) { return f[(offset - 4) / 4]; };

  // The packet's angles follow the motion-sim habit motionSim.lua negates BeamNG's own roll and
  // yaw for: roll > 0 right side down, pitch > 0 nose up, yaw > 0 turning right. ISO 8855: roll
  // the same, pitch > 0 nose down, yaw > 0 turning left.
  const Eigen::Vector3d iso_sense(1.0, -1.0, -1.0);
  const Eigen::Vector3d angles =
      iso_sense.cwiseProduct(Eigen::Vector3d(at(kAngles), at(kAngles + 4), at(kAngles + 8)));

  TelemetrySample sample;
  VehicleSample& s = sample.vehicle;
  // No time in the packet: the receiver stamps the sample (t = 0 here).
  s.t = 0.0;
  // Vehicle frame X right, Y forward, Z up -> ISO x = Y, y = -X, z = Z; no gravity included.
  const Eigen::Vector3d acceleration(at(kAcceleration + 4), -at(kAcceleration),
                                     at(kAcceleration + 8));
  s.specific_force = acceleration + gravity_reaction_in_body(angles.x(), angles.y());
  // Only the world-frame velocity is sent: its magnitude is taken as the forward speed (side
  // slip cannot be had from this packet).
  s.velocity = {Eigen::Vector3d(at(kVelocity), at(kVelocity + 4), at(kVelocity + 8)).norm(), 0.0,
                0.0};
  s.angular_velocity =
      iso_sense.cwiseProduct(Eigen::Vector3d(at(kRates), at(kRates + 4), at(kRates + 8)));
  s.angular_acceleration = iso_sense.cwiseProduct(Eigen::Vector3d(
      at(kAngularAccelerations), at(kAngularAccelerations + 4), at(kAngularAccelerations + 8)));
  s.attitude = angles;
  s.has_attitude = true;
  s.has_angular_acceleration = true;
  // BeamNG's world frame is z up and right-handed, as ISO's: taken as it is (every float is
  // already finite here; an absurd position is dropped, the sample kept).
  s.position = {at(kPosition), at(kPosition + 4), at(kPosition + 8)};
  s.has_position = is_plausible_position(s.position);
  if (!s.has_position) s.position.setZero();
  s.paused = false;
  if (const DecodeStatus check = check_sample(s); check != DecodeStatus::kOk) return check;
  out = sample;
  return DecodeStatus::kOk;
}

}  // namespace mpcue
