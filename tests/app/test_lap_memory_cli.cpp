// `mpcue run --lap-memory` (docs/mpc.md, "A lap memory kept between drives"): the MPC's lap
// memory written after one drive and read before the next, whose first lap then previews, and
// by `serve` at its start and stop; what happened is said in metrics.json and on the terminal;
// bad use gets one line naming the file or the option.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include <unistd.h>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using mpcue::cli_test::fresh_dir;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run;

const fs::path kLap = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";

std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// The shared TORCS lap twice: the second drive starts from the first's lap and closes much more
// of the tracking gap on f_x and f_y (measured: 0.35 -> 0.72 and 0.40 -> 0.90), the whole-drive
// figure being mostly its first lap.
TEST(LapMemoryCli, TheNextDriveStartsFromTheLapTheLastOneWrote) {
  const fs::path dir = fresh_dir("mpcue_lap_memory_", "twice");
  fs::create_directories(dir);
  const fs::path memory = dir / "lap.txt";
  const std::string command = "run --algorithm mpc --input " + kLap.string() +
                              " --bound --no-plots --lap-memory " + memory.string() + " --out ";
  const auto first = run(command + (dir / "first").string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("lap memory " + memory.string() +
                              ": no file yet, this drive's lap written"),
            std::string::npos)
      << first.output;
  EXPECT_EQ(first_line(memory), "mpcue lap memory 1");
  EXPECT_FALSE(fs::exists(dir / "lap.txt.part"));
  const auto second = run(command + (dir / "second").string());
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("read before the drive, this drive's lap written"),
            std::string::npos)
      << second.output;
  const nlohmann::json a = read_json(dir / "first/metrics.json");
  const nlohmann::json b = read_json(dir / "second/metrics.json");
  EXPECT_EQ(a["lap_memory"]["loaded"], false);
  EXPECT_EQ(a["lap_memory"]["saved"], true);
  EXPECT_EQ(b["lap_memory"]["loaded"], true);
  EXPECT_EQ(b["lap_memory"]["saved"], true);
  EXPECT_EQ(b["lap_memory"]["file"], memory.string());
  for (const char* c : {"f_x", "f_y"})
    EXPECT_GT(b["bound"]["tracking"][c]["gap_closed"].get<double>(),
              a["bound"]["tracking"][c]["gap_closed"].get<double>() + 0.2)
        << c;
  EXPECT_EQ(b["limit_violations"], 0);
  // `serve` reads it at the start and writes it when it stops.
  const int port = 36000 + static_cast<int>(getpid() % 2000);
  const auto served = run("serve --listen 127.0.0.1:" + std::to_string(port) +
                          " --send 127.0.0.1:" + std::to_string(port + 1) +
                          " --duration 1 --lap-memory " + memory.string());
  ASSERT_EQ(served.exit_code, 0) << served.output;
  EXPECT_NE(
      served.output.find("mpcue serve: lap memory read from " + memory.string() + " (a lap of "),
      std::string::npos)
      << served.output;
  EXPECT_NE(served.output.find("mpcue serve: lap memory written to " + memory.string()),
            std::string::npos)
      << served.output;
  EXPECT_EQ(first_line(memory), "mpcue lap memory 1");
  // Without the option, no key.
  const auto plain = run("run --algorithm mpc --scenario braking --no-plots --quiet --out " +
                         (dir / "plain").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_FALSE(read_json(dir / "plain/metrics.json").contains("lap_memory"));
}

TEST(LapMemoryCli, BadUseGetsOneLineNamingTheFileOrTheOption) {
  const fs::path dir = fresh_dir("mpcue_lap_memory_", "bad");
  fs::create_directories(dir);
  const std::string memory = (dir / "lap.txt").string();
  const std::string out = " --no-plots --quiet --out " + (dir / "out").string();
  struct Case {
    std::string arguments, says;
  };
  { std::ofstream(dir / "not-a-lap.txt") << "x,y\n1,2\n"; }
  const Case cases[] = {
      {"run --algorithm washout --scenario braking --lap-memory " + memory,
       "it needs the MPC with [mpc] prediction = \"track\""},
      {"run --scenario braking --lap-memory " + memory, "--lap-memory takes one run"},
      {"run --algorithm mpc --scenario braking --lap-memory " + (dir / "not-a-lap.txt").string(),
       (dir / "not-a-lap.txt").string() + ":1: not a lap memory"},
      {"run --algorithm mpc --scenario braking --lap-memory " +
           (dir / "no-such-dir/lap.txt").string(),
       (dir / "no-such-dir/lap.txt").string() + ": cannot write the lap memory there"},
  };
  for (const Case& c : cases) {
    const auto r = run(c.arguments + out);
    EXPECT_EQ(r.exit_code, 1) << c.arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(memory));  // nothing written by a refused run
}

}  // namespace
