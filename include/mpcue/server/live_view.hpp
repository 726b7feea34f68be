#pragma once
// The live view of `mpcue serve --http HOST:PORT` (docs/live-view.md): a web page with the
// platform in 3D, scrolling traces of the cues and the legs, the server's state and counters, and
// park, resume and stop buttons.
//
// Threads. The HTTP server (cpp-httplib) runs on threads of its own, started before the loop
// enters real time, so that they keep normal priority. The loop publishes one LiveFrame per tick
// into a seqlock (live_frame.hpp) and polls the OperatorMailbox once per tick (an atomic
// exchange); neither ever waits for the HTTP threads. Each Server-Sent Events stream samples the
// newest frame at its own rate (30 Hz by default, at most 60) and formats it there.
//
// Control. park and resume need the token printed at start-up: the page served to a loopback
// peer has it embedded; any other client must present it (header X-Mpcue-Token or ?token=).
// A stop always works, with or without a token (stopping is never the unsafe direction).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "mpcue/platform/platform_description.hpp"
#include "mpcue/server/control_port.hpp"
#include "mpcue/server/live_frame.hpp"

namespace mpcue {

/// Operator commands from the HTTP threads to the loop: any thread posts, the loop takes.
/// Lock-free; of commands posted between two takes the prevailing one is kept (a stop over
/// everything, a park over a resume: prevailing_command()).
class OperatorMailbox {
 public:
  void post(ControlCommand command) noexcept;
  /// The loop, once per tick: the prevailing command posted since the last take (or kNone).
  [[nodiscard]] ControlCommand take() noexcept;

 private:
  std::atomic<int> pending_{static_cast<int>(ControlCommand::kNone)};
};
static_assert(std::atomic<int>::is_always_lock_free);

struct LiveViewSettings {
  std::string host = "127.0.0.1";  ///< IPv4 address to listen on
  int port = 8080;                 ///< 0: the system picks one (port())
  std::string token;               ///< empty: a random one (token())
  /// Debian's libjs-three (three.min.js, examples/js/controls/OrbitControls.js); without it the
  /// page shows the traces and figures and says the 3D view needs that package.
  std::string three_dir = "/usr/share/javascript/three";
  int max_streams = 16;  ///< concurrent event streams; more are refused (503)
};

/// "PORT" (on 127.0.0.1) or "HOST:PORT" (an IPv4 address). Throws std::invalid_argument.
[[nodiscard]] LiveViewSettings parse_live_view_address(const std::string& text);

/// The page, its data and its buttons. Set-up throws std::runtime_error when the address cannot
/// be bound (naming it).
class LiveViewServer {
 public:
  LiveViewServer(const LiveViewSettings& settings, const PlatformDescription& platform,
                 const LiveFrameChannel& frames, OperatorMailbox& mailbox);
  ~LiveViewServer();
  LiveViewServer(const LiveViewServer&) = delete;
  LiveViewServer& operator=(const LiveViewServer&) = delete;

  [[nodiscard]] int port() const noexcept;
  [[nodiscard]] const std::string& token() const noexcept;
  /// http://HOST:PORT/
  [[nodiscard]] std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One frame as the page's JSON (the event stream's data; docs/live-view.md).
[[nodiscard]] std::string live_frame_json(const LiveFrame& frame);
/// The platform as the page draws it: Cartesian limits and, for a hexapod, its joints, motion
/// reference point, neutral height and strokes.
[[nodiscard]] std::string live_platform_json(const PlatformDescription& platform);

}  // namespace mpcue
