// The configuration: shipped defaults, TOML round trip, the shipped file, clear errors.
#include "mpcue/config/configuration.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Configuration, DefaultsAreTable1AndTheDesignsValues) {
  const RunConfiguration c = default_configuration();
  EXPECT_EQ(c.sample_time, 0.01);
  EXPECT_EQ(c.preprocessing.mode, PreprocessingMode::kSideSlip);
  EXPECT_EQ(c.preprocessing.k_direct_lateral, 0.5);
  EXPECT_EQ(c.preprocessing.centrifugal.gain, 0.5);
  EXPECT_EQ(c.preprocessing.centrifugal.high_pass_hz, 0.5);
  EXPECT_NEAR(c.washout.tilt.max_rate, 3.0 * std::numbers::pi / 180.0, 1e-9);  // 3 deg/s
  EXPECT_EQ(c.evaluation.vestibular_model, "telban-cardullo");
}

TEST(Configuration, TomlRoundTripsEveryParameter) {
  RunConfiguration c = default_configuration();
  c.sample_time = 0.005;
  c.preprocessing.mode = PreprocessingMode::kBaseline;
  c.preprocessing.lateral.gain = 0.37;
  c.washout.sway.omega_b = 0.123456789;
  c.evaluation.head_offset = {0.1, 0.35, 0.6};
  c.evaluation.vestibular_model = "reid-nahon";
  c.mpc.horizon_time = 0.77;
  c.mpc.prediction = ReferencePrediction::kOracle;
  c.mpc.lateral.perceived_force = 3.25;
  c.mpc.guess_lateral.velocity = 7.5;
  const std::string text = to_toml(c);
  const RunConfiguration back = parse_configuration(text, "roundtrip.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(back.sample_time, 0.005);
  EXPECT_EQ(back.preprocessing.mode, PreprocessingMode::kBaseline);
  EXPECT_EQ(back.washout.sway.omega_b, 0.123456789);
  EXPECT_EQ(back.evaluation.head_offset.y(), 0.35);
  EXPECT_EQ(back.mpc.horizon_time, 0.77);
  EXPECT_EQ(back.mpc.prediction, ReferencePrediction::kOracle);
  EXPECT_EQ(back.mpc.lateral.perceived_force, 3.25);
  EXPECT_EQ(back.mpc.guess_lateral.velocity, 7.5);
  EXPECT_EQ(back.mpc.lateral.velocity, MpcParameters{}.lateral.velocity);
}

TEST(Configuration, ShippedDefaultFileEqualsTheBuiltInDefaults) {
  // config/default.toml is what `mpcue config` prints; regenerate it with
  // `build/mpcue config --out config/default.toml` after changing a default.
  const std::string path = std::string(MPCUE_SOURCE_DIR) + "/config/default.toml";
  EXPECT_EQ(read(path), to_toml(default_configuration()));
  EXPECT_EQ(to_toml(load_configuration(path)), to_toml(default_configuration()));
}

TEST(Configuration, PartialFileKeepsOtherDefaults) {
  const RunConfiguration c = parse_configuration("[washout.sway]\nomega_n = 3.5\n", "partial.toml");
  EXPECT_EQ(c.washout.sway.omega_n, 3.5);
  EXPECT_EQ(c.washout.surge.omega_n, default_configuration().washout.surge.omega_n);
}

void expect_error(const std::string& text, const std::string& fragment) {
  try {
    (void)parse_configuration(text, "bad.toml");
    FAIL() << "no error for: " << text;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    EXPECT_EQ(what.rfind("bad.toml", 0), 0u) << what;
  }
}

TEST(Configuration, ErrorsNameTheFileAndTheKey) {
  expect_error("[washout.sway]\nomga_n = 1.0\n", "washout.sway.omga_n");
  expect_error("[washout.swa]\nomega_n = 1.0\n", "[washout.swa]");
  expect_error("[run]\nsample_time = \"fast\"\n", "[run] sample_time");
  expect_error("[run]\nsample_time = -1.0\n", "sample_time");
  expect_error("[preprocessing]\nmode = \"sideslip\"\n", "[preprocessing] mode");
  expect_error("[washout.tilt]\nmax_rate = 0.0\n", "max_rate");
  expect_error("[evaluation]\nhead_offset = [1, 2]\n", "head_offset");
  expect_error("[run\nsample_time = 1\n", "bad.toml:");
  expect_error("[mpc]\nmax_iterations = 1.5\n", "[mpc] max_iterations");
  expect_error("[mpc]\nprediction = \"crystal-ball\"\n", "[mpc] prediction");
  expect_error("[mpc]\nhorizon = 100\n", "horizon_time");
  expect_error("[mpc.guess.lateral]\nvelocity = -1.0\n", "[mpc.guess.lateral] velocity");
  expect_error("[mpc.guess.lateral]\nvelcity = 1.0\n", "mpc.guess.lateral.velcity");
}

TEST(Configuration, BlockTimesAreAListOfStageLengths) {
  // Non-uniform move blocking: read, written back, refused with the key named.
  const RunConfiguration c =
      parse_configuration("[mpc]\nblock_times = [0.01, 0.02, 0.05, 0.2]\n", "blocks.toml");
  EXPECT_EQ(c.mpc.block_times, (std::vector<double>{0.01, 0.02, 0.05, 0.2}));
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("\nblock_times = [0.01, 0.02, 0.05, 0.2]  #"), std::string::npos);
  EXPECT_EQ(parse_configuration(text, "back.toml").mpc.block_times, c.mpc.block_times);
  // The default list is written out and reads back; a file that gives the uniform horizon
  // (horizon_time or block_time) without the list gets uniform stages, with it the list.
  const std::string defaults = to_toml(default_configuration());
  EXPECT_NE(defaults.find("\nblock_times = [0.01, 0.02, 0.03, 0.04, 0.05,"), std::string::npos);
  EXPECT_EQ(parse_configuration(defaults, "defaults.toml").mpc.block_times,
            default_configuration().mpc.block_times);
  EXPECT_EQ(parse_configuration("", "empty.toml").mpc.block_times.size(), 20u);
  for (const char* uniform : {"[mpc]\nhorizon_time = 2.0\n", "[mpc]\nblock_time = 0.1\n"})
    EXPECT_TRUE(parse_configuration(uniform, "uniform.toml").mpc.block_times.empty()) << uniform;
  std::vector<std::string> warnings;
  EXPECT_EQ(parse_configuration("[mpc]\nhorizon_time = 2.0\nblock_times = [0.01, 0.02]\n",
                                "both.toml", std::nullopt, &warnings)
                .mpc.block_times,
            (std::vector<double>{0.01, 0.02}));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("both.toml: [mpc] horizon_time and block_time are not used"),
            std::string::npos)
      << warnings[0];
  warnings.clear();
  (void)parse_configuration(defaults, "defaults.toml", std::nullopt, &warnings);
  EXPECT_TRUE(warnings.empty());  // the shipped file gives all three, unchanged
  // With uniform stages the list is written commented out and reads back as not set.
  RunConfiguration uniform = default_configuration();
  uniform.mpc.block_times.clear();
  const std::string uniform_text = to_toml(uniform);
  EXPECT_NE(uniform_text.find("\n# block_times = []  #"), std::string::npos);
  EXPECT_TRUE(parse_configuration(uniform_text, "uniform.toml").mpc.block_times.empty());
  expect_error("[mpc]\nblock_times = []\n", "[mpc] block_times");
  expect_error("[mpc]\nblock_times = 0.05\n", "[mpc] block_times");
  expect_error("[mpc]\nblock_times = [0.05, \"x\"]\n", "[mpc] block_times");
  expect_error("[mpc]\nblock_times = [0.05]\n", "[mpc] block_times must list at least 2");
  expect_error("[mpc]\nblock_times = [0.05, -0.01]\n", "[mpc] block_times[1]");
  expect_error("[mpc]\nblock_times = [0.05, 0.001]\n", "half a control period");
}

TEST(PlatformFile, PresetsAndFilesRoundTrip) {
  const PlatformLimits preset = resolve_platform("generic-mid");
  const std::string path = testing::TempDir() + "/rig.toml";
  std::ofstream(path) << platform_to_toml(preset);
  const PlatformLimits back = resolve_platform(path);
  for (int a = 0; a < kAxes; ++a) {
    EXPECT_NEAR(back.axes[static_cast<std::size_t>(a)].max_position,
                preset.axes[static_cast<std::size_t>(a)].max_position, 1e-9);
    EXPECT_NEAR(back.axes[static_cast<std::size_t>(a)].max_acceleration,
                preset.axes[static_cast<std::size_t>(a)].max_acceleration, 1e-9);
  }
  EXPECT_THROW((void)resolve_platform("no-such-rig"), ConfigError);
  std::ofstream(path) << "name = \"x\"\n[x]\nmin_position = 0.1\nmax_position = 0.2\nmax_velocity "
                         "= 1\nmax_acceleration = 1\n";
  EXPECT_THROW((void)resolve_platform(path), ConfigError);  // missing axes, min > 0
}

}  // namespace
}  // namespace mpcue

namespace mpcue {
namespace {

TEST(Configuration, PreprocessingModeVehicleIsAcceptedAndAMisspeltModeRefused) {
  const RunConfiguration c =
      parse_configuration("[preprocessing]\nmode = \"vehicle\"\n", "ok.toml");
  EXPECT_EQ(c.preprocessing.mode, PreprocessingMode::kVehicle);
  EXPECT_EQ(parse_configuration(to_toml(c), "back.toml").preprocessing.mode,
            PreprocessingMode::kVehicle);
  expect_error("[preprocessing]\nmode = \"vehicles\"\n", "[preprocessing] mode");
  expect_error("[preprocessing]\nmode = \"unscaled\"\n", "\"vehicle\"");
  expect_error("[preprocessing]\nmode = 1\n", "[preprocessing] mode");
}

TEST(Configuration, ShippedTable1FilesGiveThePaperPresets) {
  const std::string dir = std::string(MPCUE_SOURCE_DIR) + "/config/";
  const RunConfiguration b = load_configuration(dir + "table1-baseline.toml");
  const PreprocessingParameters pb = PreprocessingParameters::baseline();
  EXPECT_EQ(b.preprocessing.mode, PreprocessingMode::kBaseline);
  EXPECT_EQ(b.preprocessing.lateral.gain, pb.lateral.gain);
  EXPECT_EQ(b.preprocessing.lateral.high_pass_hz, pb.lateral.high_pass_hz);
  EXPECT_EQ(b.preprocessing.yaw_rate.gain, pb.yaw_rate.gain);
  EXPECT_EQ(b.preprocessing.yaw_rate.high_pass_hz, pb.yaw_rate.high_pass_hz);
  const RunConfiguration s = load_configuration(dir + "table1-side-slip.toml");
  const PreprocessingParameters ps = PreprocessingParameters::side_slip();
  EXPECT_EQ(s.preprocessing.mode, PreprocessingMode::kSideSlip);
  EXPECT_EQ(s.preprocessing.k_direct_lateral, ps.k_direct_lateral);
  EXPECT_EQ(s.preprocessing.k_side_slip_rate, ps.k_side_slip_rate);
  EXPECT_EQ(s.preprocessing.centrifugal.gain, ps.centrifugal.gain);
  EXPECT_EQ(s.preprocessing.centrifugal.high_pass_hz, ps.centrifugal.high_pass_hz);
  EXPECT_EQ(s.preprocessing.course_rate.gain, ps.course_rate.gain);
  EXPECT_EQ(s.preprocessing.course_rate.high_pass_hz, ps.course_rate.high_pass_hz);
}

}  // namespace
}  // namespace mpcue

namespace mpcue {
namespace {

TEST(Configuration, EveryNumericKeyIsPrintedWithItsValidRange) {
  // `mpcue config` (to_toml) documents each number's valid range next to its default.
  std::istringstream text(to_toml(default_configuration()));
  int numeric = 0;
  for (std::string line; std::getline(text, line);) {
    if (line.empty() || line[0] == '#' || line[0] == '[') continue;
    const auto eq = line.find(" = ");
    ASSERT_NE(eq, std::string::npos) << line;
    if (line[eq + 3] == '"') continue;  // a name, not a number
    ++numeric;
    EXPECT_NE(line.find("; valid "), std::string::npos) << line;
  }
  EXPECT_GT(numeric, 100);
}

TEST(Configuration, ImplausibleValuesAreAcceptedWithOneWarningNamingTheKey) {
  std::vector<std::string> warnings;
  const RunConfiguration c =
      parse_configuration("[mpc.yaw]\nperceived_rate = 1e12\n", "w.toml", {}, &warnings);
  EXPECT_EQ(c.mpc.yaw.perceived_rate, 1e12);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("[mpc.yaw] perceived_rate"), std::string::npos) << warnings[0];
  EXPECT_EQ(warnings[0].find('\n'), std::string::npos);
  warnings.clear();
  (void)parse_configuration("[run]\nsample_time = 0.0002\n", "w.toml", {}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("[run] sample_time"), std::string::npos) << warnings[0];
  warnings.clear();
  (void)parse_configuration("", "defaults.toml", {}, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();  // the shipped defaults are plausible
}

TEST(Configuration, CutOffsAreCheckedAtTheControlPeriodTheyRunAt) {
  // Nyquist at 100 Hz is 50 Hz: a 40 Hz low-pass and a 40 Hz high-pass are legal there; at the
  // 50 Hz control rate of serve --rate 50 (Nyquist 25 Hz) both are refused, alike.
  const std::string lp = "[preprocessing.vertical]\nlow_pass_hz = 40.0\n";
  const std::string hp = "[preprocessing.yaw_rate]\nhigh_pass_hz = 40.0\n";
  std::vector<std::string> warnings;
  EXPECT_NO_THROW((void)parse_configuration(lp, "a.toml", {}, &warnings));
  EXPECT_NO_THROW((void)parse_configuration(hp, "a.toml", {}, &warnings));
  EXPECT_THROW((void)parse_configuration(lp, "a.toml", 0.02, &warnings), ConfigError);
  EXPECT_THROW((void)parse_configuration(hp, "a.toml", 0.02, &warnings), ConfigError);
  RunConfiguration c = default_configuration();
  c.preprocessing.longitudinal.low_pass_hz = 40.0;
  c.sample_time = 0.02;
  EXPECT_THROW(validate_configuration(c, "--rate", &warnings), ConfigError);
}

TEST(MpcStageLayout, HorizonAndBlockAreTimesRoundedToWholeControlPeriods) {
  MpcParameters p;  // 1 s horizon, 50 ms blocks
  p.block_times.clear();
  const MpcStageLayout at100 = mpc_stage_layout(p, 0.01);
  EXPECT_EQ(at100.block_periods, 5);  // today's 20 stages x 5 periods at 100 Hz
  EXPECT_EQ(at100.stages, 20);
  EXPECT_EQ(at100.horizon_periods, 100);
  const MpcStageLayout at1k = mpc_stage_layout(p, 0.001);
  EXPECT_EQ(at1k.block_periods, 50);
  EXPECT_EQ(at1k.stages, 20);
  const MpcStageLayout at333 = mpc_stage_layout(p, 0.003);  // 16.7 periods -> 17
  EXPECT_EQ(at333.block_periods, 17);
  EXPECT_EQ(at333.stages, 20);  // 20 x 51 ms = 1.02 s, the nearest to 1 s
  MpcParameters none = p;
  none.block_time = 0.0;  // no blocking: one period per stage
  EXPECT_EQ(mpc_stage_layout(none, 0.01).block_periods, 1);
  EXPECT_EQ(mpc_stage_layout(none, 0.01).stages, 100);
  MpcParameters one_stage = p;
  one_stage.block_time = 0.8;  // 1.25 stages: rounds to 1
  EXPECT_THROW((void)mpc_stage_layout(one_stage, 0.01), std::invalid_argument);
}

TEST(MpcCueing, WeightsThatBreakTheQpNameTheirSection) {
  // Past the configuration's range check (code that builds MpcParameters itself): the solver's
  // own words are replaced by the section whose weights broke it.
  MpcParameters p;
  p.lateral.perceived_force = 1e30;  // what broke the Riccati recursion
  try {
    MpcCueing mpc(p, platform_preset("generic-mid"), 0.01);
    FAIL() << "weights of 1e30 were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[mpc.lateral] weights"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mpcue
