// Presets against the numbers of docs/literature.md §7 (typed in degrees here, converted
// independently), validation and lookup error messages, contains().

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"

namespace mpcue {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string error_of(const PlatformLimits& l) {
  try {
    validate(l);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlatformPresets, DimHexapodMatchesMatmpcExcursions) {
  const PlatformLimits l = platform_preset("dim-hexapod");
  EXPECT_EQ(l.name, "dim-hexapod");
  const double lo[kAxes] = {-0.260, -0.232, -0.236, -17.6 * kDeg, -20.1 * kDeg, -19.1 * kDeg};
  const double hi[kAxes] = {0.257, 0.232, 0.211, 17.6 * kDeg, 17.8 * kDeg, 19.1 * kDeg};
  for (int i = 0; i < kAxes; ++i) {
    EXPECT_NEAR(l.axes[i].min_position, lo[i], 1e-12) << kAxisNames[i];
    EXPECT_NEAR(l.axes[i].max_position, hi[i], 1e-12) << kAxisNames[i];
  }
  EXPECT_NO_THROW(validate(l));
}

TEST(PlatformPresets, GenericMidInsideIndicativeRangesAndDimSized) {
  const PlatformLimits g = generic_mid_limits();
  const PlatformLimits d = dim_hexapod_limits();
  EXPECT_EQ(g.name, "generic-mid");
  EXPECT_NO_THROW(validate(g));
  // docs/literature.md §7, generic hexapod (indicative): surge/sway +-0.25-0.5 m, heave +-0.2-0.35
  // m, yaw +-20-30 deg. Roll/pitch are deliberately below the indicative +-20-30 deg (and the DiM's
  // single-axis +-17.6 deg) so that the box stays reachable with other axes displaced.
  const double lo_range[kAxes] = {0.25, 0.25, 0.20, 15 * kDeg, 15 * kDeg, 20 * kDeg};
  const double hi_range[kAxes] = {0.5, 0.5, 0.35, 20 * kDeg, 20 * kDeg, 30 * kDeg};
  for (int i = 0; i < kAxes; ++i) {
    for (double x : {g.axes[i].max_position, -g.axes[i].min_position}) {
      EXPECT_GE(x, lo_range[i] - 1e-12) << kAxisNames[i];
      EXPECT_LE(x, hi_range[i] + 1e-12) << kAxisNames[i];
    }
    // Same size class as the DiM hexapod stage: within 30 % of its excursions.
    EXPECT_NEAR(g.axes[i].max_position, d.axes[i].max_position, 0.3 * d.axes[i].max_position);
    EXPECT_NEAR(g.axes[i].min_position, d.axes[i].min_position, -0.3 * d.axes[i].min_position);
    const bool linear = i < 3;
    // docs/literature.md §7: 0.5-1 m/s, 30-40 deg/s, 0.6-1 g, 200-300 deg/s^2.
    if (linear) {
      EXPECT_GE(g.axes[i].max_velocity, 0.5);
      EXPECT_LE(g.axes[i].max_velocity, 1.0);
      EXPECT_GE(g.axes[i].max_acceleration, 0.6 * 9.81 - 1e-9);
      EXPECT_LE(g.axes[i].max_acceleration, 1.0 * 9.81);
    } else {
      EXPECT_GE(g.axes[i].max_velocity, 30 * kDeg - 1e-12);
      EXPECT_LE(g.axes[i].max_velocity, 40 * kDeg + 1e-12);
      EXPECT_GE(g.axes[i].max_acceleration, 200 * kDeg - 1e-12);
      EXPECT_LE(g.axes[i].max_acceleration, 300 * kDeg + 1e-12);
    }
    // Same dynamics for both presets.
    EXPECT_EQ(g.axes[i].max_velocity, d.axes[i].max_velocity);
    EXPECT_EQ(g.axes[i].max_acceleration, d.axes[i].max_acceleration);
  }
  EXPECT_NEAR(g[Axis::kSurge].max_position, 0.25, 1e-12);
  EXPECT_NEAR(g[Axis::kHeave].min_position, -0.20, 1e-12);
  EXPECT_NEAR(g[Axis::kPitch].max_position, 15 * kDeg, 1e-12);
  EXPECT_NEAR(g[Axis::kYaw].min_position, -20 * kDeg, 1e-12);
}

TEST(PlatformPresets, LookupByEveryListedName) {
  const auto names = platform_preset_names();
  ASSERT_EQ(names.size(), 2u);
  for (const auto& n : names) EXPECT_EQ(platform_preset(n).name, n);
}

TEST(PlatformPresets, UnknownNameListsKnownNames) {
  try {
    (void)platform_preset("stewart-xl");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("stewart-xl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("generic-mid"), std::string::npos) << msg;
    EXPECT_NE(msg.find("dim-hexapod"), std::string::npos) << msg;
  }
}

TEST(PlatformLimitsValidation, MessagesNameAxisAndField) {
  PlatformLimits l = generic_mid_limits();
  l.name = "rig";
  l[Axis::kPitch].min_position = 0.1;
  std::string m = error_of(l);
  EXPECT_NE(m.find("rig"), std::string::npos) << m;
  EXPECT_NE(m.find("pitch"), std::string::npos) << m;
  EXPECT_NE(m.find("min_position"), std::string::npos) << m;

  l = generic_mid_limits();
  l[Axis::kSway].max_position = 0.0;  // neutral on the boundary is not inside
  m = error_of(l);
  EXPECT_NE(m.find("y"), std::string::npos) << m;
  EXPECT_NE(m.find("max_position"), std::string::npos) << m;

  l = generic_mid_limits();
  l[Axis::kHeave].max_velocity = -1.0;
  m = error_of(l);
  EXPECT_NE(m.find("max_velocity"), std::string::npos) << m;

  l = generic_mid_limits();
  l[Axis::kYaw].max_acceleration = 0.0;
  m = error_of(l);
  EXPECT_NE(m.find("yaw"), std::string::npos) << m;
  EXPECT_NE(m.find("max_acceleration"), std::string::npos) << m;

  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    l = generic_mid_limits();
    l[Axis::kRoll].max_velocity = bad;
    m = error_of(l);
    EXPECT_NE(m.find("finite"), std::string::npos) << m;
    l = generic_mid_limits();
    l[Axis::kRoll].min_position = -bad;
    EXPECT_FALSE(error_of(l).empty());
  }
}

TEST(PlatformLimitsContains, BoundariesToleranceAndNonFinite) {
  const PlatformLimits l = generic_mid_limits();
  PlatformCommand c;
  EXPECT_TRUE(contains(l, c));
  for (int i = 0; i < kAxes; ++i) {
    const AxisLimits& a = l.axes[i];
    for (AxisState s : {AxisState{a.max_position, a.max_velocity, a.max_acceleration},
                        AxisState{a.min_position, -a.max_velocity, -a.max_acceleration}}) {
      c = PlatformCommand{};
      c.axes[i] = s;
      EXPECT_TRUE(contains(l, c)) << kAxisNames[i];  // the boundary is inside
    }
    for (int field = 0; field < 3; ++field) {
      c = PlatformCommand{};
      double* f[3] = {&c.axes[i].position, &c.axes[i].velocity, &c.axes[i].acceleration};
      const double lim[3] = {a.max_position, a.max_velocity, a.max_acceleration};
      *f[field] = lim[field] + 1e-6;
      EXPECT_FALSE(contains(l, c)) << kAxisNames[i] << " field " << field;
      EXPECT_TRUE(contains(l, c, 2e-6)) << kAxisNames[i] << " field " << field;
      *f[field] = -lim[field] - 1e-6;
      if (field == 0) *f[field] = a.min_position - 1e-6;
      EXPECT_FALSE(contains(l, c)) << kAxisNames[i] << " field " << field;
      *f[field] = std::numeric_limits<double>::quiet_NaN();
      EXPECT_FALSE(contains(l, c, 1e9)) << kAxisNames[i] << " field " << field;
      *f[field] = std::numeric_limits<double>::infinity();
      EXPECT_FALSE(contains(l, c, 1e9)) << kAxisNames[i] << " field " << field;
    }
  }
}

}  // namespace
}  // namespace mpcue
