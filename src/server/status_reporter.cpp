#include "mpcue/server/status_reporter.hpp"

#include <chrono>
#include <cstring>

#include <fmt/format.h>

namespace mpcue {

std::string status_line(const StatusSnapshot& s) {
  const ServerCounters& c = s.counters;
  const OutputCounters& o = s.output;
  return fmt::format(
      "t {:7.1f} s  rate {:6.1f} Hz  tick median {:6.1f} us max {:7.1f} us  period p50 {:5.2f} "
      "p99 {:5.2f} max {:6.2f} ms  misses {}  packets {} ok {} rejected {} stale {} resync  "
      "send errors {}{}{}{}  state {}{}\n",
      s.t, s.loop.rate, 1e6 * s.loop.compute_median, 1e6 * s.loop.compute_max,
      1e3 * s.loop.period_p50, 1e3 * s.loop.period_p99, 1e3 * s.loop.period_max, c.deadline_misses,
      c.decode.accepted(), c.decode.rejected(), c.stale_sequence, c.sequence_resyncs, o.send_errors,
      o.send_errors > 0 ? fmt::format(" ({})", std::strerror(o.last_send_error)) : "",
      s.control.refused > 0 ? fmt::format("  control refused {}", s.control.refused) : "",
      controller_status(s.controller), to_string(s.state), s.input_stale ? " (no input)" : "");
}

std::string status_json(const StatusSnapshot& s, bool summary) {
  const ServerCounters& c = s.counters;
  std::string j = fmt::format(
      "{{\"t\": {:.3f}, \"rate_hz\": {:.2f}, \"tick_us_median\": {:.2f}, \"tick_us_p99\": {:.2f}, "
      "\"tick_us_max\": {:.2f}, \"period_ms_p50\": {:.3f}, \"period_ms_p99\": {:.3f}, "
      "\"period_ms_max\": {:.3f}, \"ticks\": {}, \"deadline_misses\": {}, \"packets_ok\": {}, "
      "\"packets_rejected\": {}, \"packets_stale\": {}, \"sequence_resyncs\": {}, "
      "\"watchdog_trips\": {}, \"packets_sent\": {}, \"send_errors\": {}, "
      "\"control_accepted\": {}, \"control_refused\": {}, \"control_ignored\": {}, "
      "\"state\": \"{}\", \"input_stale\": {}",
      s.t, s.loop.rate, 1e6 * s.loop.compute_median, 1e6 * s.loop.compute_p99,
      1e6 * s.loop.compute_max, 1e3 * s.loop.period_p50, 1e3 * s.loop.period_p99,
      1e3 * s.loop.period_max, s.loop.ticks, c.deadline_misses, c.decode.accepted(),
      c.decode.rejected(), c.stale_sequence, c.sequence_resyncs, c.watchdog_trips,
      s.output.packets_sent, s.output.send_errors, s.control.accepted, s.control.refused,
      s.control.ignored, to_string(s.state), s.input_stale ? "true" : "false");
  if (s.controller.enabled)
    j += fmt::format(
        ", \"controller_frames\": {}, \"controller_dropped\": {}, \"controller_errors\": {}, "
        "\"controller_stopped\": {}",
        s.controller.frames_sent, s.controller.frames_dropped, s.controller.send_errors,
        s.controller.stopped ? "true" : "false");
  if (summary)
    j += fmt::format(", \"summary\": true, \"deadline_miss_rate\": {:.6f}",
                     s.loop.deadline_miss_rate());
  return j + "}\n";
}

StatusReporter::StatusReporter(std::ostream* console, std::ostream* json)
    : console_(console), json_(json), thread_([this] { run(); }) {}

StatusReporter::~StatusReporter() {
  stop_.store(true);
  thread_.join();
}

void StatusReporter::publish(const StatusSnapshot& s) noexcept {
  if (!mutex_.try_lock()) return;
  pending_ = s;
  fresh_ = true;
  mutex_.unlock();
}

void StatusReporter::run() {
  for (bool last = false; !last;) {
    last = stop_.load();  // one more pass after stop: nothing published is lost
    std::this_thread::sleep_for(std::chrono::milliseconds(last ? 0 : 50));
    StatusSnapshot s;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!fresh_) continue;
      s = pending_;
      fresh_ = false;
    }
    if (console_) *console_ << status_line(s);
    if (json_) *json_ << status_json(s, false) << std::flush;
  }
}

}  // namespace mpcue
