#include "mpcue/server/output_link.hpp"

namespace mpcue {

OutputLink::OutputLink(const UdpEndpoint& destination) : destination_(destination) {}

void OutputLink::send(std::span<const std::uint8_t> packet) noexcept {
  if (const int err = socket_.send(packet, destination_); err != 0) {
    ++counters_.send_errors;
    counters_.last_send_error = err;
  } else {
    ++counters_.packets_sent;
  }
}

}  // namespace mpcue
