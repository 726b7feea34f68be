// The status of `mpcue serve`: a published snapshot is written once as a status line and as one
// JSON line whose fields are the snapshot's, the summary's miss rate is its misses over its
// ticks, and nothing published before the reporter ends is lost.
#include "mpcue/server/status_reporter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace mpcue {
namespace {

StatusSnapshot example() {
  StatusSnapshot s;
  s.t = 12.5;
  s.loop.ticks = 100;
  s.loop.deadline_misses = 4;
  s.loop.rate = 99.5;
  s.counters.stale_sequence = 7;
  s.counters.watchdog_trips = 2;
  s.counters.decode.record(DecodeStatus::kOk);
  s.counters.decode.record(DecodeStatus::kTooShort);
  s.output.packets_sent = 1234;
  s.output.send_errors = 5;
  s.output.last_send_error = EACCES;
  s.control.accepted = 1;
  s.control.refused = 3;
  s.control.ignored = 9;
  s.state = MotionState::kCueing;
  s.input_stale = true;
  return s;
}

TEST(StatusReporter, APublishedSnapshotIsWrittenOnceAsALineAndAsJson) {
  std::ostringstream console, json;
  {
    StatusReporter reporter(&console, &json);
    reporter.publish(example());
  }  // destroyed: whatever was published is written
  const std::string line = console.str();
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
  EXPECT_NE(line.find("send errors 5 (" + std::string(std::strerror(EACCES)) + ")"),
            std::string::npos)
      << line;
  EXPECT_NE(line.find("control refused 3"), std::string::npos) << line;
  EXPECT_NE(line.find("state cueing (no input)"), std::string::npos) << line;

  const std::string text = json.str();
  ASSERT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_DOUBLE_EQ(j["t"].get<double>(), 12.5);
  EXPECT_EQ(j["ticks"].get<int>(), 100);
  EXPECT_EQ(j["packets_ok"].get<int>(), 1);
  EXPECT_EQ(j["packets_rejected"].get<int>(), 1);
  EXPECT_EQ(j["packets_stale"].get<int>(), 7);
  EXPECT_EQ(j["watchdog_trips"].get<int>(), 2);
  EXPECT_EQ(j["packets_sent"].get<int>(), 1234);
  EXPECT_EQ(j["send_errors"].get<int>(), 5);
  EXPECT_EQ(j["control_accepted"].get<int>(), 1);
  EXPECT_EQ(j["control_refused"].get<int>(), 3);
  EXPECT_EQ(j["control_ignored"].get<int>(), 9);
  EXPECT_EQ(j["state"].get<std::string>(), "cueing");
  EXPECT_TRUE(j["input_stale"].get<bool>());
  EXPECT_FALSE(j.contains("summary"));
}

TEST(StatusReporter, TheSummaryCarriesItsMissRate) {
  const nlohmann::json j = nlohmann::json::parse(status_json(example(), true));
  EXPECT_TRUE(j["summary"].get<bool>());
  EXPECT_NEAR(j["deadline_miss_rate"].get<double>(), 4.0 / 100.0, 1e-6);
}

TEST(StatusReporter, TheControllerOutputShowsOnlyWhenThereIsOneAndSaysWhenItStopped) {
  StatusSnapshot s = example();
  EXPECT_EQ(status_line(s).find("controller"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(status_json(s, false)).contains("controller_frames"));
  s.controller.enabled = true;
  s.controller.frames_sent = 250;
  s.controller.frames_dropped = 3;
  EXPECT_NE(status_line(s).find("  controller 250 frames 3 dropped  state"), std::string::npos)
      << status_line(s);
  s.controller.stopped = true;
  s.controller.stop_error = EIO;
  EXPECT_NE(status_line(s).find("controller STOPPED (" + std::string(std::strerror(EIO)) +
                                ") after 250 frames"),
            std::string::npos)
      << status_line(s);
  const nlohmann::json j = nlohmann::json::parse(status_json(s, false));
  EXPECT_EQ(j["controller_frames"].get<int>(), 250);
  EXPECT_EQ(j["controller_dropped"].get<int>(), 3);
  EXPECT_EQ(j["controller_errors"].get<int>(), 0);
  EXPECT_TRUE(j["controller_stopped"].get<bool>());
}

TEST(StatusReporter, WithoutStreamsNothingIsWritten) {
  StatusReporter reporter(nullptr, nullptr);
  reporter.publish(example());  // must not crash on the writer thread
}

}  // namespace
}  // namespace mpcue
