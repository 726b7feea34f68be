// The example client (examples/03_udp_client.cpp) against `mpcue serve`: its defaults are the
// server's (so the two talk with no option, as docs/protocol.md shows), it explains itself with
// --help, refuses a bad option in one line, and a round trip over loopback gets output back.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <string>

#include "app/cli_runner.hpp"
#include "app/serve.hpp"

namespace mpcue {
namespace {

#ifdef MPCUE_UDP_CLIENT_PATH
const std::string kClient = MPCUE_UDP_CLIENT_PATH;
#else
const std::string kClient;
#endif

#define REQUIRE_CLIENT() \
  if (kClient.empty()) GTEST_SKIP() << "the examples are not built (MPCUE_BUILD_EXAMPLES=OFF)"

TEST(UdpClient, DefaultsAreTheServersAddresses) {
  REQUIRE_CLIENT();
  // --seconds 0 sends nothing: the client only says where it would send and listen.
  const cli_test::Outcome o = cli_test::run_shell(kClient + " --seconds 0");
  const ServeOptions server;
  EXPECT_NE(o.output.find("input to " + server.listen + ","), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("output expected on " + server.send + ","), std::string::npos)
      << o.output;
  // It sends mpcue's native packets, the format serve reads by default.
  EXPECT_EQ(server.server.format, "mpcue");
}

TEST(UdpClient, HelpNamesEveryOptionAndTheServersDefaults) {
  REQUIRE_CLIENT();
  const cli_test::Outcome o = cli_test::run_shell(kClient + " --help");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  for (const char* option : {"--send", "--listen", "--rate", "--seconds", "--help"})
    EXPECT_NE(o.output.find(option), std::string::npos) << option << "\n" << o.output;
  const ServeOptions server;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(o.output, m, std::regex(R"(--send[^(]*\(default ([0-9.:]+))")))
      << o.output;
  EXPECT_EQ(m[1].str(), server.listen);
  ASSERT_TRUE(std::regex_search(o.output, m, std::regex(R"(--listen[^(]*\(default ([0-9.:]+))")))
      << o.output;
  EXPECT_EQ(m[1].str(), server.send);
}

TEST(UdpClient, BadOptionsGiveOneLineAndExitTwo) {
  REQUIRE_CLIENT();
  for (const char* args :
       {"--rate abc", "--rate 0", "--send 127.0.0.1", "--seconds", "--bogus 1"}) {
    const cli_test::Outcome o = cli_test::run_shell(kClient + " " + args);
    EXPECT_EQ(o.exit_code, 2) << args << "\n" << o.output;
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << args << "\n" << o.output;
  }
}

TEST(UdpClient, GetsTheServersOutputBackOverLoopback) {
  REQUIRE_CLIENT();
  const int base = 40000 + static_cast<int>(getpid() % 10000) * 2;
  const std::string in = "127.0.0.1:" + std::to_string(base);
  const std::string out = "127.0.0.1:" + std::to_string(base + 1);
  const cli_test::BackgroundCommand server(std::string(MPCUE_CLI_PATH) +
                                           " serve --format mpcue --quiet --duration 2 --listen " +
                                           in + " --send " + out);
  usleep(300'000);  // the server binds first
  const cli_test::Outcome client =
      cli_test::run_shell(kClient + " --send " + in + " --listen " + out + " --seconds 1");
  EXPECT_EQ(client.exit_code, 0) << client.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(client.output, m,
                                std::regex(R"(received (\d+) output packets, (\d+) rejected)")))
      << client.output;
  // 1 s at 100 Hz: the server answers from its first tick on; a loaded machine may start late.
  EXPECT_GT(std::stoi(m[1].str()), 30) << client.output;
  EXPECT_EQ(std::stoi(m[2].str()), 0) << client.output;
}

}  // namespace
}  // namespace mpcue
