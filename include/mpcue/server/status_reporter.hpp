#pragma once
// The status of `mpcue serve`: a line on the console and one JSON object per line (--status-json)
// once a second, and the same for the whole run at exit (docs/protocol.md, "Status and
// summary"). Formatting and writing are I/O, so they run on a thread of their own: the real-time
// loop only hands a snapshot over, with try_lock, and never waits for the writer.

#include <atomic>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

#include "mpcue/platform/motion_supervisor.hpp"
#include "mpcue/server/control_port.hpp"
#include "mpcue/server/controller_output.hpp"
#include "mpcue/server/loop_statistics.hpp"
#include "mpcue/server/motion_server.hpp"
#include "mpcue/server/output_link.hpp"

namespace mpcue {

/// What the status shows: one window's loop figures (or the whole run's, for the summary) and
/// the counters since start. A value: copied across threads.
struct StatusSnapshot {
  double t = 0.0;  ///< s since start
  LoopSummary loop;
  ServerCounters counters;
  OutputCounters output;
  ControlCounters control;
  ControllerCounters controller;  ///< all zero without --controller-output
  MotionState state = MotionState::kParked;
  bool input_stale = false;
};

/// The console status line (ends in '\n').
[[nodiscard]] std::string status_line(const StatusSnapshot& s);
/// One JSON object on one line (ends in '\n'); with `summary`, marked as the whole run's and
/// with its deadline-miss rate.
[[nodiscard]] std::string status_json(const StatusSnapshot& s, bool summary);

/// Writes published snapshots off the real-time thread: polls every 50 ms, writes the latest
/// one (a snapshot published while the writer holds the lock is skipped, never waited for) and,
/// when destroyed, the last one published. Start it before enter_real_time(), so that it keeps
/// normal priority.
class StatusReporter {
 public:
  /// `console` gets status_line, `json` status_json; either may be null (not written).
  StatusReporter(std::ostream* console, std::ostream* json);
  ~StatusReporter();
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  /// Real-time: no allocation, no waiting.
  void publish(const StatusSnapshot& s) noexcept;

 private:
  void run();

  std::ostream* console_;
  std::ostream* json_;
  std::mutex mutex_;
  StatusSnapshot pending_;
  bool fresh_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts once the rest is initialised
};

}  // namespace mpcue
