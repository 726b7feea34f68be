// The reachable set: closed-form heave limits, legs exactly at their strokes at the ends of the
// ranges, the DiM-like preset against the literature's excursions, boxes inside the set.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mpcue/platform/presets.hpp"
#include "mpcue/platform/workspace.hpp"

namespace mpcue {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Distance of the pose's legs from the nearest stroke end (negative outside).
double stroke_margin(const HexapodKinematics& h, const PoseVector& q) {
  const LegVector L = h.leg_lengths(q);
  double m = INFINITY;
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& a = h.geometry().actuators[i];
    m = std::min({m, L[i] - a.min_length, a.max_length - L[i]});
  }
  return m;
}

TEST(Workspace, HeaveRangeIsTheClosedForm) {
  for (const std::string& name : hexapod_preset_names()) {
    const HexapodKinematics h(hexapod_preset(name));
    const HexapodGeometry& g = h.geometry();
    const Eigen::Vector3d d = g.platform_joints[0] - g.base_joints[0];
    const double horizontal2 = d.head<2>().squaredNorm();
    const double top =
        std::sqrt(std::pow(g.actuators[0].max_length, 2) - horizontal2) - g.neutral_height - d.z();
    const double bottom =
        std::sqrt(std::pow(g.actuators[0].min_length, 2) - horizontal2) - g.neutral_height - d.z();
    const WorkspaceRanges r = single_axis_ranges(h);
    EXPECT_NEAR(r[2].max, top, 1e-8) << name;
    EXPECT_NEAR(r[2].min, bottom, 1e-8) << name;
  }
}

TEST(Workspace, EveryRangeEndsWithALegAtItsStroke) {
  for (const std::string& name : hexapod_preset_names()) {
    const HexapodKinematics h(hexapod_preset(name));
    const WorkspaceRanges r = single_axis_ranges(h);
    for (int k = 0; k < kAxes; ++k) {
      for (double end : {r[k].min, r[k].max}) {
        PoseVector q = PoseVector::Zero();
        q[k] = end;
        EXPECT_TRUE(reachable(h, q));
        EXPECT_NEAR(stroke_margin(h, q), 0.0, 1e-8) << name << " " << k;
        q[k] = end * (1 + 1e-6);
        EXPECT_FALSE(reachable(h, q)) << name << " " << k;
      }
    }
  }
}

TEST(Workspace, DimHexapodApproximatesTheLiteratureExcursions) {
  // docs/literature.md §7 (MATMPC examples/DiM.m): the fitted geometry within 4 % per end.
  const WorkspaceRanges r = single_axis_ranges(HexapodKinematics(dim_hexapod_geometry()));
  const std::array<AxisRange, kAxes> literature{{{-0.260, 0.257},
                                                 {-0.232, 0.232},
                                                 {-0.236, 0.211},
                                                 {-17.6 * kDeg, 17.6 * kDeg},
                                                 {-20.1 * kDeg, 17.8 * kDeg},
                                                 {-19.1 * kDeg, 19.1 * kDeg}}};
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_NEAR(r[k].min / literature[k].min, 1.0, 0.04) << kAxisNames[k];
    EXPECT_NEAR(r[k].max / literature[k].max, 1.0, 0.04) << kAxisNames[k];
  }
}

TEST(Workspace, BoxesInsideTheReachableSet) {
  for (const std::string& name : hexapod_preset_names()) {
    const HexapodKinematics h(hexapod_preset(name));
    const WorkspaceRanges r = single_axis_ranges(h);
    for (int k = 0; k < kAxes; ++k) {
      std::array<bool, kAxes> one{};
      one[k] = true;
      EXPECT_NEAR(box_scale(h, r, one), 1.0, 1e-6);
    }
    std::array<bool, kAxes> all{};
    all.fill(true);
    const double s = box_scale(h, r, all, 3);
    EXPECT_GT(s, 0.1);
    EXPECT_LT(s, 1.0);
    // Every corner of the scaled box is reachable; some corner of a 1 % larger one is not.
    int outside = 0;
    for (int corner = 0; corner < 64; ++corner) {
      PoseVector in, out;
      for (int k = 0; k < kAxes; ++k) {
        const double v = (corner >> k) & 1 ? r[k].max : r[k].min;
        in[k] = s * v;
        out[k] = 1.01 * s * v;
      }
      EXPECT_TRUE(reachable(h, in)) << name << " " << corner;
      if (!reachable(h, out)) ++outside;
    }
    EXPECT_GT(outside, 0) << name;
  }
}

TEST(Workspace, PairBoundaryContainsTheSingleAxisRanges) {
  const HexapodKinematics h(generic_hexapod_geometry());
  const WorkspaceRanges r = single_axis_ranges(h);
  const PairBoundary p = pair_boundary(h, Axis::kSurge, Axis::kPitch, 41);
  ASSERT_EQ(p.across_values.size(), 41u);
  // The middle sample is pitch 0 only if the range is symmetric; find the sample nearest 0.
  std::size_t zero = 0;
  for (std::size_t i = 0; i < p.across_values.size(); ++i)
    if (std::abs(p.across_values[i]) < std::abs(p.across_values[zero])) zero = i;
  PoseVector q = PoseVector::Zero();
  q[4] = p.across_values[zero];
  for (std::size_t i = 0; i < p.across_values.size(); ++i) {
    if (!std::isfinite(p.along_max[i])) continue;
    PoseVector e = PoseVector::Zero();
    e[4] = p.across_values[i];
    e[0] = p.along_max[i];
    EXPECT_NEAR(stroke_margin(h, e), 0.0, 1e-6);
  }
  EXPECT_GT(p.along_max[zero], 0.5 * r[0].max);
}

TEST(Workspace, GenericHexapodBoxIsNinetyPercentOfItsRanges) {
  const WorkspaceRanges r = single_axis_ranges(HexapodKinematics(generic_hexapod_geometry()));
  const PlatformLimits l = generic_hexapod_limits();
  for (int k = 0; k < kAxes; ++k) {
    EXPECT_NEAR(l.axes[k].min_position, 0.9 * r[k].min, 1e-9);
    EXPECT_NEAR(l.axes[k].max_position, 0.9 * r[k].max, 1e-9);
  }
}

}  // namespace
}  // namespace mpcue
