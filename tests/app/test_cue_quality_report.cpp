// The cue-quality report (scripts/cue-quality-report.sh, docs/cue-quality.md): its table
// builder's summary, verdicts and tilt trade-off on made-up runs whose figures are known, and the
// whole script end to end on double-s, with a missing corpus log skipped and said so.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using mpcue::cli_test::fresh_dir;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run_shell;

const fs::path kRoot = MPCUE_SOURCE_DIR;
const char* const kChannels[] = {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A metrics.json with the keys the builder reads: every channel and target closes `gap` of a
// gap from nothing 1 to bound 0 (run_rmse = 1 - gap), with `false_cue` false cues.
nlohmann::json fake_metrics(double gap, double false_cue, int limit_hits) {
  nlohmann::json m;
  m["samples"] = 100;
  m["limit_hits"] = limit_hits;
  m["limit_violations"] = 0;
  m["solver"] = {{"fallbacks", 0}, {"iteration_limit_hits", 0}};
  for (const char* c : kChannels) {
    m["channels"][c]["false_cue_share"] = false_cue;
    for (const char* t : {"tracking", "fidelity"})
      m["bound"][t][c] = {
          {"nothing_rmse", 1.0}, {"bound_rmse", 0.0}, {"run_rmse", 1.0 - gap}, {"gap_closed", gap}};
  }
  return m;
}

void write_run(const fs::path& out, const std::string& drive, const std::string& folder,
               const nlohmann::json& m) {
  const fs::path dir = out / drive / folder;
  fs::create_directories(dir);
  std::ofstream(dir / "metrics.json") << m.dump();
  std::ofstream(out / drive / fs::path(folder).begin()->string() / "ok");
}

// A tilt trade-off run's bound.json: per pair the points (weight, tracking gap, fidelity gap).
using FrontPoints = std::vector<std::array<double, 3>>;
void write_tilt(const fs::path& out, const std::string& drive, const FrontPoints& f_y_omega_x,
                const FrontPoints& f_x_omega_y) {
  nlohmann::json j;
  for (const auto& [key, points] :
       {std::pair{"f_y_omega_x", &f_y_omega_x}, std::pair{"f_x_omega_y", &f_x_omega_y}}) {
    j["tilt_trade_off"][key] = nlohmann::json::array();
    for (const auto& [w, tracking, fidelity] : *points)
      j["tilt_trade_off"][key].push_back(
          {{"weight", w}, {"tracking_gap_closed", tracking}, {"fidelity_gap_closed", fidelity}});
  }
  const fs::path dir = out / drive / "tilt";
  fs::create_directories(dir);
  std::ofstream(dir / "bound.json") << j.dump();
  std::ofstream(dir / "ok");
}

TEST(CueQualityReport, SummaryAndVerdictsOfKnownRuns) {
  const fs::path dir = fresh_dir("cue_quality_", "tables");
  const fs::path out = dir / "runs";
  fs::create_directories(dir);
  // Three validation drives and one training drive; the default MPC closes 0.2, 0.6 and 0.9
  // of every gap on the validation drives (median 0.6, worst 0.2), the washout 0.1 each.
  std::ofstream(dir / "manifest.csv")
      << "name,track,robot,index,car,laps,decimation,split\n"
         "a,road/a,bt,1,car1-trb1,2,5,validation\nb,road/b,bt,1,car1-trb1,2,5,validation\n"
         "c,dirt/c,bt,1,car1-trb1,2,5,validation\nt,road/t,bt,1,car1-trb1,2,5,train\n";
  const std::vector<std::pair<std::string, double>> by_default = {
      {"a", 0.2}, {"b", 0.6}, {"c", 0.9}, {"t", 0.4}};
  for (const auto& [drive, gap] : by_default) {
    nlohmann::json mpc = fake_metrics(gap, 0.05, 0);
    if (drive == "b") mpc["solver"]["fallbacks"] = 1;
    // From lap 2 the memory closes 0.8 of every gap on a and c, 0.7 on b's f_y; drive t does
    // not lap (no from_second_lap: left out of that section).
    // Its first lap closes 0.65 on a and c, 0.55 on b's omega_z.
    if (drive != "t")
      for (const char* c : kChannels) {
        mpc["bound"]["from_second_lap"]["tracking"][c]["gap_closed"] =
            drive == "b" && std::string(c) == "f_y" ? 0.7 : 0.8;
        for (int lap = 0; lap < 2; ++lap)
          mpc["bound"]["laps"][lap]["tracking"][c]["gap_closed"] =
              drive == "b" && std::string(c) == "omega_z" ? 0.55 : 0.65;
      }
    write_run(out, drive, "base/mpc-side-slip", mpc);
    write_run(out, drive, "base/washout-side-slip", fake_metrics(0.1, 0.10, 0));
    write_run(out, drive, "base/mpc-vehicle", fake_metrics(0.35, 0.05, 0));
    write_run(out, drive, "base/washout-vehicle", fake_metrics(0.05, 0.10, 0));
    for (const char* k : {"decay", "linear", "hold", "vehicle", "oracle"})
      write_run(out, drive, k, fake_metrics(0.5, 0.05, 0));
  }
  // The tilt trade-off: on a the ideal motion has fidelity > 0 with tracking 0.9 (f_y) and 0.8
  // (f_x); on b only with f_y tracking 0.4; on c no f_x point has fidelity > 0; t has none run.
  write_tilt(out, "a", {{0.0, 1.0, -0.5}, {0.1, 0.9, 0.2}, {1.0, 0.6, 0.9}},
             {{0.0, 1.0, -0.3}, {0.1, 0.8, 0.1}});
  write_tilt(out, "b", {{0.0, 1.0, -1.0}, {1.0, 0.4, 0.5}}, {{0.0, 1.0, -0.3}, {0.1, 0.8, 0.1}});
  write_tilt(out, "c", {{0.0, 1.0, -0.5}, {0.1, 0.9, 0.2}}, {{0.0, 1.0, -0.3}, {10.0, 0.5, -0.1}});
  const fs::path doc = dir / "report.md";
  const auto r = run_shell(std::string(MPCUE_PYTHON) + " '" +
                           (kRoot / "scripts/cue-quality-tables.py").string() + "' --out '" +
                           out.string() + "' --manifest '" + (dir / "manifest.csv").string() +
                           "' --doc '" + doc.string() + "' --drives 'a b c t'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_text(doc);
  // Validation: median / worst of {0.2, 0.6, 0.9}; training: the one drive's 0.4.
  EXPECT_NE(text.find("| MPC track (side-slip) | 0.60 / 0.20 | 0.60 / 0.20 | 0.60 / 0.20 |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| MPC track (side-slip) | 0.40 / 0.40 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| MPC decay (side-slip) | 0.50 / 0.50 |"), std::string::npos) << text;
  EXPECT_NE(text.find("≥ 0.5 of the tracking gap on f_x: **not met** (2 of 3; not on a)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("better than the washout (linear-model RMSE): **met** (3 of 3)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("fidelity gap on f_y: **met** (3 of 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("false-cue share ≤ the washout's (drive-channels): **met** (18 of 18)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("0 solver fallbacks: **not met** (2 of 3; not on b)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("0 limit violations: **met** (3 of 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("### a (validation, 100 samples)"), std::string::npos) << text;
  // From the second lap: the three validation drives that lap, none of the training ones.
  EXPECT_NE(text.find("| MPC track (side-slip) | 0.80 / 0.80 | 0.80 / 0.70 | 0.80 / 0.80 |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| b | – / 0.80 / – | – / 0.70 / – |"), std::string::npos) << text;
  EXPECT_NE(text.find("on f_y from lap 2: **not met** (2 of 3; not on b)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("on ω_z from lap 2: **met** (3 of 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("Over the 0 training drives that lap"), std::string::npos) << text;
  // The first lap: the default's verdicts and b's row (the other runs have no laps).
  EXPECT_NE(text.find("| MPC linear (side-slip) | 0.50 / 0.50 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| b | – / – / 0.65 / – |"), std::string::npos) << text;
  EXPECT_NE(text.find("on f_x on the first lap: **met** (3 of 3)"), std::string::npos) << text;
  EXPECT_NE(text.find("| a | validation | 0.90 / 0.20 (λ 0.1) | 0.20 / 0.20 | 0.80 / 0.10 (λ "
                      "0.1) | 0.20 / 0.20 |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| b | validation | 0.40 / 0.50 (λ 1) |"), std::string::npos) << text;
  EXPECT_NE(text.find("| c | validation | 0.90 / 0.20 (λ 0.1) | 0.90 / 0.90 | none |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| t | train | – | 0.40 / 0.40 | – | 0.40 / 0.40 |"), std::string::npos)
      << text;
  EXPECT_NE(text.find("(issue 11's fidelity target is reachable): **no** on 1 of 3 validation "
                      "drives; not on b, c"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("on ω_z on the first lap: **not met** (2 of 3; not on b)"), std::string::npos)
      << text;
}

TEST(CueQualityReport, RunsDoubleSAndSkipsAMissingLog) {
  const fs::path dir = fresh_dir("cue_quality_", "double_s");
  fs::create_directories(dir / "no-logs");
  const fs::path doc = dir / "report.md";
  const auto r = run_shell("bash '" + (kRoot / "scripts/cue-quality-report.sh").string() +
                           "' --only double-s,dirt-1_berniw_5 --jobs 2 --corpus '" +
                           (dir / "no-logs").string() + "' --out '" + (dir / "runs").string() +
                           "' --doc '" + doc.string() + "' --mpcue '" MPCUE_CLI_PATH "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("skipping dirt-1_berniw_5: no log"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[7/7] double-s"), std::string::npos) << r.output;
  const std::string text = read_text(doc);
  EXPECT_NE(text.find("**skipped, no log**"), std::string::npos);
  EXPECT_NE(text.find("### double-s (built-in, 1001 samples)"), std::string::npos);
  // Its tilt trade-off ran; the flat double-s has no roll or pitch rate to be faithful to.
  EXPECT_TRUE(read_json(dir / "runs/double-s/tilt/bound.json").contains("tilt_trade_off"));
  EXPECT_NE(text.find("| double-s | built-in | – |"), std::string::npos) << text;
  // The table's tracking f_y row holds each run's own metrics.json figures: gap closed with two
  // decimals, and nothing and bound of the bound.
  const auto ms = read_json(dir / "runs/double-s/base/mpc-side-slip/metrics.json");
  const auto oracle = read_json(dir / "runs/double-s/oracle/metrics.json");
  ASSERT_EQ(oracle["solver"]["prediction"], "oracle");
  const auto& b = ms["bound"]["tracking"]["f_y"];
  const auto& bo = oracle["bound"]["tracking"]["f_y"];
  // Independent of the builder: gap_closed is (nothing - run) / (nothing - bound).
  const double gap = (b["nothing_rmse"].get<double>() - b["run_rmse"].get<double>()) /
                     (b["nothing_rmse"].get<double>() - b["bound_rmse"].get<double>());
  EXPECT_NEAR(gap, b["gap_closed"].get<double>(), 1e-12);
  const std::string row_start = "| tracking | f_y | ";
  const auto row = text.find(row_start);
  ASSERT_NE(row, std::string::npos);
  const std::string line = text.substr(row, text.find('\n', row) - row);
  char expected[64];
  std::snprintf(expected, sizeof expected, "(%.2f)", gap);
  EXPECT_NE(line.find(expected), std::string::npos) << line;
  std::snprintf(expected, sizeof expected, "(%.2f)", bo["gap_closed"].get<double>());
  EXPECT_NE(line.find(expected), std::string::npos) << line;
  std::snprintf(expected, sizeof expected, "| %.4g | %.4g |", b["nothing_rmse"].get<double>(),
                b["bound_rmse"].get<double>());
  EXPECT_NE(line.find(expected), std::string::npos) << line;
  EXPECT_EQ(ms["limit_violations"], 0);
}

}  // namespace
