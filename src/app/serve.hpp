#pragma once
// `mpcue serve`: the real-time loop around MotionServer (motion_server.hpp). UDP in (the
// simulator's telemetry, every valid sample anti-alias filtered to the control rate), a fixed-rate
// tick on an absolute monotonic clock, UDP out (native output packets), a text control port
// (commands from 127.0.0.1 or --control-source only; every waiting datagram read each tick, a stop
// winning), the live view's page and buttons (--http), a status line once a second and the same as
// JSON lines, a clean park on SIGINT/SIGTERM, an error when no output packet can be sent.
// docs/protocol.md describes the packets.
//
// The pieces are the server stage's (include/mpcue/server/: TelemetryInput, ControlPort,
// OutputLink, StatusReporter, real_time.hpp); this command checks the options, wires them and
// keeps the schedule.

#include <string>
#include <vector>

#include "mpcue/server/control_port.hpp"
#include "mpcue/server/motion_server.hpp"

namespace mpcue {

struct ServeOptions {
  std::string listen = "127.0.0.1:5601";  ///< where telemetry arrives
  std::string send = "127.0.0.1:5602";    ///< where output packets go
  std::string source;                     ///< accept telemetry only from this host (empty: any)
  std::string control;  ///< control port ADDR:PORT (empty: none): "park", "resume", "stop", "quit"
  /// hosts whose control commands are obeyed besides 127.0.0.1 (others: refused, counted)
  std::vector<std::string> control_sources;
  std::string algorithm = "mpc";
  std::string platform = "generic-mid";
  std::string config;  ///< TOML file (empty: defaults)
  /// The MPC's lap memory kept between drives: read at the start when the file exists, written
  /// when the server stops (empty: none; docs/mpc.md).
  std::string lap_memory;
  double rate = 100.0;       ///< Hz; must match the configuration's control period
  double output_rate = 0.0;  ///< Hz, packets out: a whole multiple of `rate` (0: `rate`)
  double duration = 0.0;     ///< s, then park and exit (0: until a signal or "quit")
  std::string status_json;   ///< JSON status lines to this file ("-": standard output)
  /// TOML file of an output to a motion controller (docs/controller-output.md; empty: none)
  std::string controller_output;
  std::string http;            ///< live view on [HOST:]PORT (empty: none; docs/live-view.md)
  bool quiet = false;          ///< no console status line
  bool realtime = false;       ///< lock memory and run the loop under SCHED_FIFO
  int realtime_priority = 50;  ///< SCHED_FIFO priority, 1..99
  ServerSettings server;
};

/// Runs until a signal, "quit" or the duration; returns the process exit code. Throws
/// std::invalid_argument / ConfigError for bad options (before any motion).
int serve(const ServeOptions& options);

}  // namespace mpcue
