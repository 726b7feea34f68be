// The numbered examples (examples/README.md) run and print what physics says they should: the
// simulator loop's platform cues a left turn to the left inside the limits, and the hexapod's
// kinematics agree with the closed form of a pure heave. (03_udp_client: test_udp_client.cpp.)
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli_runner.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

#ifdef MPCUE_EXAMPLES_BIN_DIR
const std::string kExamples = MPCUE_EXAMPLES_BIN_DIR;
#else
const std::string kExamples;
#endif

#define REQUIRE_EXAMPLES() \
  if (kExamples.empty()) GTEST_SKIP() << "the examples are not built (MPCUE_BUILD_EXAMPLES=OFF)"

// The number after `label` in `text` (NaN if absent).
double number_after(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + label.size()));
}

struct TraceRow {
  double t, car_f_y, car_r, sway, roll;
};

std::vector<TraceRow> trace(const std::string& output) {
  std::vector<TraceRow> rows;
  std::istringstream in(output);
  const std::regex row(R"(^\s*([-0-9.]+)\s+([-0-9.]+)\s+([-0-9.]+)\s+([-0-9.]+)\s+([-0-9.]+)\s*$)");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, row))
      rows.push_back(
          {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4]), std::stod(m[5])});
  }
  return rows;
}

TEST(Examples, SimulatorLoopCuesALeftTurnToTheLeftInsideTheLimits) {
  REQUIRE_EXAMPLES();
  for (const char* algorithm : {"mpc", "washout"}) {
    SCOPED_TRACE(algorithm);
    const cli_test::Outcome o =
        cli_test::run_shell(kExamples + "/01_simulator_loop " + std::string(algorithm));
    ASSERT_EQ(o.exit_code, 0) << o.output;
    EXPECT_EQ(number_after(o.output, "ticks: "), 1000.0) << o.output;  // 10 s at 100 Hz
    EXPECT_EQ(number_after(o.output, "commands inside the limits: "), 1000.0) << o.output;
    EXPECT_EQ(number_after(o.output, "limit hits: "), 0.0) << o.output;
    // A left turn (f_y > 0): tilt coordination rolls the platform so that gravity gives f_y > 0,
    // which is a positive roll (body f_y = g sin(roll)).
    EXPECT_GT(number_after(o.output, "peak roll in the left turn: "), 0.005) << o.output;
    const std::vector<TraceRow> rows = trace(o.output);
    ASSERT_EQ(rows.size(), 20U) << o.output;  // every 0.5 s
    for (const TraceRow& r : rows) {
      EXPECT_NEAR(r.car_f_y, 20.0 * r.car_r, 1e-9) << r.t;  // steady turn: f_y = v r
      if (r.t < 2.0) {  // straight, at rest in the platform: no cue without motion
        EXPECT_EQ(r.sway, 0.0) << r.t;
        EXPECT_EQ(r.roll, 0.0) << r.t;
      }
      // Half a second into the turn: onset cue to the left (sway and roll > 0); after it, the
      // opposite onset (the force drops back to zero: a cue to the right).
      if (std::abs(r.t - 2.5) < 1e-9) {
        EXPECT_GT(r.sway, 0.0);
        EXPECT_GT(r.roll, 0.0);
      }
      if (std::abs(r.t - 6.5) < 1e-9) {
        EXPECT_LT(r.sway, 0.0);
        EXPECT_LT(r.roll, 0.0);
      }
    }
    // Four seconds of straight road after the turn: washed back near neutral (20 % of the box).
    // The default 3 s horizon sees no need to hurry back, and the default linear guess, whose
    // vehicle signals wash out over 10 s, still expects a little of the turn's end: 16.8 %
    // (with the decay guess 10.7 %, with a 1 s horizon 9 %).
    EXPECT_LT(number_after(o.output, "largest offset from neutral at the end: "), 0.05) << o.output;
  }
}

TEST(Examples, HexapodKinematicsRoundTripsAndMatchesAPureHeave) {
  REQUIRE_EXAMPLES();
  for (const char* preset : {"generic-hexapod", "dim-hexapod"}) {
    SCOPED_TRACE(preset);
    const cli_test::Outcome o =
        cli_test::run_shell(kExamples + "/02_hexapod_kinematics " + std::string(preset));
    ASSERT_EQ(o.exit_code, 0) << o.output;
    EXPECT_EQ(o.output.find("NOT converged"), std::string::npos) << o.output;
    EXPECT_LT(number_after(o.output, "worst round-trip pose error: "), 1e-9) << o.output;
    // Pure heave dz, platform level, from the preset's joints alone: leg i spans s_i
    // horizontally (platform joint u_i above base joint b_i, both in frames parallel at
    // neutral) and v_i + dz vertically, v_i = h + u_i.z - b_i.z: L_i = sqrt(s_i^2 + (v_i + dz)^2)
    // and, at neutral, dL_i/dz = v_i / L_i.
    const HexapodGeometry g = hexapod_preset(preset);
    const auto legs_of = [&](const std::string& pattern) {
      std::smatch m;
      std::vector<double> values;
      if (!std::regex_search(o.output, m, std::regex(pattern))) return values;
      std::istringstream in(m[1].str());
      for (double v; in >> v;) values.push_back(v);
      return values;
    };
    const std::vector<double> neutral = legs_of(R"(neutral legs ([0-9. ]+) m)");
    const std::vector<double> heaved =
        legs_of(R"(\+0\.08 \+0\.00 \+0\.00 \+0\.00\] -> legs ([0-9. ]+) ->)");
    const std::vector<double> rates = legs_of(R"(leg rates ([0-9. ]+) m/s)");
    ASSERT_EQ(neutral.size(), 6U) << o.output;
    ASSERT_EQ(heaved.size(), 6U) << o.output;
    ASSERT_EQ(rates.size(), 6U) << o.output;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d& b = g.base_joints[static_cast<std::size_t>(i)];
      const Eigen::Vector3d& u = g.platform_joints[static_cast<std::size_t>(i)];
      const double s = std::hypot(u.x() - b.x(), u.y() - b.y());
      const double v = g.neutral_height + u.z() - b.z();
      const double l0 = std::hypot(s, v);
      EXPECT_NEAR(neutral[i], l0, 1e-4) << "leg " << i + 1;
      EXPECT_NEAR(heaved[i], std::hypot(s, v + 0.08), 1e-4) << "leg " << i + 1;
      EXPECT_NEAR(rates[i], 0.1 * v / l0, 1e-4) << "leg " << i + 1;
    }
  }
}

}  // namespace
}  // namespace mpcue
