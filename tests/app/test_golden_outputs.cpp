// Behaviour kept across a restructuring: `mpcue run` on double-s (washout, MPC, MPC on
// dim-hexapod) and on the TORCS lap gives the trajectory.csv and metrics.json recorded before it
// (tests/data/golden/, written by tests/data/golden/record.sh), to within floating-point noise.
// These references are outputs of mpcue itself: they say "unchanged", not "right"; the other
// tests say right. Re-record them only for a change meant to alter the outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace mpcue {
namespace {

using namespace cli_test;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Table read_table(const fs::path& path) {
  std::ifstream in(path);
  Table t;
  std::string line;
  if (!std::getline(in, line)) return t;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) t.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::vector<double> row;
    for (std::string cell; std::getline(r, cell, ',');) row.push_back(std::stod(cell));
    t.rows.push_back(std::move(row));
  }
  return t;
}

// Numbers of a JSON document by path; measured times (the solver's wall-clock) left out.
void flatten(const nlohmann::json& j, const std::string& path,
             std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (path.find("solve_time") != std::string::npos) return;
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, path + "." + k, out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      flatten(j[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(path, j);
  }
}

// Floating-point noise: 1e-6 of the column's (or value's) scale, at least 1e-9.
bool close(double a, double b, double scale) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= 1e-6 * std::max(scale, 1e-3);
}

// The TORCS lap with the decay guess (golden/torcs-lap-mpc/decay.toml says why).
constexpr const char* kTorcsLapWithDecay =
    "--input " MPCUE_DATA_DIR
    "/torcs_forza_berniw_100hz.csv"
    " --algorithm mpc --preprocess side-slip"
    " --config " MPCUE_TEST_DATA_DIR "/golden/torcs-lap-mpc/decay.toml";

struct Case {
  const char* name;
  int step;  // every step-th row was recorded
  const char* args;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Golden : public ::testing::TestWithParam<Case> {};

TEST_P(Golden, RunMatchesTheRecordedOutputs) {
  const Case& c = GetParam();
  const fs::path golden = fs::path(MPCUE_TEST_DATA_DIR) / "golden" / c.name;
  const fs::path out = fresh_dir("mpcue_golden_", c.name);
  const Outcome o = run(std::string("run --no-plots ") + c.args + " --quiet --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;

  const Table want = read_table(golden / "trajectory.csv");
  const Table got = read_table(out / "trajectory.csv");
  ASSERT_FALSE(want.rows.empty()) << golden;
  ASSERT_EQ(got.header, want.header) << "trajectory.csv's columns changed";
  ASSERT_EQ((got.rows.size() - 1) / static_cast<std::size_t>(c.step) + 1, want.rows.size());
  for (std::size_t col = 0; col < want.header.size(); ++col) {
    double scale = 0.0;
    for (const auto& row : want.rows)
      if (std::isfinite(row[col])) scale = std::max(scale, std::abs(row[col]));
    int reported = 0;
    for (std::size_t r = 0; r < want.rows.size() && reported < 3; ++r) {
      const double g = got.rows[r * static_cast<std::size_t>(c.step)][col];
      if (!close(g, want.rows[r][col], scale)) {
        ADD_FAILURE() << c.name << " trajectory.csv " << want.header[col]
                      << " at t = " << want.rows[r][0] << ": " << g << " recorded "
                      << want.rows[r][col];
        ++reported;
      }
    }
  }

  std::ifstream wj(golden / "metrics.json"), gj(out / "metrics.json");
  std::vector<std::pair<std::string, nlohmann::json>> wanted, gotten;
  flatten(nlohmann::json::parse(wj), "", wanted);
  flatten(nlohmann::json::parse(gj), "", gotten);
  ASSERT_EQ(gotten.size(), wanted.size()) << "metrics.json's keys changed";
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const auto& [path, w] = wanted[i];
    const auto& [gpath, g] = gotten[i];
    ASSERT_EQ(gpath, path) << "metrics.json's keys changed";
    if (w.is_number() && g.is_number()) {
      const double a = g.get<double>(), b = w.get<double>();
      EXPECT_TRUE(close(a, b, std::abs(b)))
          << c.name << " metrics.json" << path << ": " << a << " recorded " << b;
    } else {
      EXPECT_EQ(g, w) << c.name << " metrics.json" << path;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Runs, Golden,
    ::testing::Values(
        Case{"double-s-mpc", 5, "--scenario double-s --algorithm mpc --preprocess side-slip"},
        Case{"double-s-washout", 5,
             "--scenario double-s --algorithm washout --preprocess side-slip"},
        Case{"double-s-mpc-dim-hexapod", 5,
             "--scenario double-s --algorithm mpc --preprocess side-slip --platform dim-hexapod"},
        Case{"torcs-lap-mpc", 50, kTorcsLapWithDecay}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = info.param.name;
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

}  // namespace
}  // namespace mpcue
