#include "serve.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "mpcue/config/configuration.hpp"
#include "mpcue/server/loop_statistics.hpp"

namespace mpcue {
namespace {

// Control datagrams read per tick at most (the time budget, a quarter period, usually ends the
// read first): a socket buffer of 1 MB holds about a thousand small datagrams.
constexpr int kControlDatagramsPerTick = 4096;
// s of failed sends, from start, after which an output no packet reaches is an error.
constexpr double kSendGrace = 1.0;

std::atomic<bool> g_signalled{false};
extern "C" void on_signal(int) { g_signalled.store(true); }

double monotonic_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sleep_until(double t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(t));
  ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (g_signalled.load()) return;
  }
}

sockaddr_in to_address(const Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(e.port));
  const std::string host = e.host == "localhost" ? "127.0.0.1" : e.host;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw std::invalid_argument("serve: not an IPv4 address: '" + e.host + "'");
  return a;
}

// A non-blocking UDP socket, optionally bound; closed on destruction.
class UdpSocket {
 public:
  explicit UdpSocket(const Endpoint* bind_to) : fd_(socket(AF_INET, SOCK_DGRAM, 0)) {
    if (fd_ < 0) throw std::runtime_error(std::string("serve: socket: ") + std::strerror(errno));
    fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
    if (bind_to) {
      const sockaddr_in a = to_address(*bind_to);
      if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
        throw std::runtime_error(fmt::format("serve: cannot listen on {}:{}: {}", bind_to->host,
                                             bind_to->port, std::strerror(errno)));
    }
  }
  ~UdpSocket() { close(fd_); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  /// One datagram into `buffer` (its size if longer: truncated datagrams are then "too long"
  /// for every format); -1 if none is waiting.
  long receive(std::span<std::uint8_t> buffer, sockaddr_in& from) const {
    socklen_t len = sizeof from;
    const ssize_t n = recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from), &len);
    return n < 0 ? -1 : static_cast<long>(n);
  }
  /// 0 if the datagram went out, else the errno.
  int send(std::span<const std::uint8_t> bytes, const sockaddr_in& to) const {
    const ssize_t n = sendto(fd_, bytes.data(), bytes.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
    return n < 0 ? errno : 0;
  }
  /// A receive buffer of about `bytes` (the kernel caps it at net.core.rmem_max).
  void enlarge_receive_buffer(int bytes) const {
    (void)setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  }

 private:
  int fd_;
};

// The loop's own counters, since start: output packets and control datagrams.
struct LinkCounters {
  std::uint64_t packets_sent = 0;
  std::uint64_t send_errors = 0;  // sendto failed
  int last_send_error = 0;        // its errno
  std::uint64_t control_accepted = 0;
  std::uint64_t control_refused = 0;  // from an address not allowed
  std::uint64_t control_ignored = 0;  // from an allowed address, not a command
};

// What the status line and the JSON stream show: one window's loop figures (or the whole run's,
// for the summary at exit) and the cumulative counters.
struct StatusSnapshot {
  double t = 0.0;  // s since start
  LoopSummary loop;
  ServerCounters counters;
  LinkCounters link;
  MotionState state = MotionState::kParked;
  bool input_stale = false;
};

std::string status_line(const StatusSnapshot& s) {
  const ServerCounters& c = s.counters;
  const LinkCounters& l = s.link;
  return fmt::format(
      "t {:7.1f} s  rate {:6.1f} Hz  tick median {:6.1f} us max {:7.1f} us  period p50 {:5.2f} "
      "p99 {:5.2f} max {:6.2f} ms  misses {}  packets {} ok {} rejected {} stale {} resync  "
      "send errors {}{}{}  state {}{}\n",
      s.t, s.loop.rate, 1e6 * s.loop.compute_median, 1e6 * s.loop.compute_max,
      1e3 * s.loop.period_p50, 1e3 * s.loop.period_p99, 1e3 * s.loop.period_max, c.deadline_misses,
      c.decode.accepted(), c.decode.rejected(), c.stale_sequence, c.sequence_resyncs, l.send_errors,
      l.send_errors > 0 ? fmt::format(" ({})", std::strerror(l.last_send_error)) : "",
      l.control_refused > 0 ? fmt::format("  control refused {}", l.control_refused) : "",
      to_string(s.state), s.input_stale ? " (no input)" : "");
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
      s.link.packets_sent, s.link.send_errors, s.link.control_accepted, s.link.control_refused,
      s.link.control_ignored, to_string(s.state), s.input_stale ? "true" : "false");
  if (summary)
    j += fmt::format(", \"summary\": true, \"deadline_miss_rate\": {:.6f}",
                     s.loop.deadline_miss_rate());
  return j + "}\n";
}

// Writes the status off the real-time thread. The loop hands a snapshot over once a second with
// try_lock, so it never waits for this thread (a snapshot that meets the lock taken is skipped);
// this thread polls, formats and writes.
class StatusReporter {
 public:
  StatusReporter(bool console, std::ostream* json)
      : console_(console), json_(json), thread_([this] { run(); }) {}
  ~StatusReporter() {
    stop_.store(true);
    thread_.join();
  }
  StatusReporter(const StatusReporter&) = delete;
  StatusReporter& operator=(const StatusReporter&) = delete;

  void publish(const StatusSnapshot& s) noexcept {
    if (!mutex_.try_lock()) return;
    pending_ = s;
    fresh_ = true;
    mutex_.unlock();
  }

 private:
  void run() {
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
      if (console_) std::cerr << status_line(s);
      if (json_) *json_ << status_json(s, false) << std::flush;
    }
  }

  bool console_;
  std::ostream* json_;
  std::mutex mutex_;
  StatusSnapshot pending_;
  bool fresh_ = false;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: starts once the rest is initialised
};

// --realtime: lock the process's memory (no page faults in the loop) and run the calling thread
// under SCHED_FIFO. Set-up only; throws with what to do when the system refuses.
void enter_real_time(int priority) {
  if (priority < 1 || priority > 99)
    throw std::invalid_argument("serve: --rt-priority must be in [1, 99]");
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    throw std::runtime_error(fmt::format(
        "serve: --realtime: mlockall failed ({}); raise the locked-memory limit (ulimit -l, "
        "memlock in /etc/security/limits.conf) or run with CAP_IPC_LOCK",
        std::strerror(errno)));
  sched_param param{};
  param.sched_priority = priority;
  if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); err != 0)
    throw std::runtime_error(fmt::format(
        "serve: --realtime: SCHED_FIFO priority {} refused ({}); run as root, with CAP_SYS_NICE, "
        "or allow rtprio in /etc/security/limits.conf",
        priority, std::strerror(err)));
}

}  // namespace

Endpoint parse_endpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("serve: expected HOST:PORT, got '" + text + "'");
  Endpoint e{text.substr(0, colon), 0};
  try {
    std::size_t used = 0;
    e.port = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("port");
  } catch (const std::exception&) {
    throw std::invalid_argument("serve: bad port in '" + text + "'");
  }
  if (e.port < 1 || e.port > 65535)
    throw std::invalid_argument("serve: port out of range in '" + text + "'");
  (void)to_address(e);  // validates the host
  return e;
}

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
  const Endpoint listen = parse_endpoint(o.listen), send_to = parse_endpoint(o.send);
  std::optional<in_addr> source;
  if (!o.source.empty()) source = to_address({o.source, 1}).sin_addr;
  MotionServer server(config, o.algorithm, resolve_platform_description(o.platform), o.server);
  const UdpSocket input(&listen), output(nullptr);
  std::optional<Endpoint> control_endpoint;
  if (!o.control.empty()) control_endpoint = parse_endpoint(o.control);
  std::optional<UdpSocket> control;
  if (control_endpoint) control.emplace(&*control_endpoint);
  // A flood between two ticks must not fill the control socket and drop a stop.
  if (control) control->enlarge_receive_buffer(1 << 20);
  if (!control && !o.control_sources.empty())
    throw std::invalid_argument("serve: --control-source needs --control");
  std::vector<in_addr_t> control_allowed{to_address({"127.0.0.1", 1}).sin_addr.s_addr};
  for (const std::string& host : o.control_sources)
    control_allowed.push_back(to_address({host, 1}).sin_addr.s_addr);
  const sockaddr_in destination = to_address(send_to);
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
        "mpcue serve: {} telemetry on {}:{}, output to {}:{}{}, {} at {:g} Hz on '{}'{}{}\n",
        o.server.format, listen.host, listen.port, send_to.host, send_to.port,
        per_tick > 1 ? fmt::format(" at {:g} Hz", output_rate) : "", o.algorithm, o.rate,
        o.platform, control_endpoint ? fmt::format(", control on {}", o.control) : "",
        o.realtime ? fmt::format(", SCHED_FIFO {}", o.realtime_priority) : "");

  const double T = config.sample_time;
  LoopStatistics window(T), run(T);
  std::array<std::uint8_t, 2048> buffer{};
  std::array<std::uint8_t, native::kOutputPacketSize> packet{};
  std::optional<StatusReporter> reporter;
  reporter.emplace(!o.quiet, json);  // before --realtime: the reporter stays a normal thread
  if (o.realtime) enter_real_time(o.realtime_priority);
  const double start = monotonic_s();
  LinkCounters link;
  const auto send = [&output, &destination, &link](std::span<const std::uint8_t> bytes) {
    if (const int err = output.send(bytes, destination); err != 0) {
      ++link.send_errors;
      link.last_send_error = err;
    } else {
      ++link.packets_sent;
    }
  };
  const auto snapshot = [&server, &link, start](double now, const LoopSummary& loop) {
    StatusSnapshot s;
    s.t = now - start;
    s.loop = loop;
    s.counters = server.counters();
    s.link = link;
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
    sleep_until(next);
    wake = monotonic_s();
    if (slot != 0) {
      // Between control ticks: the last command carried forward to now.
      const double tau = wake - last_wake;
      if (tau < T) {
        native::encode_output(server.extrapolate(wake - start, tau), packet);
        send(packet);
      }
      slot = (slot + 1) % per_tick;
      next += T_out;
      continue;
    }
    const bool missed = wake - next > 0.5 * T;  // started more than half a period late
    // Telemetry: everything waiting (bounded), every valid sample into the anti-alias filter.
    sockaddr_in from{};
    for (int i = 0; i < 256; ++i) {
      const long n = input.receive(buffer, from);
      if (n < 0) break;
      if (source && from.sin_addr.s_addr != source->s_addr) continue;
      server.receive(std::span<const std::uint8_t>(
          buffer.data(), std::min<std::size_t>(static_cast<std::size_t>(n), buffer.size())));
    }
    if (control) {
      // Every waiting datagram, so that no flood holds a command back to a later tick: far
      // more than the socket buffer holds between two ticks, within a quarter period. Of the
      // commands of one tick a stop wins over all else, a park over a resume.
      ControlCommand motion = ControlCommand::kNone;
      const double budget_end = wake + 0.25 * T;
      for (int i = 0; i < kControlDatagramsPerTick; ++i) {
        if (i % 64 == 63 && monotonic_s() > budget_end) break;
        const long n = control->receive(buffer, from);
        if (n < 0) break;
        if (std::find(control_allowed.begin(), control_allowed.end(), from.sin_addr.s_addr) ==
            control_allowed.end()) {
          ++link.control_refused;
          continue;
        }
        const ControlCommand command = parse_control_command(std::span<const std::uint8_t>(
            buffer.data(), std::min<std::size_t>(static_cast<std::size_t>(n), buffer.size())));
        if (command == ControlCommand::kNone) {
          ++link.control_ignored;
          continue;
        }
        ++link.control_accepted;
        motion = prevailing_command(motion, command);
        if (command == ControlCommand::kQuit) g_signalled.store(true);
      }
      if (motion == ControlCommand::kEmergencyStop) server.emergency_stop();
      if (motion == ControlCommand::kPark) server.request_park();
      if (motion == ControlCommand::kResume) server.request_resume();
    }
    if ((g_signalled.load() || (o.duration > 0.0 && wake - start >= o.duration)) && !quitting) {
      quitting = true;
      quit_started = wake;
      server.request_park();
    }
    const double t0 = monotonic_s();
    const native::OutputPacket& out = server.tick(wake - start, missed);
    const double compute = monotonic_s() - t0;
    native::encode_output(out, packet);
    send(packet);
    // Nothing reaches the platform: an error, not a silent run.
    if (link.packets_sent == 0 && wake - start >= kSendGrace) break;

    const double period = last_wake < 0.0 ? -1.0 : wake - last_wake;
    window.record(period, compute, missed);
    run.record(period, compute, missed);
    last_wake = wake;
    if (wake - last_status >= 1.0) {
      reporter->publish(snapshot(wake, window.summary(wake - last_status)));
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
  const StatusSnapshot summary = snapshot(wake, run.summary(wake - start));
  if (json) *json << status_json(summary, true) << std::flush;
  if (link.packets_sent == 0 && link.send_errors > 0)
    throw std::runtime_error(fmt::format(
        "serve: no output packet could be sent to {}:{}: {} (all {} sends failed)", send_to.host,
        send_to.port, std::strerror(link.last_send_error), link.send_errors));
  if (!o.quiet) std::cerr << "mpcue serve: whole run: " << status_line(summary);
  return 0;
}

}  // namespace mpcue
