#pragma once
// The output to a motion controller that does not read mpcue's output packet (`serve
// --controller-output FILE`, docs/controller-output.md): each control tick (or with every output
// packet) one frame of a compiled template (controller_frame.hpp), over UDP or a serial port.
//
// Never stalls the loop: the serial port is raw 8N1 and non-blocking, and a frame the port cannot
// take now is dropped and counted (the next tick has a newer one); the tail of a frame the port
// took only part of is finished before the next frame, so that the controller never sees two
// frames interleaved. Safety: a serial error (a write failing other than "would block", the
// device gone) stops the output for good: no frame is written after it, so a stale frame is never
// repeated, and write() reports it once so that the server parks (on_error = "park").

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mpcue/config/controller_output_file.hpp"
#include "mpcue/platform/platform_description.hpp"
#include "mpcue/server/controller_frame.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {

/// The controller output since start (all zero when there is none).
struct ControllerCounters {
  bool enabled = false;
  std::uint64_t frames_sent = 0;     ///< written whole (or their tail queued to finish next)
  std::uint64_t frames_dropped = 0;  ///< the port would have blocked: not written
  std::uint64_t send_errors = 0;     ///< UDP sends that failed (not fatal)
  int last_error = 0;                ///< the errno of the last failure
  bool stopped = false;              ///< a serial error stopped the output
  int stop_error = 0;                ///< its errno
};

class ControllerOutput {
 public:
  /// Set-up: resolves the preset, compiles the template and the start and stop frames for
  /// `platform`, opens the transport and writes the start frame. Throws std::invalid_argument
  /// (a bad template, key or baud rate: one line) or std::runtime_error (the device or socket
  /// cannot be opened or configured).
  ControllerOutput(const ControllerOutputSettings& settings, const PlatformDescription& platform);
  /// Writes the stop frame (if the output has not stopped) and closes.
  ~ControllerOutput();
  ControllerOutput(const ControllerOutput&) = delete;
  ControllerOutput& operator=(const ControllerOutput&) = delete;

  /// One frame of `packet`. True exactly once: on the write whose serial error stopped the
  /// output (then nothing more is written). Real-time: no allocation, no exceptions, never
  /// blocks.
  bool write(const native::OutputPacket& packet) noexcept;

  [[nodiscard]] const ControllerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const ControllerOutputSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] const FrameProgram& program() const noexcept { return program_; }
  /// "serial /dev/ttyUSB0 at 500000 baud, preset smc3", for the start-up line.
  [[nodiscard]] const std::string& description() const noexcept { return description_; }

 private:
  bool write_bytes(const std::uint8_t* bytes, std::size_t n) noexcept;
  void stop_output(int error) noexcept;

  ControllerOutputSettings settings_;
  FrameProgram program_;
  std::vector<std::uint8_t> start_, stop_;
  std::string description_;
  int fd_ = -1;  // serial
  UdpSocket socket_;
  UdpEndpoint destination_;
  std::uint32_t sequence_ = 0;
  std::array<std::uint8_t, kMaxControllerFrame> frame_{};
  std::array<std::uint8_t, kMaxControllerFrame> pending_{};  // a frame's unwritten tail
  std::size_t pending_begin_ = 0, pending_end_ = 0;
  ControllerCounters counters_;
};

/// "controller 1234 frames, 5 dropped" / "controller STOPPED (Input/output error)" for the status
/// line; "" when there is no controller output.
[[nodiscard]] std::string controller_status(const ControllerCounters& c);

}  // namespace mpcue
