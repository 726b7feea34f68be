#pragma once
// What a telemetry decoder says about one datagram, the per-status counters a server reports,
// and the physical bounds every decoded sample must lie inside (docs/protocol.md, "Bad input").
//
// A datagram off the network may be anything: truncated, from another program, from a newer
// protocol version, or carrying NaN or a kerb spike of 10^6 m/s^2. A decoder either returns kOk
// with a sample inside the documented bounds, or a reason and leaves its output untouched, so
// that the cueing chain never sees a bad sample.

#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>

#include "mpcue/types.hpp"

namespace mpcue {

enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kTooShort,    ///< fewer bytes than the format's packet
  kTooLong,     ///< more bytes than the format's packet
  kBadMagic,    ///< the identifying bytes do not match (another program or format)
  kBadVersion,  ///< a protocol version (or, without one, a packet size) this decoder does not know
  kNonFinite,   ///< a NaN or infinity in a value the sample is made of
  kAbsurd,      ///< finite but beyond the physical bounds below (or an invalid enum value)
};
inline constexpr std::size_t kDecodeStatusCount =
    static_cast<std::size_t>(DecodeStatus::kAbsurd) + 1;

[[nodiscard]] const char* to_string(DecodeStatus s) noexcept;

/// Datagrams seen, by status: what a server reports as "dropped packets" and why.
struct DecodeCounters {
  std::array<std::uint64_t, kDecodeStatusCount> by_status{};

  void record(DecodeStatus s) noexcept { ++by_status[static_cast<std::size_t>(s)]; }
  [[nodiscard]] std::uint64_t operator[](DecodeStatus s) const noexcept {
    return by_status[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] std::uint64_t accepted() const noexcept { return (*this)[DecodeStatus::kOk]; }
  [[nodiscard]] std::uint64_t rejected() const noexcept;
  [[nodiscard]] std::uint64_t total() const noexcept { return accepted() + rejected(); }
};

/// Physical bounds of a vehicle sample: a road vehicle stays far inside them (TORCS kerb strikes
/// reach 60 m/s^2, fast corners 45 m/s^2), so anything beyond is a broken sender, not motion.
struct SampleBounds {
  double max_specific_force = 200.0;      ///< m/s^2 per component (about 20 g)
  double max_angular_velocity = 20.0;     ///< rad/s per component
  double max_velocity = 200.0;            ///< m/s per component (720 km/h)
  double max_angular_acceleration = 1e3;  ///< rad/s^2 per component
  double max_tilt = std::numbers::pi;     ///< rad, |roll| and |pitch|
  double max_yaw = 1e4;                   ///< rad: some simulators do not wrap the heading
  double max_time = 1e9;                  ///< s, |t|
  double max_position = 1e7;              ///< m per component of the world position (if present)
  double max_distance = 1e8;              ///< m, |lap_distance| and |distance_travelled|
};
inline constexpr SampleBounds kSampleBounds{};

/// Finite and within kSampleBounds.max_position: what an adapter whose packet always carries a
/// position requires to flag it present (a bad one is dropped, the sample kept).
[[nodiscard]] bool is_plausible_position(const Eigen::Vector3d& position) noexcept;

/// kNonFinite, kAbsurd or kOk for a decoded sample (only the fields its flags declare valid).
[[nodiscard]] DecodeStatus check_sample(const VehicleSample& s,
                                        const SampleBounds& bounds = kSampleBounds) noexcept;

}  // namespace mpcue
