#pragma once
// TORCS telemetry (tools/torcs): its record, the conversion to a VehicleSample (shared by the
// recorded logs and the live datagram, so both cue identically) and the live datagram's decoder,
// the adapter "torcs".
//
// What TORCS's simuv2 engine reports, verified on a recorded lap (tests/logs/test_torcs.cpp,
// docs/input-format.md):
//  - roll, pitch, yaw follow ISO 8855 (right-handed about x forward, y left, z up; pitch > 0 is
//    nose down); we read them as Tait-Bryan angles, R = Rz(yaw) Ry(pitch) Rx(roll);
//  - vx, vy and ax, ay are in the *heading* frame (world axes turned by yaw only, not by roll and
//    pitch); vz and az are world vertical (dz/dt = vz). ax, ay, az are kinematic accelerations: at
//    rest az = 0;
//  - p, q, r are the rates of roll, pitch and yaw (their time integrals), not body rates; pdot,
//    qdot, rdot are their derivatives.
// The conversion therefore turns every vector into body axes with the attitude, and forms the
// specific force f = a - g before the rotation.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <Eigen/Core>

#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// The columns of a TORCS log, in the order the recorder writes them (also the UDP packet order).
inline constexpr std::array<std::string_view, 19> kTorcsColumns{
    "t", "x", "y", "z",  "roll", "pitch", "yaw",  "vx",   "vy",  "vz",
    "p", "q", "r", "ax", "ay",   "az",    "pdot", "qdot", "rdot"};

/// One TORCS record, in TORCS's own frames (see above).
struct TorcsRecord {
  double t = 0.0;                                          ///< s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< world x, y, z, m
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();      ///< roll, pitch, yaw, rad
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< heading frame vx, vy; world vz; m/s
  Eigen::Vector3d euler_rates = Eigen::Vector3d::Zero();   ///< p, q, r = roll', pitch', yaw', rad/s
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< heading frame ax, ay; world az
  Eigen::Vector3d euler_accelerations = Eigen::Vector3d::Zero();  ///< pdot, qdot, rdot, rad/s^2

  /// From the 19 values in kTorcsColumns order.
  [[nodiscard]] static TorcsRecord from_columns(const std::array<double, 19>& v) noexcept;
};

/// Converts to mpcue's sample: body-axis specific force f = R_tilt^T (a - g), body velocity,
/// body angular velocity and acceleration from the Euler rates. No allocation; safe per tick.
[[nodiscard]] VehicleSample to_vehicle_sample(const TorcsRecord& record) noexcept;

/// The TORCS recorder's live TLM_UDP datagram: 19 little-endian float32 in kTorcsColumns order,
/// 76 bytes, converted by to_vehicle_sample(TorcsRecord). No sequence. Real-time: no
/// allocation, no exceptions, any bytes; kOk and `out` filled, or the reason and `out` untouched.
inline constexpr std::size_t kTorcsPacketSize = 76;
[[nodiscard]] DecodeStatus decode_torcs_telemetry(std::span<const std::uint8_t> bytes,
                                                  TelemetrySample& out) noexcept;

}  // namespace mpcue
