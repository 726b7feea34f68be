// The controller output file (serve --controller-output): the shipped example, the keys, and one
// clear line for each mistake.
#include "mpcue/config/controller_output_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "mpcue/config/configuration.hpp"

namespace mpcue {
namespace {

using S = ControllerOutputSettings;

TEST(ControllerOutputFile, TheShippedExampleReads) {
  const S s = load_controller_output(MPCUE_SOURCE_DIR "/config/controller-output.toml");
  EXPECT_EQ(s.transport, S::Transport::kSerial);
  EXPECT_EQ(s.device, "/dev/ttyUSB0");
  EXPECT_EQ(s.baud, 115200);
  EXPECT_EQ(s.frame.substr(0, 14), "A{leg1:0:4095}");
  EXPECT_EQ(s.frame.substr(s.frame.size() - 2), "\\n") << "a literal string keeps the escape";
  EXPECT_EQ(s.every, S::Every::kTick);
  EXPECT_EQ(s.on_error, S::OnError::kPark);
}

TEST(ControllerOutputFile, APresetOverUdpWithItsOptions) {
  const S s = parse_controller_output(
      "preset = 'vr-head-pose'\ntransport = 'udp'\naddress = '127.0.0.1:4123'\n"
      "every = 'output-packet'\non_error = 'stop-output'\nstop = ''\n",
      "t.toml");
  EXPECT_EQ(s.preset, "vr-head-pose");
  EXPECT_TRUE(s.frame.empty());
  EXPECT_EQ(s.transport, S::Transport::kUdp);
  EXPECT_EQ(s.address, "127.0.0.1:4123");
  EXPECT_EQ(s.every, S::Every::kOutputPacket);
  EXPECT_EQ(s.on_error, S::OnError::kStopOutput);
  EXPECT_TRUE(s.has_stop);
  EXPECT_FALSE(s.has_start);
}

TEST(ControllerOutputFile, MistakesAreRefusedWithOneLineNamingTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"preset = 'smc3'\ndevice = '/dev/x'\nspeed = 9600\n", "unknown key 'speed'"},
      {"device = '/dev/x'\n", "give 'preset' or 'frame'"},
      {"preset = 'smc3'\n", "needs 'device'"},
      {"preset = 'smc3'\ntransport = 'udp'\n", "needs 'address'"},
      {"preset = 'smc3'\ntransport = 'can'\n", "'transport' must be serial | udp"},
      {"preset = 'smc3'\ndevice = '/dev/x'\nbaud = 'fast'\n", "'baud' must be an integer"},
      {"preset = 'smc3'\ndevice = '/dev/x'\nbaud = 0\n", "'baud' must be an integer"},
      {"preset = 'smc3'\ndevice = '/dev/x'\nevery = 'second'\n", "'every' must be tick"},
      {"preset = 'smc3'\ndevice = '/dev/x'\non_error = 'ignore'\n", "'on_error' must be park"},
      {"preset = 3\ndevice = '/dev/x'\n", "'preset' must be a string"},
      {"preset = 'smc3'\ntransport = 'udp'\naddress = 'h:1'\nbaud = 9600\n",
       "for transport 'serial'"},
      {"preset = 'smc3'\ndevice = '/dev/x'\naddress = 'h:1'\n", "for transport 'udp'"},
      {"preset = 'smc3\n", "t.toml:1:"},
  };
  for (const auto& [text, says] : cases) {
    try {
      (void)parse_controller_output(text, "t.toml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(says), std::string::npos) << what;
      EXPECT_EQ(what.rfind("t.toml", 0), 0u) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace mpcue
