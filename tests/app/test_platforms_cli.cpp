// `mpcue platforms`: one line per preset with its kind and main travel, so that a rig operator
// can choose one without reading the sources. The numbers are checked against the presets
// themselves (whose values tests/platform checks against the literature).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "mpcue/platform/presets.hpp"

namespace {

using mpcue::cli_test::run;

// The line of `mpcue platforms` that starts with NAME (and a space), or "".
std::string line_of(const std::string& output, const std::string& name) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(name + " ", 0) == 0) return line;
  return "";
}

// "AXIS ±A" or "AXIS LO/HI" in the line: [lo, hi].
std::pair<double, double> travel(const std::string& line, const std::string& axis) {
  std::smatch m;
  const std::regex symmetric(" " + axis + " ±([0-9.]+) ");
  const std::regex asymmetric(" " + axis + " ([-+][0-9.]+)/([-+][0-9.]+) ");
  if (std::regex_search(line, m, symmetric)) return {-std::stod(m[1]), std::stod(m[1])};
  if (std::regex_search(line, m, asymmetric)) return {std::stod(m[1]), std::stod(m[2])};
  ADD_FAILURE() << "no travel of " << axis << " in: " << line;
  return {NAN, NAN};
}

TEST(PlatformsCli, OneLinePerPresetWithItsKindAndTravel) {
  const auto o = run("platforms");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const auto hexapods = mpcue::hexapod_preset_names();
  const auto names = mpcue::all_platform_preset_names();
  EXPECT_EQ(static_cast<std::size_t>(std::count(o.output.begin(), o.output.end(), '\n')),
            names.size())
      << o.output;
  for (const std::string& name : names) {
    const std::string line = line_of(o.output, name);
    ASSERT_FALSE(line.empty()) << name << " missing in:\n" << o.output;
    const bool hexapod = std::find(hexapods.begin(), hexapods.end(), name) != hexapods.end();
    EXPECT_NE(line.find(hexapod ? " hexapod " : " box "), std::string::npos) << line;
    const mpcue::PlatformLimits box = mpcue::platform_preset(name);
    for (int a = 0; a < mpcue::kAxes; ++a) {
      const auto& limits = box.axes[static_cast<std::size_t>(a)];
      const bool angle = a >= 3;
      const double scale = angle ? 180.0 / std::numbers::pi : 1.0;
      const double printed_to = angle ? 0.05 : 0.0005;  // deg to 1 decimal, m to mm
      const auto [lo, hi] = travel(line, mpcue::kAxisNames[static_cast<std::size_t>(a)]);
      EXPECT_NEAR(lo, limits.min_position * scale, printed_to + 1e-9) << name << " " << a;
      EXPECT_NEAR(hi, limits.max_position * scale, printed_to + 1e-9) << name << " " << a;
    }
    if (hexapod) {
      const mpcue::HexapodGeometry g = mpcue::hexapod_preset(name);
      std::smatch m;
      ASSERT_TRUE(std::regex_search(line, m, std::regex("legs ([0-9.]+)-([0-9.]+) m"))) << line;
      EXPECT_NEAR(std::stod(m[1]), g.actuators[0].min_length, 0.0005) << line;
      EXPECT_NEAR(std::stod(m[2]), g.actuators[0].max_length, 0.0005) << line;
    } else {
      EXPECT_EQ(line.find("legs"), std::string::npos) << line;
    }
  }
}

}  // namespace
