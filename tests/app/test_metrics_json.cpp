// metrics.json says "not found" and "undefined" as such: a delay the cross-correlation search
// did not find is null with `*_delay_found: false` (never the search bound, never a 0 that reads
// as "no lag"), and a correlation with a constant signal is null (never the 0 the metric
// returns). Run through the real CLI on drives where the truth is known.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using mpcue::cli_test::fresh_dir;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run;

constexpr const char* kChannels[] = {"f_x", "f_y", "f_z", "omega_x", "omega_y", "omega_z"};

// A car standing still for 10 s at 100 Hz: every vehicle signal is constant, so nothing can be
// correlated and no delay exists.
fs::path still_car_log() {
  const fs::path p = fs::path(testing::TempDir()) / "metrics_json_still_car.csv";
  std::ofstream out(p);
  out << "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y\n";
  for (int k = 0; k < 1000; ++k) out << 0.01 * k << ",0,0,9.81,0,0,0,0,0\n";
  return p;
}

TEST(MetricsJson, AStillCarHasNoDelayAndNoCorrelation) {
  const fs::path out = fresh_dir("mpcue_metrics_json_", "still");
  const auto o = run("run --no-plots --input " + still_car_log().string() +
                     " --algorithm washout --preprocess baseline --quiet --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json j = read_json(out / "metrics.json");
  for (const char* c : kChannels) {
    const nlohmann::json& ch = j.at("channels").at(c);
    for (const char* key : {"correlation", "delay_s", "reference_correlation", "reference_delay_s"})
      EXPECT_TRUE(ch.at(key).is_null()) << c << "." << key << " = " << ch.at(key);
    EXPECT_EQ(ch.at("delay_found"), false) << c;
    EXPECT_EQ(ch.at("reference_delay_found"), false) << c;
    // The errors are measured: the platform stays at rest as the car does.
    EXPECT_NEAR(ch.at("rmse").get<double>(), 0.0, 1e-9) << c;
  }
  // No oversteer at all: its correlations are undefined too.
  EXPECT_EQ(j.at("oversteer").at("events"), 0);
  EXPECT_TRUE(j.at("oversteer").at("platform_fy_vs_direct_lateral_correlation").is_null());
  EXPECT_TRUE(j.at("oversteer").at("platform_yaw_rate_vs_side_slip_rate_correlation").is_null());
}

// On the recorded TORCS lap some channels peak at the edge of the searched lags: those must read
// "not found", and every delay reported as found lies strictly inside the search.
TEST(MetricsJson, TheTorcsLapReportsNoSearchBoundAsADelay) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  const fs::path out = fresh_dir("mpcue_metrics_json_", "torcs");
  const auto o = run("run --no-plots --input " + log.string() +
                     " --algorithm washout --preprocess baseline --quiet --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json j = read_json(out / "metrics.json");
  const double max_delay = 1.0;  // [evaluation] max_delay_s, default
  const double dt = j.at("sample_time_s").get<double>();
  for (const char* c : kChannels) {
    const nlohmann::json& ch = j.at("channels").at(c);
    for (const std::string prefix : {"", "reference_"}) {
      const nlohmann::json& found = ch.at(prefix + "delay_found");
      const nlohmann::json& delay = ch.at(prefix + "delay_s");
      ASSERT_TRUE(found.is_boolean()) << c << " " << prefix;
      if (found.get<bool>()) {
        ASSERT_TRUE(delay.is_number()) << c << " " << prefix << delay;
        EXPECT_LT(std::abs(delay.get<double>()), max_delay - 0.5 * dt) << c << " " << prefix;
      } else {
        EXPECT_TRUE(delay.is_null()) << c << " " << prefix << delay;
      }
    }
  }
}

// Every key metrics.json holds, as a dotted path with the per-channel, per-axis and per-leg names
// replaced by the placeholders the table of docs/outputs.md uses (C, A, leg_i; T for the bound's
// targets).
void flatten(const nlohmann::json& j, const std::string& path, std::set<std::string>& keys) {
  static const std::regex channel("^(f_[xyz]|omega_[xyz])$"), axis("^(x|y|z|roll|pitch|yaw)$"),
      leg("^leg_[1-6]$");
  if (!j.is_object()) {
    keys.insert(path);
    return;
  }
  for (const auto& [name, value] : j.items()) {
    std::string key = name;
    if ((path == "channels" || path == "bound.T") && std::regex_match(key, channel)) key = "C";
    if (path == "bound" && (key == "tracking" || key == "fidelity")) key = "T";
    if (std::regex_match(key, axis)) key = "A";
    if (std::regex_match(key, leg)) key = "leg_i";
    flatten(value, path.empty() ? key : path + "." + key, keys);
  }
}

// A hexapod run of the MPC writes every optional group (actuators, solver, bound): each key it
// writes is in the reference table of docs/outputs.md.
TEST(OutputsDoc, EveryMetricsKeyIsDocumented) {
  const fs::path out = fresh_dir("mpcue_metrics_json_", "keys");
  const auto o =
      run("run --no-plots --scenario step-steer --algorithm mpc --preprocess side-slip --bound "
          "--platform generic-hexapod --quiet --out " +
          out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  std::set<std::string> keys;
  flatten(read_json(out / "metrics.json"), "", keys);
  ASSERT_GT(keys.size(), 40u);
  // The documented keys: the backquoted names in the first cell of each table row.
  std::set<std::string> documented;
  std::ifstream in(fs::path(MPCUE_SOURCE_DIR) / "docs" / "outputs.md");
  const std::regex quoted("`([^`]+)`");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| ", 0) != 0) continue;
    const std::string cell = line.substr(0, line.find('|', 1));
    for (std::sregex_iterator m(cell.begin(), cell.end(), quoted), end; m != end; ++m)
      documented.insert((*m)[1].str());
  }
  for (const std::string& key : keys)
    EXPECT_TRUE(documented.count(key))
        << "metrics.json key `" << key << "` is not in the table of docs/outputs.md";
}

}  // namespace
