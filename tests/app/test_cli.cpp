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

#include "../solver/kkt_check.hpp"
#include "cli_runner.hpp"
#include "support/octave_oracle.hpp"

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
  for (const char* f : {"trajectory.csv", "metrics.json", "config.toml", "platform.toml",
                        "lateral.png", "yaw.png", "displacement.png", "lateral.svg", "report.html"})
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
  // correlates better with the vehicle's v_y' with the side-slip feature than without, for the
  // paper's algorithm (the MPC). The corpus-tuned washout (faster sway, lateral tilt) follows
  // v_y' about equally with both references (0.53 / 0.52 on double-s, docs/washout.md), so only
  // that both runs stay sound is checked for it.
  const fs::path out = fresh_dir("default");
  const Outcome o = run("run --no-plots --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json base = read_json(out / "washout-baseline" / "metrics.json");
  const nlohmann::json slip = read_json(out / "washout-side-slip" / "metrics.json");
  const double rb = base["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  const double rs = slip["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  EXPECT_GE(slip["oversteer"]["events"].get<int>(), 2);
  EXPECT_GT(rs, 0.3) << "baseline " << rb << ", side-slip " << rs;
  EXPECT_EQ(base["limit_violations"], 0);
  EXPECT_EQ(slip["limit_violations"], 0);
  // The same with the MPC (the paper's algorithm), whose runs the default job adds.
  const nlohmann::json mpc_base = read_json(out / "mpc-baseline" / "metrics.json");
  const nlohmann::json mpc_slip = read_json(out / "mpc-side-slip" / "metrics.json");
  const double mb = mpc_base["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  const double ms = mpc_slip["oversteer"]["platform_fy_vs_direct_lateral_correlation"];
  EXPECT_GT(ms, mb + 0.1) << "mpc baseline " << mb << ", side-slip " << ms;
  EXPECT_NE(o.output.find("washout-side-slip"), std::string::npos);
}

TEST(Cli, TorcsLogRunsWithoutViolationOrNonFiniteValue) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(fs::exists(log)) << "the repository's TORCS lap is missing: " << log;
  const fs::path out = fresh_dir("torcs");
  const Outcome o = run("run --no-plots --input " + log.string() +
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
    const Outcome o = run("run --no-plots -q --scenario " + name +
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
  const Outcome o = run("run --no-plots -q " + drive_args +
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

// Largest |u - u_oracle| over the horizon, relative to each input's range (ubu - lbu).
double input_error(const mpcue::solver::QpDump& d, const std::vector<Eigen::VectorXd>& oracle_u) {
  double worst = 0.0;
  for (int j = 0; j < d.data.nu(); ++j) {
    double range = 0.0;
    for (int k = 0; k < d.horizon; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const double r = d.stage.ubu[ku](j) - d.stage.lbu[ku](j);
      range = std::max(range, std::isfinite(r) ? r : 1.0);
    }
    for (int k = 0; k < d.horizon; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      worst = std::max(worst, std::abs(d.solution->u[ku](j) - oracle_u[ku](j)) / range);
    }
  }
  return worst;
}

// Issue 13's exactness: every QP the MPC solves on double-s (all 1001 ticks) and on the first 1000
// ticks of the TORCS lap (its first 1101 rows: the reader drops the standing start), dumped by
// --dump-qp, re-solved by Octave's exact active-set qp through the solver tests' independent oracle
// script: every input sequence within 1e-6 of the input's range, none at the working-set cap. Where
// Octave's own answer is the less exact one (ours feasible, and Octave's objective higher or lower
// only by violating a bound: its qp stops at its own tolerances, ~1e-8), that is counted and must
// stay rare.
TEST(Cli, EveryMpcQpOfDoubleSAndATorcsLapIsExact) {
#ifdef MPCUE_SANITIZED
  GTEST_SKIP() << "numerical check of 8000 QPs: the Release pass runs it (dumps and the "
                  "oracle run under the sanitizers in MpcBlocking.NonUniformQpAgreesWithOctave)";
#endif
  const fs::path lap_dir = fresh_dir("exact_lap");
  fs::create_directories(lap_dir);
  const fs::path lap = lap_dir / "lap.csv";
  {
    std::ifstream in(fs::path(MPCUE_SOURCE_DIR) / "data" / "torcs_forza_berniw_100hz.csv");
    std::ofstream out(lap);
    std::string line;
    for (int row = 0; row <= 1101 && std::getline(in, line); ++row) out << line << "\n";
  }
  // The uniform 1 s horizon (20 stages of 50 ms): Octave's qp took over 10 minutes for the
  // 4000 QPs of the default 3 s non-uniform horizon on double-s, too long for the suite; those
  // are checked on a sample (MpcBlocking.NonUniformQpAgreesWithOctave).
  const fs::path config = lap_dir / "uniform.toml";
  std::ofstream(config) << "[mpc]\nhorizon_time = 1.0\nblock_time = 0.05\nprediction = \"decay\"\n";
  struct Drive {
    std::string name, input;
    int every;
    std::size_t min_qps;
  };
  // Also the QPs of the MPC planning inside dim-hexapod's legs (the leg boxes are their stage
  // bounds, docs/mpc.md "Leg constraints"), every 5th tick.
  const Drive drives[] = {{"double-s", "--scenario double-s", 1, 4000},
                          {"torcs", "--input " + lap.string(), 1, 4000},
                          {"dim-hexapod", "--scenario double-s --platform dim-hexapod", 5, 790}};
  for (const Drive& drive : drives) {
    const fs::path out = fresh_dir("exact_out_" + drive.name);
    const fs::path dumps = fresh_dir("exact_qps_" + drive.name);
    const Outcome o = run("run --no-plots -q " + drive.input +
                          " --algorithm mpc --preprocess side-slip --config " + config.string() +
                          " --dump-qp " + dumps.string() + " --dump-every " +
                          std::to_string(drive.every) + " --out " + out.string());
    ASSERT_EQ(o.exit_code, 0) << o.output;
    const fs::path dir = dumps / "mpc-side-slip";
    std::vector<fs::path> files;
    // QPs solved again with relaxed bounds (metrics.json solver.relaxed_solves) are dumped
    // with the bounds they were solved with, and checked like the others.
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".qp" && e.path().filename().string().rfind("tick", 0) == 0)
        files.push_back(e.path());
    ASSERT_GE(files.size(), drive.min_qps) << drive.name;
    const mpcue::test_support::OracleRun oracle = mpcue::test_support::run_octave_oracle(dir);
    if (oracle.outcome == mpcue::test_support::OracleRun::Outcome::kUnavailable)
      GTEST_SKIP() << "oracle unavailable (python3 numpy/scipy + octave): " << oracle.log;
    ASSERT_EQ(oracle.outcome, mpcue::test_support::OracleRun::Outcome::kSolved) << oracle.log;
    double worst = 0.0, worst_octave = 0.0;
    int unsolved = 0, octave_less_exact = 0;
    for (const fs::path& f : files) {
      const mpcue::solver::QpDump d = mpcue::solver::read_qp_dump_file(f.string());
      ASSERT_TRUE(d.solution.has_value()) << f;
      // The status is in the dump's name comment (the reader keeps the file name instead).
      std::ifstream head(f);
      std::string line;
      bool solved = false;
      for (int i = 0; i < 5 && std::getline(head, line); ++i)
        if (line.rfind("# name:", 0) == 0)
          solved = line.find(" status solved ") != std::string::npos;
      unsolved += solved ? 0 : 1;
      const mpcue::test_support::OracleResult r = mpcue::test_support::read_oracle(
          f.string() + ".oracle", d.data.nx(), d.data.nu(), d.horizon);
      ASSERT_EQ(r.status, 0) << f << ": Octave qp status " << r.status;
      const double e = input_error(d, r.u);
      if (e > 1e-6) {
        // Octave's qp stops at its own tolerances too: where the inputs differ by more, ours
        // must be feasible (independent check) with an objective no higher than Octave's.
        const auto kkt = mpcue::solver::testing::check_kkt(d, *d.solution);
        EXPECT_LT(kkt.bound_violation, 1e-8) << f;
        EXPECT_LT(kkt.dynamics, 1e-9) << f;
        // Octave's lower objective, where it has one, is bought with a bound violation.
        double octave_violation = 0.0;
        for (int k = 1; k <= d.horizon; ++k) {
          const auto ku = static_cast<std::size_t>(k);
          for (int i = 0; i < d.data.nbx(); ++i) {
            const double xi = r.x[ku](d.data.idxbx[static_cast<std::size_t>(i)]);
            octave_violation =
                std::max({octave_violation, d.stage.lbx[ku](i) - xi, xi - d.stage.ubx[ku](i)});
          }
        }
        const bool ours_lower =
            d.solution->objective <= r.objective + 1e-12 * std::max(1.0, std::abs(r.objective));
        EXPECT_TRUE(ours_lower || octave_violation > 1e-9)
            << f << ": |du|/range " << e << ", objective ours " << d.solution->objective
            << " Octave " << r.objective << ", Octave's bound violation " << octave_violation;
        ++octave_less_exact;
        worst_octave = std::max(worst_octave, e);
      } else {
        worst = std::max(worst, e);
      }
    }
    EXPECT_EQ(unsolved, 0) << drive.name << ": QPs at the cap or otherwise unsolved";
    std::printf(
        "%s: %zu QPs, largest |u - u_octave| / input range %.2e; on %d more up to %.2e, "
        "ours feasible, Octave's objective higher or bought by a bound violation\n",
        drive.name.c_str(), files.size(), worst, octave_less_exact, worst_octave);
    EXPECT_LE(octave_less_exact, static_cast<int>(files.size()) / 100) << drive.name;
    fs::remove_all(dumps);
  }
}

void expect_one_line_error(const std::string& args, const std::string& fragment) {
  const Outcome o = run(args);
  EXPECT_NE(o.exit_code, 0) << args;
  EXPECT_NE(o.output.find(fragment), std::string::npos) << args << " -> " << o.output;
  EXPECT_LE(std::count(o.output.begin(), o.output.end(), '\n'), 3) << o.output;
}

TEST(Cli, BadArgumentsAndFilesGiveAClearErrorAndNonZeroExit) {
  expect_one_line_error("run --no-plots --scenario nowhere --out " + fresh_dir("e1").string(),
                        "nowhere");
  expect_one_line_error("run --no-plots --algorithm magic --out " + fresh_dir("e2").string(),
                        "magic");
  expect_one_line_error("run --no-plots --preprocess sideways", "sideways");
  expect_one_line_error("run --no-plots --platform no-such-rig --out " + fresh_dir("e3").string(),
                        "no-such-rig");
  expect_one_line_error("run --no-plots --input /no/such/file.csv", "/no/such/file.csv");
  const fs::path bad = fs::path(testing::TempDir()) / "bad_log.csv";
  std::ofstream(bad) << "t,f_x\n0,1\n";
  expect_one_line_error(
      "run --no-plots --input " + bad.string() + " --out " + fresh_dir("e4").string(),
      "bad_log.csv");
  const fs::path cfg = fs::path(testing::TempDir()) / "bad.toml";
  std::ofstream(cfg) << "[washout]\nfoo = 1\n";
  expect_one_line_error(
      "run --no-plots --config " + cfg.string() + " --out " + fresh_dir("e5").string(),
      "washout.foo");
  expect_one_line_error("frobnicate", "frobnicate");
}

TEST(Cli, HelpDocumentsEveryOption) {
  const Outcome o = run("run --help");
  EXPECT_EQ(o.exit_code, 0);
  for (const char* opt : {"--scenario", "--input", "--algorithm", "--preprocess", "--platform",
                          "--config", "--out", "--no-plots"})
    EXPECT_NE(o.output.find(opt), std::string::npos) << opt;
  EXPECT_EQ(run("--help").exit_code, 0);
  const Outcome cfg = run("config");
  EXPECT_EQ(cfg.exit_code, 0);
  EXPECT_NE(cfg.output.find("[washout.tilt]"), std::string::npos);
}

// ---- Issue 9: settings with their valid ranges, the MPC in seconds, clear errors. ----

fs::path write_config(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / ("mpcue_cfg_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

// The first line of the output, and how many lines there are.
std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(Cli, SettingsOutsideTheirValidRangeAreRefusedNamingTheKeyAndTheRange) {
  // One key of each class: a clamp, a rate, a gain, a time constant, a damping, a weight, the
  // sample time, the horizon, cut-offs above the Nyquist frequency (high- and low-pass alike),
  // an integer count, an evaluation setting.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[input_limits]\nmax_specific_force_xy = -1.0\n", "[input_limits] max_specific_force_xy"},
      {"[input_limits]\nmax_specific_force_z = 0.0\n", "[input_limits] max_specific_force_z"},
      {"[input_limits]\nmax_angular_velocity = 0.0\n", "[input_limits] max_angular_velocity"},
      {"[input_limits]\nmax_jerk = -5.0\n", "[input_limits] max_jerk"},
      {"[washout.sway]\ngain = -0.3\n", "[washout.sway] gain"},
      {"[washout.roll]\nsmoothing_time = 0.0\n", "[washout.roll] smoothing_time"},
      {"[washout.heave]\nzeta = -1.0\n", "[washout.heave] zeta"},
      {"[washout.surge]\nomega_n = 1000.0\n", "[washout.surge] omega_n"},
      {"[mpc.lateral]\nposition = 1e30\n", "[mpc.lateral] position"},
      {"[mpc.yaw]\nangular_input = -1e-3\n", "[mpc.yaw] angular_input"},
      {"[run]\nsample_time = 1e-6\n", "[run] sample_time"},
      {"[mpc]\nhorizon_time = 0.0\n", "[mpc] horizon_time"},
      {"[mpc]\nhorizon_time = 0.05\n", "horizon_time"},  // shorter than 2 blocks
      {"[preprocessing.yaw_rate]\nhigh_pass_hz = 1000.0\n",
       "[preprocessing.yaw_rate] high_pass_hz"},
      {"[preprocessing.vertical]\nlow_pass_hz = 1000.0\n", "[preprocessing.vertical] low_pass_hz"},
      {"[mpc]\nmax_iterations = 0\n", "[mpc] max_iterations"},
      {"[evaluation]\noversteer_threshold = -1.0\n", "[evaluation] oversteer_threshold"},
  };
  int i = 0;
  for (const auto& [text, key] : cases) {
    const fs::path cfg = write_config("bad" + std::to_string(i++), text);
    const Outcome o =
        run("run --no-plots --scenario step-steer --algorithm washout --quiet --config " +
            cfg.string() + " --out " + fresh_dir("range").string());
    EXPECT_EQ(o.exit_code, 1) << text << o.output;
    EXPECT_NE(o.output.find(key), std::string::npos) << text << " -> " << o.output;
    EXPECT_EQ(lines(o.output), 1u) << o.output;
    if (key.front() == '[') {
      EXPECT_NE(o.output.find("valid range"), std::string::npos) << o.output;
    }
  }
  // The Nyquist rule is the same for high- and low-pass: 1/(2T) = 50 Hz at 100 Hz.
  const Outcome hp =
      run("run --no-plots --quiet --algorithm washout --config " +
          write_config("hp", "[preprocessing.yaw_rate]\nhigh_pass_hz = 60.0\n").string());
  EXPECT_NE(hp.output.find("(0, 50) Hz"), std::string::npos) << hp.output;
}

TEST(Cli, ServeRefusesTheSameConfigurationsAndBadWatchdogTimes) {
  // The same loader: refused before any socket or motion.
  const fs::path cfg = write_config("serve_bad", "[input_limits]\nmax_specific_force_xy = -1.0\n");
  const Outcome o = run("serve --quiet --duration 0.1 --config " + cfg.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("[input_limits] max_specific_force_xy"), std::string::npos) << o.output;
  EXPECT_EQ(lines(o.output), 1u) << o.output;
  // At the control period it runs at: a 40 Hz low-pass is fine at 100 Hz, not at 50 Hz.
  const fs::path lp = write_config("serve_lp", "[preprocessing.vertical]\nlow_pass_hz = 40.0\n");
  const Outcome slow = run("serve --quiet --duration 0.1 --rate 50 --config " + lp.string());
  EXPECT_EQ(slow.exit_code, 1) << slow.output;
  EXPECT_NE(slow.output.find("[preprocessing.vertical] low_pass_hz"), std::string::npos)
      << slow.output;
  for (const char* option :
       {"--input-timeout -1", "--input-timeout 0", "--park-after -5", "--rate 0"}) {
    const Outcome w = run(std::string("serve --quiet --duration 0.1 ") + option);
    EXPECT_EQ(w.exit_code, 2) << option << w.output;
    const std::string name = std::string(option).substr(0, std::string(option).find(' '));
    EXPECT_NE(w.output.find(name), std::string::npos) << w.output;
    EXPECT_NE(w.output.find("valid range"), std::string::npos) << w.output;
    EXPECT_EQ(lines(w.output), 1u) << w.output;
  }
}

TEST(Cli, ImplausibleButLegalSettingsRunWithOneWarningLineNamingTheKey) {
  const fs::path cfg = write_config(
      "warn", "[mpc.lateral]\nposition = 1e6\n[preprocessing.yaw_rate]\nhigh_pass_hz = 20.0\n");
  const Outcome o =
      run("run --no-plots --scenario step-steer --algorithm washout --quiet --config " +
          cfg.string() + " --out " + fresh_dir("warn").string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("warning: " + cfg.string() + ": [mpc.lateral] position = 1e+06"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("[preprocessing.yaw_rate] high_pass_hz = 20"), std::string::npos)
      << o.output;
  EXPECT_EQ(lines(o.output), 2u) << o.output;  // one line each, nothing else with --quiet
}

TEST(Cli, OversteerThresholdIsReadAndMovesTheOversteerWindows) {
  const auto windows = [](const std::string& threshold) {
    const fs::path out = fresh_dir("oversteer" + threshold);
    const fs::path cfg =
        write_config("os" + threshold, "[evaluation]\noversteer_threshold = " + threshold + "\n");
    const Outcome o =
        run("run --no-plots --scenario double-s --algorithm washout --quiet --config " +
            cfg.string() + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 0) << o.output;
    const nlohmann::json m = read_json(out / "metrics.json");
    EXPECT_EQ(m["oversteer"]["threshold_m_s2"].get<double>(), std::stod(threshold));
    return m["oversteer"]["window_s"].get<double>();
  };
  const double low = windows("1.0"), usual = windows("2.5"), none = windows("50.0");
  // A lower threshold can only widen the windows; v_y' of a car never reaches 50 m/s^2.
  EXPECT_GT(low, usual);
  EXPECT_GT(usual, 0.0);
  EXPECT_EQ(none, 0.0);
}

TEST(Cli, TheMpcCuesTheSameAtAnyControlRate) {
  // The horizon and move blocking are times: the same slalom at 100 Hz and at 500 Hz gives the
  // same sway and yaw excursions (with horizon and block in control periods, 500 Hz had a
  // 0.2 s horizon and swayed far more).
  const auto excursions = [](const std::string& sample_time) {
    const fs::path out = fresh_dir("rate" + sample_time);
    const fs::path cfg =
        write_config("rate" + sample_time, "[run]\nsample_time = " + sample_time + "\n");
    const Outcome o = run("run --no-plots --scenario slalom --algorithm mpc --quiet --config " +
                          cfg.string() + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 0) << o.output;
    const auto cols = read_csv(out / "trajectory.csv");
    std::array<double, 2> peak{0.0, 0.0};
    for (double y : cols.at("platform_y")) peak[0] = std::max(peak[0], std::abs(y));
    for (double r : cols.at("platform_yaw")) peak[1] = std::max(peak[1], std::abs(r));
    return peak;
  };
  const auto slow = excursions("0.01"), fast = excursions("0.002");
  std::printf("slalom peaks: sway %.4f / %.4f m, yaw %.4f / %.4f rad (100 / 500 Hz)\n", slow[0],
              fast[0], slow[1], fast[1]);
  EXPECT_GT(slow[0], 0.01);
  EXPECT_NEAR(fast[0], slow[0], 0.1 * slow[0]);
  EXPECT_NEAR(fast[1], slow[1], 0.1 * slow[1] + 1e-3);
}

TEST(Cli, TheOldTickCountKeysOfTheHorizonSayWhatToUseInstead) {
  for (const char* key : {"horizon = 100", "block = 5"}) {
    const fs::path cfg = write_config("old", std::string("[mpc]\n") + key + "\n");
    const Outcome o = run("run --no-plots --quiet --config " + cfg.string());
    EXPECT_EQ(o.exit_code, 1) << o.output;
    EXPECT_NE(o.output.find("_time"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("seconds"), std::string::npos) << o.output;
    EXPECT_EQ(lines(o.output), 1u) << o.output;
  }
}

TEST(Cli, UsageErrorsAreOneLineWithExitCodeTwo) {
  for (const char* args :
       {"frobnicate", "run --no-plots --frobnicate", "run --no-plots --dump-every -1",
        "run --no-plots --dump-every x", "run --no-plots --preprocess sideways",
        "serve --rate fast", "run --no-plots --out"}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.exit_code, 2) << args << ": " << o.output;
    EXPECT_EQ(o.output.rfind("mpcue: ", 0), 0u) << o.output;
    EXPECT_EQ(lines(o.output), 1u) << args << ": " << o.output;
    EXPECT_LT(o.output.size(), 200u) << o.output;  // no 300-digit range
  }
  const Outcome dump = run("run --no-plots --dump-every -1");
  EXPECT_NE(dump.output.find("--dump-every"), std::string::npos) << dump.output;
  EXPECT_EQ(run("--help").exit_code, 0);
  EXPECT_EQ(run("--version").exit_code, 0);
}

TEST(Cli, VersionIsTheProjectsVersion) {
  // The version is written once, in CMakeLists.txt's project(); --version prints it.
  std::ifstream cmake(fs::path(MPCUE_SOURCE_DIR) / "CMakeLists.txt");
  std::stringstream text;
  text << cmake.rdbuf();
  const std::string s = text.str();
  const std::string key = "project(mpcue VERSION ";
  const std::size_t at = s.find(key);
  ASSERT_NE(at, std::string::npos);
  const std::string version =
      s.substr(at + key.size(), s.find(' ', at + key.size()) - at - key.size());
  const Outcome o = run("--version");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output, "mpcue " + version + "\n");
}

TEST(Cli, DegenerateHexapodFilesNameTheProblem) {
  const std::string actuator = R"(
[hexapod.actuator]
min_length = 1.1
max_length = 1.5
max_velocity = 0.8
max_acceleration = 10.0
max_jerk = 400.0
)";
  const std::string base = R"(name = "bad-rig"
[hexapod]
base_radius = 1.0
base_angles_deg = [-10, 10, 110, 130, 230, 250]
neutral_height = 1.2
motion_reference_point = [0.0, 0.0, 0.6]
park = [0, 0, -0.22, 0, 0, 0]
)";
  // Platform joints on one line (the x axis).
  const fs::path collinear = write_config(
      "collinear", base +
                       "platform_joints = [[-0.6, 0, 0], [-0.3, 0, 0], [-0.1, 0, 0], [0.1, 0, 0], "
                       "[0.3, 0, 0], [0.6, 0, 0]]\n" +
                       actuator);
  Outcome o = run("run --no-plots --quiet --platform " + collinear.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("platform joints are collinear"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("stroke"), std::string::npos) << o.output;  // not a stroke problem
  // All at one point.
  const fs::path point = write_config(
      "point", base + "platform_radius = 0.0\nplatform_angles_deg = [0, 60, 120, 180, 240, 300]\n" +
                   actuator);
  o = run("run --no-plots --quiet --platform " + point.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  EXPECT_NE(o.output.find("platform joints all coincide"), std::string::npos) << o.output;
  // Joints in a plane, but every leg vertical (each platform joint above its base joint): the
  // platform is unresisted in the plane, a singular Jacobian; its condition number is short.
  const fs::path vertical = write_config("vertical", R"(name = "vertical-legs"
[hexapod]
base_radius = 1.0
base_angles_deg = [-10, 10, 110, 130, 230, 250]
platform_radius = 1.0
platform_angles_deg = [-10, 10, 110, 130, 230, 250]
neutral_leg_length = 1.3
motion_reference_point = [0.0, 0.0, 0.6]
park = [0, 0, -0.1, 0, 0, 0]
)" + actuator);
  o = run("run --no-plots --quiet --platform " + vertical.string());
  EXPECT_EQ(o.exit_code, 1) << o.output;
  const auto at = o.output.find("condition number ");
  ASSERT_NE(at, std::string::npos) << o.output;
  const std::string number = o.output.substr(at + 17, o.output.find(' ', at + 17) - at - 17);
  EXPECT_LE(number.size(), 9u) << o.output;  // e.g. 3.2e+17 or infinite
}

}  // namespace
