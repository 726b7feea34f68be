#pragma once
// Simulator telemetry -> VehicleSample (SI, ISO 8855 body axes, specific force f = a - g): one
// adapter per wire format (docs/protocol.md, "Adapters", gives each format's source, units and
// sign conventions). A server picks one by name and calls decode() on every datagram.

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/vehicle/vehicle_sample.hpp"

namespace mpcue {

/// One decoded datagram.
struct TelemetrySample {
  VehicleSample vehicle;
  /// The sender's packet counter or clock, for dropping duplicate and out-of-order packets;
  /// meaningful only if has_sequence (formats without one: order by vehicle.t).
  std::uint32_t sequence = 0;
  bool has_sequence = false;
};

/// Serial-number order of 32-bit sequence numbers (RFC 1982): true if `candidate` comes after
/// `last`, across the wrap from 2^32 - 1 to 0 (a half-range jump counts as older). Equal is not
/// newer: a duplicate.
[[nodiscard]] constexpr bool sequence_is_newer(std::uint32_t candidate,
                                               std::uint32_t last) noexcept {
  const std::uint32_t ahead = candidate - last;  // modulo 2^32
  return ahead != 0 && ahead < 0x80000000u;
}

class TelemetryAdapter {
 public:
  virtual ~TelemetryAdapter() = default;
  /// The format's name, as make_telemetry_adapter() takes it.
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  /// kOk and `out` filled, or the reason and `out` untouched. Real-time: no allocation, no
  /// exceptions, bounded time, any bytes.
  [[nodiscard]] virtual DecodeStatus decode(std::span<const std::uint8_t> bytes,
                                            TelemetrySample& out) const noexcept = 0;
  /// The same, for a caller that needs only the vehicle sample.
  [[nodiscard]] DecodeStatus decode(std::span<const std::uint8_t> bytes,
                                    VehicleSample& out) const noexcept {
    TelemetrySample sample;
    const DecodeStatus status = decode(bytes, sample);
    if (status == DecodeStatus::kOk) out = sample.vehicle;
    return status;
  }
};

/// "mpcue", "torcs", "forza", "beamng".
[[nodiscard]] std::span<const std::string_view> telemetry_format_names() noexcept;

/// Set-up code: throws std::invalid_argument naming the known formats for an unknown name.
[[nodiscard]] std::unique_ptr<TelemetryAdapter> make_telemetry_adapter(std::string_view name);

// The adapters' decoders, also usable directly (and by the fuzz targets).

/// mpcue's native input packet (native_protocol.hpp); sequence = the packet's sequence number.
[[nodiscard]] DecodeStatus decode_native_telemetry(std::span<const std::uint8_t> bytes,
                                                   TelemetrySample& out) noexcept;

/// The TORCS recorder's live TLM_UDP datagram: 19 little-endian float32 in kTorcsColumns order,
/// 76 bytes, converted by to_vehicle_sample(TorcsRecord). No sequence.
inline constexpr std::size_t kTorcsPacketSize = 76;
[[nodiscard]] DecodeStatus decode_torcs_telemetry(std::span<const std::uint8_t> bytes,
                                                  TelemetrySample& out) noexcept;

/// Forza Motorsport 7 / 2023, Forza Horizon 4/5/6 "Data Out": Sled (232 bytes) or one of the
/// Dash variants (311, 324, 331 bytes), of which only the Sled part is read. IsRaceOn = 0 ->
/// paused. sequence = TimestampMS (it wraps; see docs).
inline constexpr std::size_t kForzaSledSize = 232;
[[nodiscard]] DecodeStatus decode_forza_telemetry(std::span<const std::uint8_t> bytes,
                                                  TelemetrySample& out) noexcept;

/// BeamNG.drive / BeamNG.tech MotionSim "BNG1": 88 bytes. No sequence.
inline constexpr std::size_t kBeamngPacketSize = 88;
[[nodiscard]] DecodeStatus decode_beamng_telemetry(std::span<const std::uint8_t> bytes,
                                                   TelemetrySample& out) noexcept;

}  // namespace mpcue
