// Logs onto the control grid (issue 9, items 3, 5, 11): time stamps that go backwards, long
// gaps and too-short logs are refused with the line and the times; repeated stamps are merged
// and counted; a required channel that is mostly NaN refuses the log; a log faster than the
// control rate is anti-alias filtered offline as the server does live, and a log at the control
// rate is kept bit for bit.
#include "mpcue/run/drive.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "app/cli_runner.hpp"
#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/run/offline_run.hpp"

namespace mpcue {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kHeader = "t,f_x,f_y,f_z,omega_x,omega_y,omega_z,v_x,v_y\n";

// A log file with these time stamps (a car at 10 m/s, at rest otherwise); its path.
std::string write_log(const std::string& name, const std::vector<double>& times,
                      const std::string& preamble = "") {
  const auto dir = std::filesystem::temp_directory_path() / "mpcue_drive_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream out(path);
  out << preamble << kHeader;
  for (double t : times) out << fmt::format("{},0,0,9.81,0,0,0,10,0\n", t);
  return path;
}

// n time stamps 10 ms apart from `first` hundredths of a second (exact decimals in the file).
std::vector<double> steps(double first, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back((first + i) / 100.0);
  return t;
}

std::string error_of(const std::string& path, double max_gap = kDefaultMaxGap) {
  try {
    (void)load_log_drive(path, 0.01, max_gap);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(DriveTimeStamps, BackwardsTimeIsRefusedWithBothLines) {
  std::vector<double> t = steps(0, 30);  // lines 3..32 (a comment, then the header)
  t.push_back(0.1);                      // line 33 goes back to 0.1 s
  const std::string path = write_log("back.csv", t, "# backwards\n");
  EXPECT_EQ(error_of(path), path +
                                ":33: time goes backwards, t = 0.1 s after t = 0.29 s on line 32 "
                                "(time stamps must not decrease)");
}

TEST(DriveTimeStamps, AGapLongerThanMaxGapIsRefusedAndNeverAllocatedFor) {
  for (const double gap : {1000.0, 1e7}) {
    std::vector<double> t = steps(0, 10);
    for (double s : steps(9 + 100 * gap, 10)) t.push_back(s);
    const std::string path = write_log("gap.csv", t);
    EXPECT_EQ(error_of(path), fmt::format("{}:12: time jumps {:.6g} s, from t = 0.09 s on line "
                                          "11 to t = {} s: longer than [input] max_gap = 1 s",
                                          path, gap, t[10]));
  }
  // Up to max_gap the gap is bridged by interpolation; the limit is configurable.
  std::vector<double> t = steps(0, 10);
  for (double s : steps(209, 10)) t.push_back(s);
  const std::string path = write_log("gap2.csv", t);
  EXPECT_NE(error_of(path, 1.0), "no error");
  const Drive d = load_log_drive(path, 0.01, 3.0);
  EXPECT_EQ(d.samples.size(), 219u);
}

TEST(DriveTimeStamps, TooShortALogNamesTheMinimum) {
  const std::string path = write_log("short.csv", {0.0, 0.001, 0.002});
  EXPECT_EQ(error_of(path), path +
                                ": 3 sample(s) with increasing finite time, spanning 0.002 s; at "
                                "least one control period (0.01 s) is needed");
  EXPECT_EQ(error_of(write_log("one.csv", {5.0})).find("1 sample(s)") != std::string::npos, true);
}

TEST(DriveTimeStamps, RepeatedStampsAreMergedKeepingTheLastAndCounted) {
  std::vector<VehicleSample> samples(5);
  const double t[] = {0.0, 0.0, 0.0, 0.01, 0.02};
  for (int i = 0; i < 5; ++i) samples[i].t = t[i], samples[i].velocity.x() = i;
  samples.insert(samples.begin() + 4, VehicleSample{});
  samples[4].t = std::nan("");
  const Drive d = make_drive("x", samples, 0.01);
  EXPECT_EQ(d.repeated_time_samples, 2u);
  EXPECT_EQ(d.non_finite_time_samples, 1u);
  EXPECT_EQ(d.dropped_samples, 3u);
  ASSERT_EQ(d.samples.size(), 3u);
  EXPECT_EQ(d.samples[0].velocity.x(), 2.0);  // the last of the three at t = 0
}

TEST(DriveChannels, AnEntirelyNanRequiredChannelIsRefusedAFewAreReported) {
  const auto dir = std::filesystem::temp_directory_path() / "mpcue_drive_test";
  std::filesystem::create_directories(dir);
  const std::string all = (dir / "nan.csv").string(), few = (dir / "few.csv").string();
  std::ofstream a(all), f(few);
  a << kHeader;
  f << kHeader;
  for (int i = 0; i < 100; ++i) {
    a << 0.01 * i << ",0,nan,9.81,0,0,0.1,10,0\n";
    f << 0.01 * i << ",0," << (i % 10 == 0 ? "nan" : "1") << ",9.81,0,0,0.1,10,0\n";
  }
  a.close();
  f.close();
  EXPECT_EQ(error_of(all), all +
                               ": required column 'f_y' has 100 non-finite values in 100 rows "
                               "(more than half); refusing the log");
  const Drive d = load_log_drive(few, 0.01);
  ASSERT_EQ(d.non_finite_columns.size(), 1u);
  EXPECT_EQ(d.non_finite_columns[0].name, "f_y");
  EXPECT_EQ(d.non_finite_columns[0].count, 10u);
}

TEST(DriveChannels, TheRunSaysWhichColumnHadHowManyValuesReplaced) {
  const auto dir = cli_test::fresh_dir("mpcue_drive_test", "replaced");
  std::filesystem::create_directories(dir);
  const std::string log = (dir / "few.csv").string();
  {
    std::ofstream f(log);
    f << kHeader;
    for (int i = 0; i < 200; ++i)
      f << 0.01 * i << ",0," << (i % 10 == 0 ? "nan" : "1") << ",9.81,0,0,"
        << (i == 7 ? "inf" : "0.1") << ",10,0\n";
  }
  const cli_test::Outcome o =
      cli_test::run("run --no-plots --input " + log +
                    " --algorithm washout --preprocess baseline --out " + (dir / "out").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("mpcue: warning: " + log +
                          ": column 'f_y' has 20 non-finite values of 200, replaced by the last "
                          "finite value\n"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("column 'omega_z' has 1 non-finite values of 200"), std::string::npos);
  const nlohmann::json m = cli_test::read_json(dir / "out" / "metrics.json");
  EXPECT_EQ(m["input"]["non_finite_in_log"]["f_y"], 20);
  EXPECT_EQ(m["input"]["non_finite_in_log"]["omega_z"], 1);
  EXPECT_EQ(m["input"]["non_finite_in_log"].size(), 2u);
}

bool same_bits(const VehicleSample& a, const VehicleSample& b) {
  const auto same = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return std::memcmp(x.data(), y.data(), sizeof(double) * 3) == 0;
  };
  return same(a.specific_force, b.specific_force) && same(a.angular_velocity, b.angular_velocity) &&
         same(a.velocity, b.velocity) && a.paused == b.paused;
}

// A 1 kHz log: a gentle `cue_hz` lateral cue of 1 m/s^2 and a 110 Hz, 3 m/s^2 heave vibration.
std::vector<VehicleSample> vibrating(double rate, double seconds, double cue_hz,
                                     double vibration = 3.0) {
  std::vector<VehicleSample> s;
  for (int i = 0; i < static_cast<int>(seconds * rate); ++i) {
    VehicleSample v;
    v.t = i / rate;
    v.velocity.x() = 20.0;
    v.specific_force.y() = std::sin(2 * kPi * cue_hz * v.t);
    v.specific_force.z() = kGravity + vibration * std::sin(2 * kPi * 110.0 * v.t);
    s.push_back(v);
  }
  return s;
}

TEST(DriveResampling, AtTheControlRateTheSamplesAreKeptBitForBit) {
  std::vector<VehicleSample> samples = vibrating(100.0, 3.0, 0.7);
  const Drive d = make_drive("x", samples, 0.01);
  EXPECT_FALSE(d.resampled);
  ASSERT_EQ(d.samples.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) EXPECT_TRUE(same_bits(d.samples[i], samples[i]));
}

TEST(DriveResampling, AHighRateLogIsAntiAliasFilteredNotPicked) {
  // The case: picking every tenth sample of a 110 Hz vibration logged at 1 kHz gives a
  // 10 Hz buzz of 3 / sqrt(2) = 2.1 m/s^2 rms.
  const Drive d = make_drive("x", vibrating(1000.0, 6.0, 2.0), 0.01);
  EXPECT_TRUE(d.decimated);
  ASSERT_EQ(d.samples.size(), 600u);
  double alias = 0.0, cue = 0.0, reference = 0.0;
  int n = 0;
  for (std::size_t k = 100; k < d.samples.size(); ++k, ++n) {
    const VehicleSample& s = d.samples[k];
    EXPECT_DOUBLE_EQ(s.t, 0.01 * static_cast<double>(k));
    alias += std::pow(s.specific_force.z() - kGravity, 2);
    // The in-band cue, delayed by the filter's T - dt = 9 ms (linear phase).
    const double expected = std::sin(2 * kPi * 2.0 * (s.t - 0.009));
    cue += std::pow(s.specific_force.y() - expected, 2);
    reference += expected * expected;
  }
  EXPECT_LT(std::sqrt(alias / n), 0.05);
  // The 2 Hz cue within 1 % (sinc^2 at 2 Hz: -0.13 %).
  EXPECT_LT(std::sqrt(cue / reference), 0.01);
}

TEST(DriveResampling, TheHeaveBuzzOfAHighRateLogIsGoneFromThePlatform) {
  // End to end: the platform's heave acceleration with and without the vibration in the log.
  RunSettings settings;
  settings.algorithm = "washout";
  settings.config = default_configuration();
  settings.platform = resolve_platform("generic-mid");
  const RunResult with = run_offline(make_drive("v", vibrating(1000.0, 4.0, 0.5), 0.01), settings);
  const RunResult without =
      run_offline(make_drive("q", vibrating(1000.0, 4.0, 0.5, 0.0), 0.01), settings);
  ASSERT_EQ(with.ticks.size(), without.ticks.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < with.ticks.size(); ++k)
    sum += std::pow(with.ticks[k].chain.command[Axis::kHeave].acceleration -
                        without.ticks[k].chain.command[Axis::kHeave].acceleration,
                    2);
  EXPECT_LT(std::sqrt(sum / static_cast<double>(with.ticks.size())), 0.05);
}

TEST(DriveConfiguration, MaxGapIsAKeyWithARange) {
  EXPECT_EQ(default_configuration().input.max_gap, kDefaultMaxGap);
  EXPECT_EQ(parse_configuration("[input]\nmax_gap = 5.0\n", "c.toml").input.max_gap, 5.0);
  for (const char* bad : {"[input]\nmax_gap = 0.001\n", "[input]\nmax_gap = 1e9\n"}) {
    try {
      (void)parse_configuration(bad, "c.toml");
      ADD_FAILURE() << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("[input] max_gap"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mpcue
