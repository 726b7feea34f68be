#include "mpcue/telemetry/torcs.hpp"

#include <cmath>

#include "little_endian.hpp"
#include "mpcue/signals/attitude.hpp"

namespace mpcue {

TorcsRecord TorcsRecord::from_columns(const std::array<double, 19>& v) noexcept {
  TorcsRecord r;
  r.t = v[0];
  r.position = {v[1], v[2], v[3]};
  r.attitude = {v[4], v[5], v[6]};
  r.velocity = {v[7], v[8], v[9]};
  r.euler_rates = {v[10], v[11], v[12]};
  r.acceleration = {v[13], v[14], v[15]};
  r.euler_accelerations = {v[16], v[17], v[18]};
  return r;
}

VehicleSample to_vehicle_sample(const TorcsRecord& record) noexcept {
  const double roll = record.attitude.x();
  const double pitch = record.attitude.y();

  // Body -> heading frame: the attitude without its yaw, R = Rz(yaw) * tilt.
  const Eigen::Matrix3d tilt = tilt_rotation(roll, pitch);

  // Euler rates -> body angular velocity for Z-Y-X angles: omega = E * (roll', pitch', yaw').
  const Eigen::Matrix3d e = euler_rates_to_body_rates(roll, pitch);
  const Eigen::Vector3d& rates = record.euler_rates;
  // dE/dt, for the angular acceleration omega' = E * rates' + E' * rates.
  const Eigen::Matrix3d e_dot = euler_rate_map_derivative(roll, pitch, rates.x(), rates.y());

  VehicleSample s;
  s.t = record.t;
  // f = a - g with g = (0, 0, -kGravity) in the heading frame (its z is world vertical).
  s.specific_force = tilt.transpose() * (record.acceleration + Eigen::Vector3d(0, 0, kGravity));
  s.velocity = tilt.transpose() * record.velocity;
  s.angular_velocity = e * rates;
  s.angular_acceleration = e * record.euler_accelerations + e_dot * rates;
  s.attitude = record.attitude;
  s.has_angular_acceleration = true;
  s.has_attitude = true;
  // TORCS's world frame is already ISO (x, y horizontal, z up, right-handed). A NaN or absurd
  // position (a log's, a corrupt packet's) makes it absent; the cueing channels are unaffected.
  s.position = record.position;
  s.has_position = is_plausible_position(record.position);
  if (!s.has_position) s.position.setZero();
  // The recorder writes no distance from the start line (docs/input-format.md).
  s.paused = false;
  return s;
}

// The live datagram (TLM_UDP): the CSV columns as float32, converted as the recorded logs are.
DecodeStatus decode_torcs_telemetry(std::span<const std::uint8_t> bytes,
                                    TelemetrySample& out) noexcept {
  if (bytes.size() < kTorcsPacketSize) return DecodeStatus::kTooShort;
  if (bytes.size() > kTorcsPacketSize) return DecodeStatus::kTooLong;
  std::array<double, kTorcsColumns.size()> columns{};
  for (std::size_t i = 0; i < columns.size(); ++i) {
    columns[i] = detail::read_f32(bytes.data() + 4 * i);
    // Every column feeds the sample, and a NaN anywhere is a broken sender.
    if (!std::isfinite(columns[i])) return DecodeStatus::kNonFinite;
  }
  TelemetrySample sample;
  sample.vehicle = to_vehicle_sample(TorcsRecord::from_columns(columns));
  if (const DecodeStatus check = check_sample(sample.vehicle); check != DecodeStatus::kOk) {
    return check;
  }
  out = sample;
  return DecodeStatus::kOk;
}

}  // namespace mpcue
