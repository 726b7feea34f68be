#pragma once
// Forza "Data Out" telemetry (Forza Motorsport 7 / 2023, Forza Horizon 4/5/6): its decoder, the
// adapter "forza" (docs/protocol.md, "Adapters", gives its frames and the mapping to ISO 8855).

#include <cstddef>
#include <cstdint>
#include <span>

#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"

namespace mpcue {

/// The Sled variant's size; the Dash variants (311, 324, 331 bytes) start with it.
inline constexpr std::size_t kForzaSledSize = 232;

/// Sled or one of the Dash variants, of which only the Sled part is read. IsRaceOn = 0 ->
/// paused. sequence = TimestampMS (it wraps; see docs). Real-time: no allocation, no
/// exceptions, any bytes; kOk and `out` filled, or the reason and `out` untouched.
[[nodiscard]] DecodeStatus decode_forza_telemetry(std::span<const std::uint8_t> bytes,
                                                  TelemetrySample& out) noexcept;

}  // namespace mpcue
