#include "mpcue/server/telemetry_input.hpp"

#include <span>

namespace mpcue {

TelemetryInput::TelemetryInput(const UdpEndpoint& listen, std::optional<std::uint32_t> source)
    : socket_(listen), source_(source) {}

std::size_t TelemetryInput::read_into(MotionServer& server) noexcept {
  std::size_t handed = 0;
  for (int i = 0; i < kMaxDatagramsPerTick; ++i) {
    const UdpReceipt r = socket_.receive(buffer_);
    if (!r.has_datagram()) break;
    if (source_ && r.from.address != *source_) continue;
    server.receive(std::span<const std::uint8_t>(buffer_.data(), r.size));
    ++handed;
  }
  return handed;
}

}  // namespace mpcue
