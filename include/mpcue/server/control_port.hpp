#pragma once
// The operator's control port of `mpcue serve`: text datagrams "park", "resume", "stop"
// (emergency stop) and "quit", from 127.0.0.1 and the allowed hosts only (anyone who can send to
// the port must not be able to move the rig: others are refused and counted). Each tick reads
// every waiting datagram, so that no flood holds a command back to a later tick, within a time
// budget; of one tick's commands a stop wins over all else, a park over a resume.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {

/// A control-port datagram: "park", "resume", "stop" (emergency stop) or "quit", surrounding
/// white space ignored; anything else is kNone. Real-time safe (no allocation).
enum class ControlCommand { kNone, kPark, kResume, kEmergencyStop, kQuit };
[[nodiscard]] ControlCommand parse_control_command(std::span<const std::uint8_t> datagram) noexcept;

/// Of two motion commands received in the same tick, the one that is obeyed, in either order:
/// a stop wins over everything, a park over a resume; kQuit and kNone give kNone (a quit is
/// obeyed besides). Real-time safe.
[[nodiscard]] ControlCommand prevailing_command(ControlCommand held, ControlCommand next) noexcept;

/// Control datagrams since start.
struct ControlCounters {
  std::uint64_t accepted = 0;  ///< a command from an allowed address
  std::uint64_t refused = 0;   ///< from an address not allowed
  std::uint64_t ignored = 0;   ///< from an allowed address, not a command
};

/// What one tick's control datagrams ask for.
struct ControlRequest {
  ControlCommand motion = ControlCommand::kNone;  ///< the prevailing park / resume / stop
  bool quit = false;                              ///< a "quit" among them
};

class ControlPort {
 public:
  /// Datagrams read per tick at most (the time budget usually ends the read first): a socket
  /// buffer of 1 MB holds about a thousand small datagrams.
  static constexpr int kMaxDatagramsPerTick = 4096;

  /// Set-up: binds `endpoint` with a 1 MB receive buffer (a flood between two ticks must not
  /// fill it and drop a stop); commands are obeyed from 127.0.0.1 and `allowed_sources`
  /// (IPv4 addresses, host byte order). Throws std::runtime_error naming the address.
  ControlPort(const UdpEndpoint& endpoint, std::span<const std::uint32_t> allowed_sources);

  /// Every waiting datagram, at most kMaxDatagramsPerTick, until monotonic_time() passes
  /// `budget_end` (looked at every 64 datagrams). Real-time: no allocation, no exceptions.
  [[nodiscard]] ControlRequest read(double budget_end) noexcept;

  [[nodiscard]] const ControlCounters& counters() const noexcept { return counters_; }
  /// Where it is bound (the port the system picked, for port 0).
  [[nodiscard]] UdpEndpoint local_endpoint() const noexcept { return socket_.local_endpoint(); }

 private:
  [[nodiscard]] bool allowed(std::uint32_t address) const noexcept;

  UdpSocket socket_;
  std::vector<std::uint32_t> allowed_;
  ControlCounters counters_;
  std::array<std::uint8_t, 2048> buffer_{};
};

}  // namespace mpcue
