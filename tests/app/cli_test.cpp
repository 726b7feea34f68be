// End to end through the real CLI: the files it promises, the safety invariant on its outputs,
// the paper's claim on double-s, the TORCS log, and clear errors.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mpcue/platform/presets.hpp"
#include "mpcue/solver/qp_dump.hpp"

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;

using mpcue::cli_test::Outcome;
using mpcue::cli_test::read_csv;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run;

fs::path fresh_dir(const std::string& name) {
  return mpcue::cli_test::fresh_dir("mpcue_cli_", name);
}

void expect_inside_preset_limits(const std::map<std::string, std::vector<double>>& cols,
                                 const std::string& preset) {
  const mpcue::PlatformLimits limits = mpcue::platform_preset(preset);
  for (int a = 0; a < mpcue::kAxes; ++a) {
    const std::string axis = mpcue::kAxisNames[static_cast<std::size_t>(a)];
    const mpcue::AxisLimits& l = limits.axes[static_cast<std::size_t>(a)];
    for (double p : cols.at("platform_" + axis)) {
      ASSERT_TRUE(std::isfinite(p));
      ASSERT_GE(p, l.min_position - 1e-9) << axis;
      ASSERT_LE(p, l.max_position + 1e-9) << axis;
    }
    for (double v : cols.at("platform_" + axis + "_velocity"))
      ASSERT_LE(std::abs(v), l.max_velocity + 1e-9) << axis;
    for (double v : cols.at("platform_" + axis + "_acceleration"))
      ASSERT_LE(std::abs(v), l.max_acceleration + 1e-9) << axis;
  }
}

TEST(Cli, RunDoubleSWritesEverythingInsideTheLimits) {
  const fs::path out = fresh_dir("double_s");
  const Outcome o = run(
      "run --scenario double-s --algorithm washout --preprocess side-slip --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  for (const char* f :
       {"trajectory.csv", "metrics.json", "lateral.png", "yaw.png", "displacement.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto cols = read_csv(out / "trajectory.csv");
  for (const char* c : {"t", "platform_x", "platform_y", "platform_z", "platform_roll",
                        "platform_pitch", "platform_yaw", "vehicle_v_x", "vehicle_v_y"})
    EXPECT_TRUE(cols.count(c)) << c;
  for (const char* ch : {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"})
    for (const char* kind : {"vehicle_", "reference_", "platform_", "perceived_vehicle_",
                             "perceived_reference_", "perceived_platform_"})
      EXPECT_TRUE(cols.count(std::string(kind) + ch)) << kind << ch;
  expect_inside_preset_limits(cols, "generic-mid");
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_EQ(m["samples"].get<std::size_t>(), cols.at("t").size());
  for (const char* ch : {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"})
    for (const char* key : {"rmse", "correlation", "delay_s", "reference_rmse",
                            "reference_correlation", "reference_delay_s", "false_cue_share"})
      EXPECT_TRUE(m["channels"][ch].contains(key)) << ch << " " << key;
  EXPECT_TRUE(m.contains("limit_hits"));
}

TEST(Cli, SideSlipFeatureFollowsTheDirectLateralAccelerationBetter) {
  // The paper's claim (Figs. 5-6), measured: inside the oversteer windows, the platform's f_y
  // correlates better with the vehicle's v_y' with the side-slip feature than without.
  const fs::path out = fresh_dir("default");
  const Outcome o = run("run --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json base = read_json(out / "washout-baseline" / "metrics.json");
  const nlohmann::json slip = read_json(out / "washout-side-slip" / "metrics.json");
  const double rb = base["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  const double rs = slip["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  EXPECT_GE(slip["oversteer"]["events"].get<int>(), 2);
  EXPECT_GT(rs, rb + 0.1) << "baseline " << rb << ", side-slip " << rs;
  EXPECT_EQ(base["limit_violations"], 0);
  EXPECT_EQ(slip["limit_violations"], 0);
  // The same with the MPC (the paper's algorithm), whose runs the default job adds.
  const nlohmann::json mpc_base = read_json(out / "mpc-baseline" / "metrics.json");
  const nlohmann::json mpc_slip = read_json(out / "mpc-side-slip" / "metrics.json");
  const double mb = mpc_base["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  const double ms = mpc_slip["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  EXPECT_GT(ms, mb + 0.1) << "mpc baseline " << mb << ", side-slip " << ms;
  for (const char* f : {"lateral.png", "yaw.png", "displacement.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(o.output.find("washout-side-slip"), std::string::npos);
}

TEST(Cli, TorcsLogRunsWithoutViolationOrNonFiniteValue) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(fs::exists(log)) << "the repository's TORCS lap is missing: " << log;
  const fs::path out = fresh_dir("torcs");
  const Outcome o = run("run --input " + log.string() +
                        " --algorithm washout --preprocess side-slip --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto cols = read_csv(out / "trajectory.csv");
  for (const auto& [name, values] : cols)
    for (double v : values) ASSERT_TRUE(std::isfinite(v)) << name;
  expect_inside_preset_limits(cols, "generic-mid");
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_GT(m["input"]["dropped_samples"].get<int>(), 50);  // the ~1 s of t = 0 on the grid
}

TEST(Cli, EveryScenarioRunsInsideTheLimitsWithoutTheLimiter) {
  // The shipped washout is a fair baseline: it stays inside the limits on every shipped drive
  // without help from the final limiter.
  const Outcome list = run("scenarios");
  ASSERT_EQ(list.exit_code, 0);
  std::stringstream ss(list.output);
  for (std::string line; std::getline(ss, line);) {
    const std::string name = line.substr(0, line.find(' '));
    const fs::path out = fresh_dir("scenario_" + name);
    const Outcome o = run("run -q --scenario " + name +
                          " --algorithm washout --preprocess both --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << name << ": " << o.output;
    for (const char* v : {"washout-baseline", "washout-side-slip"}) {
      const nlohmann::json m = read_json(out / v / "metrics.json");
      EXPECT_EQ(m["limit_violations"], 0) << name << " " << v;
      EXPECT_EQ(m["limit_hits"], 0) << name << " " << v;
    }
  }
}

// Issue 3's acceptance on one drive: at the same limits and pre-processing, the MPC tracks the
// perceived reference better than the fair washout on f_y and omega_z, not worse on f_x, with
// no limit violation, no final-limiter intervention and no braking fallback.
void expect_mpc_beats_washout(const std::string& drive_args, const std::string& name) {
  const fs::path out = fresh_dir("mpc_" + name);
  const Outcome o = run("run -q " + drive_args +
                        " --algorithm washout,mpc --preprocess side-slip --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json w = read_json(out / "washout-side-slip" / "metrics.json");
  const nlohmann::json m = read_json(out / "mpc-side-slip" / "metrics.json");
  const auto rmse = [](const nlohmann::json& j, const char* c) {
    return j["channels"][c]["reference_rmse"].get<double>();
  };
  EXPECT_LT(rmse(m, "f_y"), rmse(w, "f_y")) << name;
  EXPECT_LT(rmse(m, "omega_z"), rmse(w, "omega_z")) << name;
  EXPECT_LE(rmse(m, "f_x"), rmse(w, "f_x")) << name;
  EXPECT_LE(m["channels"]["f_y"]["false_cue_share"].get<double>(),
            w["channels"]["f_y"]["false_cue_share"].get<double>())
      << name;
  EXPECT_EQ(m["limit_violations"], 0) << name;
  EXPECT_EQ(m["limit_hits"], 0) << name;
  EXPECT_EQ(m["solver"]["braking_fallbacks"], 0) << name;
  for (const char* key : {"fallbacks", "iteration_limit_hits", "iterations", "solve_time_us"})
    EXPECT_TRUE(m["solver"].contains(key)) << key;
  EXPECT_GT(m["solver"]["solve_time_us"]["median"].get<double>(), 0.0);
}

TEST(Cli, MpcTracksBetterThanTheFairWashoutOnDoubleS) {
  expect_mpc_beats_washout("--scenario double-s", "double_s");
}

TEST(Cli, MpcTracksBetterThanTheFairWashoutOnTheTorcsLap) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(fs::exists(log)) << "the repository's TORCS lap is missing: " << log;
  expect_mpc_beats_washout("--input " + log.string(), "torcs");
}

TEST(Cli, DumpedMcaQpsAreReSolvedByAnIndependentSolver) {
  // --dump-qp writes the QPs the MPC solved; Octave's exact active-set qp, through the solver
  // tests' independent oracle script, re-solves them: the objectives agree.
  const fs::path out = fresh_dir("dump");
  const fs::path dumps = fresh_dir("dump_qps");
  const Outcome o =
      run("run -q --scenario double-s --algorithm mpc --preprocess side-slip --dump-qp " +
          dumps.string() + " --dump-every 250 --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const fs::path dir = dumps / "mpc-side-slip";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".qp") files.push_back(e.path());
  ASSERT_GE(files.size(), 4u * 5u);  // ticks 0, 250, 500, 750, 1000 and the slowest
  const std::string script = std::string(MPCUE_SOURCE_DIR) + "/tests/solver/oracle_qp.py";
  const int rc = std::system(
      (std::string(MPCUE_PYTHON) + " " + script + " " + dir.string() + " >/dev/null 2>&1").c_str());
  if (WIFEXITED(rc) && WEXITSTATUS(rc) == 2)
    GTEST_SKIP() << "oracle unavailable (python3 numpy/scipy + octave)";
  ASSERT_EQ(rc, 0);
  int compared = 0;
  for (const fs::path& f : files) {
    const mpcue::solver::QpDump d = mpcue::solver::read_qp_dump_file(f.string());
    ASSERT_TRUE(d.solution.has_value()) << f;
    std::ifstream oracle(f.string() + ".oracle");
    std::string key;
    int status = -1, iterations = 0;
    double objective = 0.0;
    oracle >> key >> status >> key >> iterations >> key >> objective;
    ASSERT_TRUE(oracle) << f;
    EXPECT_EQ(status, 0) << f;
    // Only QPs our solver reported as solved must match to the 1e-6; a QP that hit the
    // iteration cap (its status is in the dump's name) is handled by the tick's fallbacks and
    // its iterate is only close. Which tick is the slowest depends on the machine's timing.
    std::ifstream head(f);
    std::string line;
    bool solved = false;
    for (int i = 0; i < 5 && std::getline(head, line); ++i)
      if (line.rfind("# name:", 0) == 0) solved = line.find(" status solved ") != std::string::npos;
    if (!solved) continue;
    EXPECT_LT(std::abs(d.solution->objective - objective) / std::max(1.0, std::abs(objective)),
              1e-6)
        << f << ": ours " << d.solution->objective << ", oracle " << objective;
    ++compared;
  }
  EXPECT_GE(compared, 4 * 4) << "most dumped QPs are solved";
}

void expect_one_line_error(const std::string& args, const std::string& fragment) {
  const Outcome o = run(args);
  EXPECT_NE(o.exit_code, 0) << args;
  EXPECT_NE(o.output.find(fragment), std::string::npos) << args << " -> " << o.output;
  EXPECT_LE(std::count(o.output.begin(), o.output.end(), '\n'), 3) << o.output;
}

TEST(Cli, BadArgumentsAndFilesGiveAClearErrorAndNonZeroExit) {
  expect_one_line_error("run --scenario nowhere --out " + fresh_dir("e1").string(), "nowhere");
  expect_one_line_error("run --algorithm magic --out " + fresh_dir("e2").string(), "magic");
  expect_one_line_error("run --preprocess sideways", "sideways");
  expect_one_line_error("run --platform no-such-rig --out " + fresh_dir("e3").string(),
                        "no-such-rig");
  expect_one_line_error("run --input /no/such/file.csv", "/no/such/file.csv");
  const fs::path bad = fs::path(testing::TempDir()) / "bad_log.csv";
  std::ofstream(bad) << "t,f_x\n0,1\n";
  expect_one_line_error("run --input " + bad.string() + " --out " + fresh_dir("e4").string(),
                        "bad_log.csv");
  const fs::path cfg = fs::path(testing::TempDir()) / "bad.toml";
  std::ofstream(cfg) << "[washout]\nfoo = 1\n";
  expect_one_line_error("run --config " + cfg.string() + " --out " + fresh_dir("e5").string(),
                        "washout.foo");
  expect_one_line_error("frobnicate", "frobnicate");
}

TEST(Cli, HelpDocumentsEveryOption) {
  const Outcome o = run("run --help");
  EXPECT_EQ(o.exit_code, 0);
  for (const char* opt :
       {"--scenario", "--input", "--algorithm", "--preprocess", "--platform", "--config", "--out"})
    EXPECT_NE(o.output.find(opt), std::string::npos) << opt;
  EXPECT_EQ(run("--help").exit_code, 0);
  const Outcome cfg = run("config");
  EXPECT_EQ(cfg.exit_code, 0);
  EXPECT_NE(cfg.output.find("[washout.tilt]"), std::string::npos);
}

}  // namespace
