// The live view of `mpcue serve --http` (docs/live-view.md): the frame a tick publishes (no
// allocation, whole frames under concurrency, perceived cues with the physical sign), the operator
// mailbox (a stop prevails), and the HTTP endpoints through a cpp-httplib client on loopback: the
// page and its token, the platform's geometry, the event stream, and the token rules of the
// buttons (park and resume refused without it, a stop always obeyed).
#include "mpcue/server/live_view.hpp"

#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/server/live_frame.hpp"
#include "support/allocation_counter.hpp"
#include "support/native_packets.hpp"

namespace mpcue {
namespace {

using test_support::input_packet;
using test_support::turning_left;

// A frame whose every field follows from k, so that a mix of two frames is seen.
LiveFrame frame_of(std::uint64_t k) {
  LiveFrame f;
  const double x = static_cast<double>(k);
  f.tick = k;
  f.t = 0.01 * x;
  f.sequence = static_cast<std::uint32_t>(k);
  for (int i = 0; i < kAxes; ++i) f.pose[i] = x + i;
  for (int i = 0; i < kLegs; ++i) f.legs[i] = 2.0 * x + i;
  f.vehicle = {x, -x, 3.0 * x};
  for (auto& p : f.packets) p = k;
  f.deadline_misses = k;
  f.compute = x;
  f.window.ticks = k;
  return f;
}

bool consistent(const LiveFrame& f) {
  const std::uint64_t k = f.tick;
  const LiveFrame e = frame_of(k);
  bool ok = f.t == e.t && f.sequence == e.sequence && f.pose == e.pose && f.legs == e.legs &&
            f.vehicle.f_x == e.vehicle.f_x && f.vehicle.omega_z == e.vehicle.omega_z &&
            f.packets == e.packets && f.deadline_misses == k && f.compute == e.compute &&
            f.window.ticks == k;
  return ok;
}

TEST(LiveFrameChannel, ReadersSeeWholeFramesWhileTheWriterPublishes) {
  LiveFrameChannel channel;
  LiveFrame f;
  EXPECT_FALSE(channel.read(f));  // nothing published yet
  constexpr std::uint64_t kFrames = 200000;
  std::atomic<bool> done{false};
  std::atomic<long> torn{0}, reads{0}, backwards{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 2; ++r)
    readers.emplace_back([&] {
      std::uint64_t last = 0;
      LiveFrame g;
      while (!done.load()) {
        if (!channel.read(g)) continue;
        ++reads;
        if (!consistent(g)) ++torn;
        if (g.tick < last) ++backwards;
        last = g.tick;
      }
    });
  for (std::uint64_t k = 1; k <= kFrames; ++k) channel.publish(frame_of(k));
  done.store(true);
  for (auto& t : readers) t.join();
  EXPECT_GT(reads.load(), 0);
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  ASSERT_TRUE(channel.read(f));
  EXPECT_EQ(f.tick, kFrames);
  EXPECT_TRUE(consistent(f));
  EXPECT_EQ(channel.published(), kFrames);
}

TEST(LiveFeed, PublishAllocatesNothingAndCarriesTheTick) {
  for (const char* platform : {"dim-hexapod", "generic-mid"}) {
    SCOPED_TRACE(platform);
    const RunConfiguration config = default_configuration();
    MotionServer server(config, "mpc", resolve_platform_description(platform), ServerSettings{});
    LiveFeed feed(config);
    const OutputCounters sent{};
    for (int k = 0; k < 20; ++k) {
      server.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
      feed.publish(server, server.tick(0.01 * k), sent, {0.01, 1e-5, {}});
    }
    const long before = test_support::allocations();
    native::OutputPacket last;
    double most_left_reference = 0.0, most_left_platform = 0.0;
    LiveFrame f;
    for (int k = 20; k < 600; ++k) {
      server.receive(input_packet(static_cast<std::uint32_t>(k + 1), turning_left(0.01 * k)));
      last = server.tick(0.01 * k);
      feed.publish(server, last, sent, {0.01, 2e-5, {}});
      if (feed.channel().read(f)) {
        most_left_reference = std::max(most_left_reference, f.reference.f_y);
        most_left_platform = std::max(most_left_platform, f.platform.f_y);
      }
    }
    EXPECT_EQ(test_support::allocations(), before);
    ASSERT_TRUE(feed.channel().read(f));
    EXPECT_EQ(f.tick, 600u);
    EXPECT_EQ(f.sequence, last.sequence);
    EXPECT_EQ(f.state, last.state);
    EXPECT_EQ(f.legs, last.leg_lengths);
    EXPECT_EQ(f.pose[1], last.pose.axes[1].position);
    EXPECT_EQ(f.packets[0], 600u);
    EXPECT_DOUBLE_EQ(f.compute, 2e-5);
    // A steady left turn, 6 s: the vehicle is felt pushing left (f_y > 0) and turning left
    // (omega_z > 0), ISO 8855; the reference and the platform push to the left at the onset
    // (later the washout may take the sustained part back).
    EXPECT_TRUE(f.chain_ran);
    EXPECT_GT(f.vehicle.f_y, 0.5);
    EXPECT_GT(f.vehicle.omega_z, 0.0);
    EXPECT_GT(most_left_reference, 0.1);
    EXPECT_GT(most_left_platform, 0.05);
    EXPECT_NEAR(f.vehicle.f_x, 0.0, 1e-6);
  }
}

TEST(OperatorMailbox, AStopPrevailsAndATakeEmptiesIt) {
  OperatorMailbox m;
  EXPECT_EQ(m.take(), ControlCommand::kNone);
  m.post(ControlCommand::kResume);
  m.post(ControlCommand::kPark);
  EXPECT_EQ(m.take(), ControlCommand::kPark);
  EXPECT_EQ(m.take(), ControlCommand::kNone);
  m.post(ControlCommand::kEmergencyStop);
  m.post(ControlCommand::kResume);
  EXPECT_EQ(m.take(), ControlCommand::kEmergencyStop);
}

TEST(LiveView, AddressesParseOrAreRefused) {
  const LiveViewSettings a = parse_live_view_address("8080");
  EXPECT_EQ(a.host, "127.0.0.1");  // loopback by default
  EXPECT_EQ(a.port, 8080);
  const LiveViewSettings b = parse_live_view_address("0.0.0.0:0");
  EXPECT_EQ(b.host, "0.0.0.0");
  EXPECT_EQ(b.port, 0);
  for (const char* bad : {"", "x", "127.0.0.1:", "127.0.0.1:70000", "nohost:80", "80a"})
    EXPECT_THROW((void)parse_live_view_address(bad), std::invalid_argument) << bad;
}

class LiveViewHttp : public ::testing::Test {
 protected:
  void SetUp() override {
    LiveViewSettings s;
    s.port = 0;
    s.token = "sesame";
    s.max_streams = 3;
    view.emplace(s, platform, channel, mailbox);
  }
  httplib::Client client() {
    httplib::Client c("127.0.0.1", view->port());
    c.set_read_timeout(5);
    return c;
  }

  PlatformDescription platform = resolve_platform_description("dim-hexapod");
  LiveFrameChannel channel;
  OperatorMailbox mailbox;
  std::optional<LiveViewServer> view;
};

TEST_F(LiveViewHttp, ServesThePageWithTheTokenToALoopbackBrowserAndTheGeometry) {
  EXPECT_EQ(view->token(), "sesame");
  httplib::Client c = client();
  const auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("data-token=\"sesame\""), std::string::npos);
  EXPECT_NE(page->body.find("/live_view.js"), std::string::npos);
  // A page that names another host (a DNS-rebinding site resolving to 127.0.0.1) gets none.
  const auto foreign = c.Get("/", {{"Host", "evil.example"}});
  ASSERT_TRUE(foreign);
  EXPECT_EQ(foreign->body.find("sesame"), std::string::npos);
  EXPECT_NE(foreign->body.find("data-token=\"\""), std::string::npos);
  const auto script = c.Get("/live_view.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_NE(script->body.find("EventSource"), std::string::npos);

  const auto geometry = c.Get("/api/platform");
  ASSERT_TRUE(geometry);
  const nlohmann::json j = nlohmann::json::parse(geometry->body);
  ASSERT_TRUE(j.contains("hexapod"));
  const HexapodGeometry& h = *platform.hexapod;
  for (int i = 0; i < kLegs; ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(j["hexapod"]["base_joints"][i][a].get<double>(), h.base_joints[i][a], 1e-5);
      EXPECT_NEAR(j["hexapod"]["platform_joints"][i][a].get<double>(), h.platform_joints[i][a],
                  1e-5);
    }
    EXPECT_NEAR(j["hexapod"]["strokes"][i][1].get<double>(), h.actuators[i].max_length, 1e-5);
  }
  EXPECT_NEAR(j["axes"][0]["max"].get<double>(), platform.limits.axes[0].max_position, 1e-6);
}

TEST_F(LiveViewHttp, TheEventStreamCarriesTheNewestFrames) {
  httplib::Client c = client();
  const auto none = c.Get("/api/frame");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 503);  // no tick yet
  std::atomic<bool> done{false};
  std::thread loop([&] {
    for (std::uint64_t k = 1; !done.load() && k < 100000; ++k) {
      LiveFrame f = frame_of(k);
      f.state = MotionState::kCueing;
      channel.publish(f);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  std::string received;
  std::vector<nlohmann::json> events;
  const auto r = c.Get("/events?rate=60", [&](const char* data, std::size_t n) {
    received.append(data, n);
    for (std::size_t end; (end = received.find("\n\n")) != std::string::npos;) {
      const std::string event = received.substr(0, end);
      received.erase(0, end + 2);
      if (event.rfind("data: ", 0) == 0) events.push_back(nlohmann::json::parse(event.substr(6)));
    }
    return events.size() < 5;  // then the client closes the stream
  });
  done.store(true);
  loop.join();
  ASSERT_GE(events.size(), 5u);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const nlohmann::json& e = events[i];
    const std::uint64_t k = e["tick"].get<std::uint64_t>();
    EXPECT_EQ(e["state"], "cueing");
    EXPECT_NEAR(e["pose"][2].get<double>(), static_cast<double>(k) + 2.0, 1e-6 * k);
    EXPECT_NEAR(e["legs"][5].get<double>(), 2.0 * static_cast<double>(k) + 5.0, 1e-5 * k);
    EXPECT_EQ(e["packets"]["absurd"].get<std::uint64_t>(), k);
    if (i > 0) {
      EXPECT_GT(k, events[i - 1]["tick"].get<std::uint64_t>());  // newer each time
    }
  }
  const auto one = c.Get("/api/frame");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 200);
  EXPECT_EQ(nlohmann::json::parse(one->body)["state"], "cueing");
}

TEST_F(LiveViewHttp, ParkAndResumeNeedTheTokenAndAStopAlwaysWorks) {
  httplib::Client c = client();
  for (const char* path : {"/api/park", "/api/resume"}) {
    const auto refused = c.Post(path, "", "text/plain");
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 403) << path;
    for (const char* guess : {"open", "sesamf", "SESAME"}) {
      const auto wrong = c.Post(path, {{"X-Mpcue-Token", guess}}, "", "text/plain");
      ASSERT_TRUE(wrong);
      EXPECT_EQ(wrong->status, 403) << path << " " << guess;
    }
  }
  EXPECT_EQ(mailbox.take(), ControlCommand::kNone);  // nothing reached the loop

  const auto park = c.Post("/api/park", {{"X-Mpcue-Token", "sesame"}}, "", "text/plain");
  ASSERT_TRUE(park);
  EXPECT_EQ(park->status, 200);
  EXPECT_EQ(mailbox.take(), ControlCommand::kPark);
  const auto resume = c.Post("/api/resume?token=sesame", "", "text/plain");
  ASSERT_TRUE(resume);
  EXPECT_EQ(resume->status, 200);
  EXPECT_EQ(mailbox.take(), ControlCommand::kResume);

  const auto stop = c.Post("/api/stop", "", "text/plain");  // no token
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 200);
  EXPECT_EQ(mailbox.take(), ControlCommand::kEmergencyStop);
}

TEST_F(LiveViewHttp, AStopIsServedWhileEveryEventStreamIsTaken) {
  channel.publish(frame_of(1));
  std::atomic<bool> done{false};
  std::vector<std::thread> watchers;
  std::atomic<int> watching{0};
  for (int i = 0; i < 4; ++i)  // one more than max_streams
    watchers.emplace_back([&] {
      httplib::Client w("127.0.0.1", view->port());
      bool counted = false;
      (void)w.Get("/events", [&](const char* data, std::size_t n) {
        if (!counted && std::string_view(data, n).starts_with("data: ")) ++watching, counted = true;
        return !done.load();
      });
    });
  for (int i = 0; i < 500 && watching.load() < 3; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(watching.load(), 3);
  httplib::Client c = client();
  const auto extra = c.Get("/events");
  ASSERT_TRUE(extra);
  EXPECT_EQ(extra->status, 503);  // beyond max_streams
  const auto stop = c.Post("/api/stop", "", "text/plain");
  ASSERT_TRUE(stop);
  EXPECT_EQ(stop->status, 200);
  EXPECT_EQ(mailbox.take(), ControlCommand::kEmergencyStop);
  done.store(true);
  for (auto& t : watchers) t.join();
}

}  // namespace
}  // namespace mpcue
