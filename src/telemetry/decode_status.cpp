#include "mpcue/telemetry/decode_status.hpp"

#include <cmath>

namespace mpcue {

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kTooShort:
      return "too_short";
    case DecodeStatus::kTooLong:
      return "too_long";
    case DecodeStatus::kBadMagic:
      return "bad_magic";
    case DecodeStatus::kBadVersion:
      return "bad_version";
    case DecodeStatus::kNonFinite:
      return "non_finite";
    case DecodeStatus::kAbsurd:
      return "absurd";
  }
  return "unknown";
}

std::uint64_t DecodeCounters::rejected() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < by_status.size(); ++i) n += by_status[i];
  return n;
}

namespace {

// Worst of the two failures over a vector: non-finite wins over absurd (it says more about the
// sender).
DecodeStatus check_vector(const Eigen::Vector3d& v, double bound) noexcept {
  if (!v.allFinite()) return DecodeStatus::kNonFinite;
  if (v.cwiseAbs().maxCoeff() > bound) return DecodeStatus::kAbsurd;
  return DecodeStatus::kOk;
}

}  // namespace

bool is_plausible_position(const Eigen::Vector3d& position) noexcept {
  return check_vector(position, kSampleBounds.max_position) == DecodeStatus::kOk;
}

DecodeStatus check_sample(const VehicleSample& s, const SampleBounds& b) noexcept {
  const auto check_distance = [&](bool present, double d) {
    if (!present) return DecodeStatus::kOk;
    if (!std::isfinite(d)) return DecodeStatus::kNonFinite;
    return std::abs(d) > b.max_distance ? DecodeStatus::kAbsurd : DecodeStatus::kOk;
  };
  std::array<DecodeStatus, 9> checks{
      std::isfinite(s.t) ? (std::abs(s.t) > b.max_time ? DecodeStatus::kAbsurd : DecodeStatus::kOk)
                         : DecodeStatus::kNonFinite,
      check_vector(s.specific_force, b.max_specific_force),
      check_vector(s.angular_velocity, b.max_angular_velocity),
      check_vector(s.velocity, b.max_velocity),
      s.has_angular_acceleration ? check_vector(s.angular_acceleration, b.max_angular_acceleration)
                                 : DecodeStatus::kOk,
      DecodeStatus::kOk,
      s.has_position ? check_vector(s.position, b.max_position) : DecodeStatus::kOk,
      check_distance(s.has_lap_distance, s.lap_distance),
      check_distance(s.has_distance_travelled, s.distance_travelled)};
  if (s.has_attitude) {
    const Eigen::Vector3d& a = s.attitude;
    if (!a.allFinite()) {
      checks[5] = DecodeStatus::kNonFinite;
    } else if (std::abs(a.x()) > b.max_tilt || std::abs(a.y()) > b.max_tilt ||
               std::abs(a.z()) > b.max_yaw) {
      checks[5] = DecodeStatus::kAbsurd;
    }
  }
  DecodeStatus worst = DecodeStatus::kOk;
  for (DecodeStatus c : checks) {
    if (c == DecodeStatus::kNonFinite) return c;
    if (c == DecodeStatus::kAbsurd) worst = c;
  }
  return worst;
}

}  // namespace mpcue
