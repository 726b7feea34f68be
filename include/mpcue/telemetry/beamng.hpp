#pragma once
// BeamNG.drive / BeamNG.tech MotionSim "BNG1" telemetry: its decoder, the adapter "beamng"
// (docs/protocol.md, "Adapters", gives its frames and the mapping to ISO 8855).

#include <cstddef>
#include <cstdint>
#include <span>

#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"

namespace mpcue {

inline constexpr std::size_t kBeamngPacketSize = 88;

/// One "BNG1" packet. No sequence. Real-time: no allocation, no exceptions, any bytes; kOk and
/// `out` filled, or the reason and `out` untouched.
[[nodiscard]] DecodeStatus decode_beamng_telemetry(std::span<const std::uint8_t> bytes,
                                                   TelemetrySample& out) noexcept;

}  // namespace mpcue
