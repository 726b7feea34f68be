#include "serve.hpp"

#include <array>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/run/lap_memory_file.hpp"
#include "mpcue/server/control_port.hpp"
#include "mpcue/server/controller_output.hpp"
#include "mpcue/server/live_frame.hpp"
#include "mpcue/server/live_view.hpp"
#include "mpcue/server/loop_statistics.hpp"
#include "mpcue/server/output_link.hpp"
#include "mpcue/server/real_time.hpp"
#include "mpcue/server/status_reporter.hpp"
#include "mpcue/server/telemetry_input.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {
namespace {

// s of failed sends, from start, after which an output no packet reaches is an error.
constexpr double kSendGrace = 1.0;

std::atomic<bool> g_signalled{false};
extern "C" void on_signal(int) { g_signalled.store(true); }

// Set-up errors of the server stage, prefixed with the command (its messages name the address
// or the system's refusal, not the option).
template <class F>
auto set_up(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("serve: ") + what + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("serve: ") + what + e.what());
  }
}

UdpEndpoint endpoint(const std::string& text) {
  return set_up("", [&] { return parse_udp_endpoint(text); });
}

std::uint32_t address(const std::string& host) {
  return set_up("", [&] { return parse_ipv4_address(host); });
}

}  // namespace

int serve(const ServeOptions& o) {
  if (!(std::isfinite(o.rate) && o.rate >= 10.0 && o.rate <= 2000.0))
    throw std::invalid_argument("serve: --rate must be in [10, 2000] Hz");
  // The configuration is checked at the control period it runs at (--rate), not its file's.
  RunConfiguration config =
      o.config.empty() ? default_configuration() : load_configuration(o.config, 1.0 / o.rate);
  config.sample_time = 1.0 / o.rate;
  if (o.config.empty()) validate_configuration(config, "serve --rate");
  if (!(o.duration >= 0.0)) throw std::invalid_argument("serve: --duration must be >= 0");
  const double output_rate = o.output_rate > 0.0 ? o.output_rate : o.rate;
  const long per_tick = std::lround(output_rate / o.rate);  // packets per control period
  if (!(std::isfinite(output_rate) && output_rate <= 2000.0 && per_tick >= 1 &&
        std::abs(static_cast<double>(per_tick) * o.rate - output_rate) <= 1e-6 * output_rate))
    throw std::invalid_argument(
        "serve: --output-rate must be a whole multiple of --rate, at most 2000 Hz");
  if (o.realtime && (o.realtime_priority < 1 || o.realtime_priority > 99))
    throw std::invalid_argument("serve: --rt-priority must be in [1, 99]");
  const UdpEndpoint listen = endpoint(o.listen), send_to = endpoint(o.send);
  std::optional<std::uint32_t> source;
  if (!o.source.empty()) source = address(o.source);
  const PlatformDescription platform = resolve_platform_description(o.platform);
  MotionServer server(config, o.algorithm, platform, o.server);
  const bool lap_memory_loaded =
      !o.lap_memory.empty() && read_lap_memory(server.chain_for_set_up(), o.lap_memory);
  if (lap_memory_loaded && !o.quiet)
    std::cerr << fmt::format("mpcue serve: lap memory read from {} (a lap of {:.0f} m)\n",
                             o.lap_memory, server.chain().track_preview()->lap_length());
  TelemetryInput input = set_up("", [&] { return TelemetryInput(listen, source); });
  OutputLink output = set_up("", [&] { return OutputLink(send_to); });
  std::optional<ControllerOutput> controller;
  if (!o.controller_output.empty()) {
    const ControllerOutputSettings settings = load_controller_output(o.controller_output);
    set_up("", [&] { controller.emplace(settings, platform); });
  }
  std::optional<ControlPort> control;
  if (!o.control.empty()) {
    const UdpEndpoint control_endpoint = endpoint(o.control);
    std::vector<std::uint32_t> allowed;
    for (const std::string& host : o.control_sources) allowed.push_back(address(host));
    set_up("", [&] { control.emplace(control_endpoint, allowed); });
  } else if (!o.control_sources.empty()) {
    throw std::invalid_argument("serve: --control-source needs --control");
  }
  // The live view: its HTTP threads start here, before --realtime, at normal priority.
  std::optional<LiveFeed> live_feed;
  OperatorMailbox live_commands;
  std::optional<LiveViewServer> live_view;
  if (!o.http.empty()) {
    const LiveViewSettings http = set_up("", [&] { return parse_live_view_address(o.http); });
    live_feed.emplace(config);
    set_up("", [&] { live_view.emplace(http, platform, live_feed->channel(), live_commands); });
    // Always printed (also with --quiet): the token is what lets a remote browser park the rig.
    std::cerr << fmt::format("mpcue serve: live view on {}, control token {}\n", live_view->url(),
                             live_view->token());
  }
  std::ofstream json_file;
  std::ostream* json = nullptr;
  if (o.status_json == "-") {
    json = &std::cout;
  } else if (!o.status_json.empty()) {
    json_file.open(o.status_json);
    if (!json_file) throw std::runtime_error("serve: cannot write " + o.status_json);
    json = &json_file;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!o.quiet)
    std::cerr << fmt::format(
        "mpcue serve: {} telemetry on {}, output to {}{}, {} at {:g} Hz on '{}'{}{}\n",
        o.server.format, to_string(listen), to_string(send_to),
        per_tick > 1 ? fmt::format(" at {:g} Hz", output_rate) : "", o.algorithm, o.rate,
        o.platform, control ? fmt::format(", control on {}", o.control) : "",
        o.realtime ? fmt::format(", SCHED_FIFO {}", o.realtime_priority) : "");
  if (!o.quiet && controller)
    std::cerr << fmt::format(
        "mpcue serve: controller output: {}, a frame each {}\n", controller->description(),
        controller->settings().every == ControllerOutputSettings::Every::kTick ? "control tick"
                                                                               : "output packet");

  const double T = config.sample_time;
  LoopStatistics window(T), run(T);
  LoopSummary last_window;  // the last status window's, for the live view
  std::array<std::uint8_t, native::kOutputPacketSize> packet{};
  std::optional<StatusReporter> reporter;
  // Before --realtime: the reporter stays a normal thread.
  reporter.emplace(o.quiet ? nullptr : &std::cerr, json);
  if (o.realtime)
    set_up("--realtime: ", [&] { enter_real_time({.priority = o.realtime_priority}); });
  const double start = monotonic_time();
  // A frame to the controller; a serial error stops that output for good and, by default, parks
  // the platform (docs/controller-output.md, "Safety").
  const auto to_controller = [&controller, &server](const native::OutputPacket& p) {
    if (controller->write(p) &&
        controller->settings().on_error == ControllerOutputSettings::OnError::kPark)
      server.request_park();
  };
  const bool controller_every_packet =
      controller && controller->settings().every == ControllerOutputSettings::Every::kOutputPacket;
  const auto snapshot = [&server, &output, &control, &controller, start](double now,
                                                                         const LoopSummary& loop) {
    StatusSnapshot s;
    s.t = now - start;
    s.loop = loop;
    s.counters = server.counters();
    s.output = output.counters();
    if (control) s.control = control->counters();
    if (controller) s.controller = controller->counters();
    s.state = server.state();
    s.input_stale = server.input_stale();
    return s;
  };
  const double T_out = T / static_cast<double>(per_tick);
  double next = start, last_wake = -1.0, last_status = start;
  bool quitting = false;
  double quit_started = 0.0, wake = 0.0;  // set at every wake-up
  long slot = 0;                          // 0: a control tick; 1 .. per_tick - 1: between ticks
  for (;;) {
    sleep_until(next, g_signalled);
    wake = monotonic_time();
    if (slot != 0) {
      // Between control ticks: the last command carried forward to now.
      const double tau = wake - last_wake;
      if (tau < T) {
        const native::OutputPacket& between = server.extrapolate(wake - start, tau);
        native::encode_output(between, packet);
        output.send(packet);
        if (controller_every_packet) to_controller(between);
      }
      slot = (slot + 1) % per_tick;
      next += T_out;
      continue;
    }
    const bool missed = wake - next > 0.5 * T;  // started more than half a period late
    // Telemetry: everything waiting (bounded), every valid sample into the anti-alias filter.
    (void)input.read_into(server);
    ControlRequest request;
    if (control) {
      // Every waiting datagram within a quarter period, so that no flood holds a command back.
      request = control->read(wake + 0.25 * T);
      if (request.quit) g_signalled.store(true);
    }
    if (live_view) {  // the page's buttons: an atomic exchange, never a wait
      request.motion = prevailing_command(request.motion, live_commands.take());
    }
    if (request.motion == ControlCommand::kEmergencyStop) server.emergency_stop();
    if (request.motion == ControlCommand::kPark) server.request_park();
    if (request.motion == ControlCommand::kResume) server.request_resume();
    if ((g_signalled.load() || (o.duration > 0.0 && wake - start >= o.duration)) && !quitting) {
      quitting = true;
      quit_started = wake;
      server.request_park();
    }
    const double t0 = monotonic_time();
    const native::OutputPacket& out = server.tick(wake - start, missed);
    const double compute = monotonic_time() - t0;
    native::encode_output(out, packet);
    output.send(packet);
    if (controller) to_controller(out);
    // Nothing reaches the platform: an error, not a silent run.
    if (output.counters().packets_sent == 0 && wake - start >= kSendGrace) break;

    const double period = last_wake < 0.0 ? -1.0 : wake - last_wake;
    window.record(period, compute, missed);
    run.record(period, compute, missed);
    last_wake = wake;
    if (live_feed)
      live_feed->publish(server, out, output.counters(), {period, compute, last_window});
    if (wake - last_status >= 1.0) {
      last_window = window.summary(wake - last_status);
      reporter->publish(snapshot(wake, last_window));
      window.clear();
      last_status = wake;
    }
    // Quit once parked (a hexapod) or washed out (a Cartesian platform: 3 s), at most 15 s.
    if (quitting) {
      const MotionState s = server.state();
      const bool done = server.has_hexapod()
                            ? s == MotionState::kParked || s == MotionState::kStopped
                            : wake - quit_started > 3.0;
      if (done || wake - quit_started > 15.0) break;
    }
    next += T_out;
    slot = (slot + 1) % per_tick;
    if (wake - next > 1.0) {  // a long stall (suspend): do not run ticks in a burst
      next = wake;
      slot = 0;
    }
  }
  reporter.reset();  // its last line is written before the summary
  if (!o.lap_memory.empty()) {
    const bool written = write_lap_memory(server.chain(), o.lap_memory);
    if (!o.quiet)
      std::cerr << fmt::format(
          "mpcue serve: lap memory {}\n",
          written ? "written to " + o.lap_memory : "not written: no lap was remembered");
  }
  const StatusSnapshot summary = snapshot(wake, run.summary(wake - start));
  if (json) *json << status_json(summary, true) << std::flush;
  const OutputCounters& sent = output.counters();
  if (sent.packets_sent == 0 && sent.send_errors > 0)
    throw std::runtime_error(
        fmt::format("serve: no output packet could be sent to {}: {} (all {} sends failed)",
                    to_string(send_to), std::strerror(sent.last_send_error), sent.send_errors));
  if (!o.quiet) std::cerr << "mpcue serve: whole run: " << status_line(summary);
  if (controller && controller->counters().stopped)
    throw std::runtime_error(fmt::format(
        "serve: the controller output stopped after a serial error ({}) at frame {}{}",
        std::strerror(controller->counters().stop_error), controller->counters().frames_sent,
        controller->settings().on_error == ControllerOutputSettings::OnError::kPark
            ? "; the platform was parked"
            : ""));
  return 0;
}

}  // namespace mpcue
