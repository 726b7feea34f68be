#include "mpcue/server/live_view.hpp"

#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

#include <fmt/format.h>

#include "live_view_assets.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace mpcue {

void OperatorMailbox::post(ControlCommand command) noexcept {
  int held = pending_.load(std::memory_order_relaxed);
  for (;;) {
    const ControlCommand merged = prevailing_command(static_cast<ControlCommand>(held), command);
    if (pending_.compare_exchange_weak(held, static_cast<int>(merged), std::memory_order_release,
                                       std::memory_order_relaxed))
      return;
  }
}

ControlCommand OperatorMailbox::take() noexcept {
  return static_cast<ControlCommand>(
      pending_.exchange(static_cast<int>(ControlCommand::kNone), std::memory_order_acquire));
}

LiveViewSettings parse_live_view_address(const std::string& text) {
  LiveViewSettings s;
  std::string port = text;
  if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    s.host = text.substr(0, colon);
    port = text.substr(colon + 1);
    (void)parse_ipv4_address(s.host);  // throws, naming it
  }
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (port.empty() || used != port.size() || value < 0 || value > 65535)
    throw std::invalid_argument("--http: expected PORT or HOST:PORT, got '" + text + "'");
  s.port = value;
  return s;
}

namespace {

// The live view's names of the server's state: a hexapod's supervisor states, and "washing out"
// while cueing without input (stale or paused), when the cueing algorithm returns to neutral.
const char* state_label(const LiveFrame& f) {
  if (f.state == MotionState::kCueing && (f.status & (native::kInputStale | native::kInputPaused)))
    return "washing out";
  if (f.state == MotionState::kEmergencyStop) return "emergency stop";
  return to_string(f.state);
}

template <std::size_t N>
std::string numbers(const std::array<double, N>& v) {
  return fmt::format("[{:.6g}]", fmt::join(v, ","));
}

std::string cues(const LiveCues& c) {
  return fmt::format("[{:.5g},{:.5g},{:.5g}]", c.f_x, c.f_y, c.omega_z);
}

std::string random_token() {
  std::random_device device;
  std::string t;
  for (int i = 0; i < 4; ++i) t += fmt::format("{:08x}", device());
  return t;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool loopback_peer(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address.rfind("::ffff:127.", 0) == 0;
}

// The Host a loopback browser names when it loads the page itself: a literal loopback address or
// localhost. Another name resolving to 127.0.0.1 is a DNS-rebinding page of another site, which
// must not get the token.
bool loopback_host(std::string host) {
  if (!host.empty() && host.front() == '[') {
    host = host.substr(0, host.find(']') + 1);
  } else if (const auto colon = host.rfind(':'); colon != std::string::npos) {
    host.resize(colon);
  }
  return host == "localhost" || host == "[::1]" || host.rfind("127.", 0) == 0;
}

}  // namespace

std::string live_frame_json(const LiveFrame& f) {
  return fmt::format(
      "{{\"tick\":{},\"t\":{:.4f},\"sequence\":{},\"state\":\"{}\",\"status\":{},"
      "\"input_stale\":{},\"chain_ran\":{},\"pose\":{},\"legs\":{},\"vehicle\":{},"
      "\"reference\":{},\"platform\":{},\"packets\":{{\"ok\":{},\"too_short\":{},"
      "\"too_long\":{},\"bad_magic\":{},\"bad_version\":{},\"non_finite\":{},\"absurd\":{},"
      "\"stale\":{}}},\"watchdog_trips\":{},\"deadline_misses\":{},\"packets_sent\":{},"
      "\"send_errors\":{},\"period_ms\":{:.4f},\"tick_us\":{:.2f},\"window\":{{\"rate_hz\":{:.2f},"
      "\"tick_us_median\":{:.2f},\"tick_us_p99\":{:.2f},\"tick_us_max\":{:.2f},"
      "\"period_ms_p99\":{:.4f},\"period_ms_max\":{:.4f},\"deadline_misses\":{}}}}}",
      f.tick, f.t, f.sequence, state_label(f), f.status, f.input_stale, f.chain_ran,
      numbers(f.pose), numbers(f.legs), cues(f.vehicle), cues(f.reference), cues(f.platform),
      f.packets[0], f.packets[1], f.packets[2], f.packets[3], f.packets[4], f.packets[5],
      f.packets[6], f.stale_sequence, f.watchdog_trips, f.deadline_misses, f.packets_sent,
      f.send_errors, 1e3 * f.period, 1e6 * f.compute, f.window.rate, 1e6 * f.window.compute_median,
      1e6 * f.window.compute_p99, 1e6 * f.window.compute_max, 1e3 * f.window.period_p99,
      1e3 * f.window.period_max, f.window.deadline_misses);
}
static_assert(kDecodeStatusCount == 7, "live_frame_json names every DecodeStatus");

std::string live_platform_json(const PlatformDescription& p) {
  std::string axes;
  for (int i = 0; i < kAxes; ++i) {
    const AxisLimits& a = p.limits.axes[i];
    axes += fmt::format("{}{{\"name\":\"{}\",\"min\":{:.6g},\"max\":{:.6g}}}", i ? "," : "",
                        kAxisNames[i], a.min_position, a.max_position);
  }
  std::string j = fmt::format("{{\"name\":\"{}\",\"axes\":[{}]", p.limits.name, axes);
  if (p.hexapod) {
    const HexapodGeometry& h = *p.hexapod;
    const auto points = [](const std::array<Eigen::Vector3d, kLegs>& v) {
      std::string s;
      for (int i = 0; i < kLegs; ++i)
        s += fmt::format("{}[{:.6g},{:.6g},{:.6g}]", i ? "," : "", v[i].x(), v[i].y(), v[i].z());
      return "[" + s + "]";
    };
    std::string strokes;
    for (int i = 0; i < kLegs; ++i)
      strokes += fmt::format("{}[{:.6g},{:.6g}]", i ? "," : "", h.actuators[i].min_length,
                             h.actuators[i].max_length);
    const Eigen::Vector3d& m = h.motion_reference_point;
    j += fmt::format(
        ",\"hexapod\":{{\"base_joints\":{},\"platform_joints\":{},"
        "\"motion_reference_point\":[{:.6g},{:.6g},{:.6g}],\"neutral_height\":{:.6g},"
        "\"strokes\":[{}]}}",
        points(h.base_joints), points(h.platform_joints), m.x(), m.y(), m.z(), h.neutral_height,
        strokes);
  }
  return j + "}";
}

struct LiveViewServer::Impl {
  Impl(const LiveViewSettings& s, const PlatformDescription& platform,
       const LiveFrameChannel& frames, OperatorMailbox& mailbox)
      : settings(s),
        token(s.token.empty() ? random_token() : s.token),
        platform_json(live_platform_json(platform)),
        three(read_file(s.three_dir + "/build/three.min.js")),
        orbit_controls(read_file(s.three_dir + "/examples/js/controls/OrbitControls.js")),
        frames(frames),
        mailbox(mailbox) {
    // One thread per open event stream plus a few for the page and the buttons, so that a click
    // is served while max_streams browsers watch.
    const std::size_t threads = static_cast<std::size_t>(std::max(1, s.max_streams)) + 6;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    http.set_keep_alive_timeout(2);
    http.set_read_timeout(5);
    http.set_write_timeout(2);
    http.set_payload_max_length(4096);  // the buttons send no body: nothing large is read
    routes();
    bound_port = s.port == 0 ? http.bind_to_any_port(s.host) : s.port;
    if (bound_port <= 0 || (s.port != 0 && !http.bind_to_port(s.host, s.port)))
      throw std::runtime_error(fmt::format("--http: cannot listen on {}:{}", s.host, s.port));
    thread = std::thread([this] { http.listen_after_bind(); });
    // stop() before listen_after_bind() has started would not stop it: wait until it runs.
    for (int i = 0; i < 5000 && !http.is_running(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> lock(stop_mutex);
      stopping = true;
    }
    stop_cv.notify_all();
    http.stop();
    if (thread.joinable()) thread.join();
  }

  bool authorised(const httplib::Request& req) const {
    const std::string given = req.has_header("X-Mpcue-Token")
                                  ? req.get_header_value("X-Mpcue-Token")
                                  : req.get_param_value("token");
    // Compared in a time that does not depend on where the first difference is.
    if (given.size() != token.size()) return false;
    unsigned char difference = 0;
    for (std::size_t i = 0; i < token.size(); ++i)
      difference |= static_cast<unsigned char>(given[i] ^ token[i]);
    return difference == 0;
  }

  void routes() {
    http.Get("/", [this](const httplib::Request& req, httplib::Response& res) {
      std::string page(live_view_assets::kIndexHtml);
      const bool give =
          loopback_peer(req.remote_addr) && loopback_host(req.get_header_value("Host"));
      const std::string placeholder = "__MPCUE_TOKEN__";
      page.replace(page.find(placeholder), placeholder.size(), give ? token : "");
      res.set_header("Cache-Control", "no-store");
      res.set_content(page, "text/html; charset=utf-8");
    });
    const auto asset = [this](const char* path, std::string_view body, const char* type) {
      http.Get(path, [body, type](const httplib::Request&, httplib::Response& res) {
        if (body.empty()) {
          res.status = 404;
          res.set_content("not installed (apt-get install libjs-three)\n", "text/plain");
          return;
        }
        res.set_content(body.data(), body.size(), type);
      });
    };
    asset("/live_view.js", live_view_assets::kLiveViewJs, "application/javascript");
    asset("/live_view.css", live_view_assets::kLiveViewCss, "text/css");
    asset("/three/three.min.js", three, "application/javascript");
    asset("/three/OrbitControls.js", orbit_controls, "application/javascript");
    http.Get("/api/platform", [this](const httplib::Request&, httplib::Response& res) {
      res.set_content(platform_json, "application/json");
    });
    http.Get("/api/frame", [this](const httplib::Request&, httplib::Response& res) {
      LiveFrame f;
      if (!this->frames.read(f)) {
        res.status = 503;
        res.set_content("no tick yet\n", "text/plain");
        return;
      }
      res.set_content(live_frame_json(f), "application/json");
    });
    http.Get("/events",
             [this](const httplib::Request& req, httplib::Response& res) { events(req, res); });
    const auto command = [this](const char* path, ControlCommand c, bool needs_token) {
      http.Post(path, [this, c, needs_token](const httplib::Request& req, httplib::Response& res) {
        if (needs_token && !authorised(req)) {
          res.status = 403;
          res.set_content("live view: park and resume need the token mpcue serve printed\n",
                          "text/plain");
          return;
        }
        mailbox.post(c);
        res.set_content("{\"accepted\":true}\n", "application/json");
      });
    };
    command("/api/park", ControlCommand::kPark, true);
    command("/api/resume", ControlCommand::kResume, true);
    command("/api/stop", ControlCommand::kEmergencyStop, false);  // always obeyed
  }

  // Server-Sent Events: the newest frame at `rate` Hz (1..60, default 30) until the client goes
  // or the server stops.
  void events(const httplib::Request& req, httplib::Response& res) {
    int rate = 30;
    if (req.has_param("rate")) {
      try {
        rate = std::stoi(req.get_param_value("rate"));
      } catch (const std::exception&) {
      }
    }
    rate = std::clamp(rate, 1, 60);
    if (streams.fetch_add(1) >= settings.max_streams) {
      streams.fetch_sub(1);
      res.status = 503;
      res.set_content("too many live-view streams\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    const auto period = std::chrono::microseconds(1000000 / rate);
    auto next = std::chrono::steady_clock::now();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, period, next](std::size_t, httplib::DataSink& sink) mutable {
          {
            std::unique_lock<std::mutex> lock(stop_mutex);
            if (stop_cv.wait_until(lock, next, [this] { return stopping; })) return false;
          }
          const auto now = std::chrono::steady_clock::now();
          next = std::max(next + period, now);  // a stalled client is not sent a burst
          LiveFrame f;
          const std::string event = frames.read(f) ? "data: " + live_frame_json(f) + "\n\n"
                                                   : std::string(": no tick yet\n\n");
          return sink.write(event.data(), event.size());
        },
        [this](bool) { streams.fetch_sub(1); });
  }

  LiveViewSettings settings;
  std::string token;
  std::string platform_json, three, orbit_controls;
  const LiveFrameChannel& frames;
  OperatorMailbox& mailbox;
  httplib::Server http;
  int bound_port = 0;
  std::atomic<int> streams{0};
  std::mutex stop_mutex;  // the HTTP threads' only: the loop never takes it
  std::condition_variable stop_cv;
  bool stopping = false;
  std::thread thread;  // last: starts once the rest is initialised
};

LiveViewServer::LiveViewServer(const LiveViewSettings& settings,
                               const PlatformDescription& platform, const LiveFrameChannel& frames,
                               OperatorMailbox& mailbox)
    : impl_(std::make_unique<Impl>(settings, platform, frames, mailbox)) {}

LiveViewServer::~LiveViewServer() = default;

int LiveViewServer::port() const noexcept { return impl_->bound_port; }
const std::string& LiveViewServer::token() const noexcept { return impl_->token; }
std::string LiveViewServer::url() const {
  return fmt::format("http://{}:{}/", impl_->settings.host, impl_->bound_port);
}

}  // namespace mpcue
