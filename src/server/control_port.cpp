#include "mpcue/server/control_port.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "mpcue/server/real_time.hpp"

namespace mpcue {

ControlCommand parse_control_command(std::span<const std::uint8_t> datagram) noexcept {
  std::string_view text(reinterpret_cast<const char*>(datagram.data()), datagram.size());
  const auto blank = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (!text.empty() && blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && blank(text.back())) text.remove_suffix(1);
  if (text == "park") return ControlCommand::kPark;
  if (text == "resume") return ControlCommand::kResume;
  if (text == "stop") return ControlCommand::kEmergencyStop;
  if (text == "quit") return ControlCommand::kQuit;
  return ControlCommand::kNone;
}

ControlCommand prevailing_command(ControlCommand held, ControlCommand next) noexcept {
  const auto rank = [](ControlCommand c) {
    switch (c) {
      case ControlCommand::kEmergencyStop:
        return 3;
      case ControlCommand::kPark:
        return 2;
      case ControlCommand::kResume:
        return 1;
      default:
        return 0;
    }
  };
  const ControlCommand winner = rank(next) > rank(held) ? next : held;
  return rank(winner) > 0 ? winner : ControlCommand::kNone;
}

ControlPort::ControlPort(const UdpEndpoint& endpoint,
                         std::span<const std::uint32_t> allowed_sources)
    : socket_(endpoint) {
  (void)socket_.set_receive_buffer(1 << 20);
  allowed_.push_back(kLoopbackAddress);
  allowed_.insert(allowed_.end(), allowed_sources.begin(), allowed_sources.end());
}

bool ControlPort::allowed(std::uint32_t address) const noexcept {
  return std::find(allowed_.begin(), allowed_.end(), address) != allowed_.end();
}

ControlRequest ControlPort::read(double budget_end) noexcept {
  ControlRequest request;
  for (int i = 0; i < kMaxDatagramsPerTick; ++i) {
    if (i % 64 == 63 && monotonic_time() > budget_end) break;
    const UdpReceipt r = socket_.receive(buffer_);
    if (!r.has_datagram()) break;
    if (!allowed(r.from.address)) {
      ++counters_.refused;
      continue;
    }
    const ControlCommand command =
        parse_control_command(std::span<const std::uint8_t>(buffer_.data(), r.size));
    if (command == ControlCommand::kNone) {
      ++counters_.ignored;
      continue;
    }
    ++counters_.accepted;
    request.motion = prevailing_command(request.motion, command);
    if (command == ControlCommand::kQuit) request.quit = true;
  }
  return request;
}

}  // namespace mpcue
