#pragma once
// Simulator telemetry -> VehicleSample (SI, ISO 8855 body axes, specific force f = a - g): one
// adapter per wire format, chosen by name (docs/protocol.md, "Adapters", gives each format's
// source, units and sign conventions). A server picks one and calls decode() on every datagram.
// Each format's decoder is declared in its own header (native_protocol.hpp, torcs.hpp,
// forza.hpp, beamng.hpp); src/telemetry/telemetry_adapter.cpp holds the one table of names and
// decoders.

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>

#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// What every format's decoder is: kOk and `out` filled, or the reason and `out` untouched.
/// Real-time: no allocation, no exceptions, bounded time, any bytes.
using TelemetryDecoder = DecodeStatus (*)(std::span<const std::uint8_t> bytes,
                                          TelemetrySample& out) noexcept;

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

}  // namespace mpcue
