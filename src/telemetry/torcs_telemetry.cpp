// The TORCS recorder's live datagram (tools/torcs, TLM_UDP): the CSV columns as 19
// little-endian float32. The conversion to a VehicleSample is the recorded logs' one
// (to_vehicle_sample(TorcsRecord), torcs.hpp), so live and recorded input cue identically.

#include <cmath>

#include "little_endian.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/telemetry/torcs.hpp"

namespace mpcue {

DecodeStatus decode_torcs_telemetry(std::span<const std::uint8_t> bytes,
                                    TelemetrySample& out) noexcept {
  if (bytes.size() < kTorcsPacketSize) return DecodeStatus::kTooShort;
  if (bytes.size() > kTorcsPacketSize) return DecodeStatus::kTooLong;
  std::array<double, kTorcsColumns.size()> columns{};
  for (std::size_t i = 0; i < columns.size(); ++i) {
    columns[i] = wire::read_f32(bytes.data() + 4 * i);
    // Every column feeds the sample (position excepted), and a NaN anywhere is a broken sender.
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
