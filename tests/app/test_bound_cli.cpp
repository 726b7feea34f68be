// `mpcue bound` and `mpcue run --bound` through the real CLI (docs/bound.md, docs/outputs.md):
// the gap closed is printed and written to metrics.json, the bound is below doing nothing and
// the run measured the same way is not below the bound, and bad input gets one line naming the
// option or file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using mpcue::cli_test::fresh_dir;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run;

constexpr const char* kChannels[] = {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"};

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(BoundCli, RunWithBoundWritesAndPrintsTheGapClosedOnDoubleS) {
  const fs::path out = fresh_dir("mpcue_bound_cli_", "run");
  const auto o = run(
      "run --no-plots --scenario double-s --algorithm mpc --preprocess side-slip --bound --out " +
      out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("gap closed"), std::string::npos) << o.output;
  const nlohmann::json j = read_json(out / "metrics.json");
  ASSERT_TRUE(j.contains("bound")) << j.dump(2);
  const nlohmann::json& b = j["bound"];
  EXPECT_EQ(b["jointly_reachable"], false);
  EXPECT_TRUE(b["not_jointly_reachable"].is_string());
  for (const char* target : {"tracking", "fidelity"})
    for (const char* c : kChannels) {
      const nlohmann::json& ch = b[target][c];
      for (const char* key : {"bound_rmse", "nothing_rmse", "run_rmse", "gap_closed", "joint_rmse"})
        ASSERT_TRUE(ch.contains(key)) << target << " " << c << " " << key;
      const double bound = ch["bound_rmse"], nothing = ch["nothing_rmse"], mpc = ch["run_rmse"];
      EXPECT_LE(bound, nothing * (1.0 + 1e-9)) << target << " " << c;
      EXPECT_GE(mpc, bound * (1.0 - 1e-6) - 1e-9) << target << " " << c;
      if (!ch["gap_closed"].is_null()) {
        const double gap = ch["gap_closed"];
        EXPECT_NEAR(gap, (nothing - mpc) / (nothing - bound), 1e-9) << target << " " << c;
      }
    }
  // Double-s turns and brakes: the MPC closes part of the tracking gap on f_x, f_y, omega_z.
  for (const char* c : {"f_x", "f_y", "omega_z"}) {
    const double gap = b["tracking"][c]["gap_closed"];
    EXPECT_GT(gap, 0.0) << c;
    EXPECT_LE(gap, 1.0 + 1e-6) << c;
  }
}

TEST(BoundCli, BoundCommandPrintsATableAndWritesBoundJson) {
  const fs::path out = fresh_dir("mpcue_bound_cli_", "bound");
  const auto o = run("bound --scenario double-s --tilt-trade-off --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("tracking"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("fidelity"), std::string::npos) << o.output;
  const nlohmann::json j = read_json(out / "bound.json");
  for (const char* target : {"tracking", "fidelity"})
    for (const char* c : {"f_x", "f_y", "omega_z"}) {
      const double bound = j[target][c]["bound_rmse"], nothing = j[target][c]["nothing_rmse"];
      EXPECT_LT(bound, nothing) << target << " " << c;
      EXPECT_FALSE(j[target][c].contains("gap_closed"));  // no run measured
    }
  // The tilt trade-off: from each force's own bound (weight 0) towards its tilt rate's. The
  // double-s is flat: the vehicle does not roll or pitch, so the rates have no gap (null) and
  // their fidelity RMSE is the false tilt rate the force's tilt makes, which the weight cuts.
  for (const char* pair : {"f_x_omega_y", "f_y_omega_x"}) {
    ASSERT_TRUE(j["tilt_trade_off"].contains(pair)) << j.dump(2);
    const nlohmann::json& front = j["tilt_trade_off"][pair];
    ASSERT_GE(front.size(), 2U) << pair;
    EXPECT_EQ(front.front()["weight"].get<double>(), 0.0) << pair;
    EXPECT_NEAR(front.front()["tracking_gap_closed"].get<double>(), 1.0, 1e-3) << pair;
    EXPECT_TRUE(front.front()["fidelity_gap_closed"].is_null()) << pair;
    EXPECT_LT(front.back()["fidelity_rmse"].get<double>(),
              0.5 * front.front()["fidelity_rmse"].get<double>())
        << pair;
    EXPECT_LT(front.back()["tracking_gap_closed"].get<double>(),
              front.front()["tracking_gap_closed"].get<double>())
        << pair;
  }
  EXPECT_NE(o.output.find("tilt trade-off, f_y tracking against omega_x fidelity"),
            std::string::npos)
      << o.output;
  // Without the flag, no trade-off (it more than doubles the time).
  const fs::path plain = fresh_dir("mpcue_bound_cli_", "plain");
  const auto p = run("bound --scenario double-s --quiet --out " + plain.string());
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_FALSE(read_json(plain / "bound.json").contains("tilt_trade_off"));
}

TEST(BoundCli, BadInputGetsOneLineNamingTheOptionOrFile) {
  const auto missing = run("bound --input /nonexistent/drive.csv");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_EQ(lines(missing.output), 1) << missing.output;
  EXPECT_NE(missing.output.find("--input"), std::string::npos) << missing.output;

  const auto mode = run("bound --preprocess sideways");
  EXPECT_EQ(mode.exit_code, 2) << mode.output;
  EXPECT_EQ(lines(mode.output), 1) << mode.output;
  EXPECT_NE(mode.output.find("--preprocess"), std::string::npos) << mode.output;

  const fs::path bad = fs::path(testing::TempDir()) / "mpcue_bound_cli_not_a_log.csv";
  std::ofstream(bad) << "this is not a vehicle log\n";
  const auto log = run("bound --input " + bad.string());
  EXPECT_EQ(log.exit_code, 1) << log.output;
  EXPECT_EQ(lines(log.output), 1) << log.output;
  EXPECT_NE(log.output.find(bad.filename().string()), std::string::npos) << log.output;

  const auto both = run("bound --scenario double-s --input " + bad.string());
  EXPECT_EQ(both.exit_code, 1) << both.output;
  EXPECT_NE(both.output.find("--scenario or --input"), std::string::npos) << both.output;
}

}  // namespace
