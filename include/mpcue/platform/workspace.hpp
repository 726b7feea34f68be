#pragma once
// The reachable set of a hexapod (every leg inside its stroke) and axis-aligned boxes inside
// it, so that a cueing algorithm's Cartesian limits can be derived from the real geometry
// (docs/platform.md, "Workspace"). Set-up and tool code: allocates, not for the tick.

#include <array>
#include <vector>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

struct AxisRange {
  double min = 0.0;
  double max = 0.0;
};
using WorkspaceRanges = std::array<AxisRange, kAxes>;

/// Every leg of the pose within [min_length, max_length] (and the pose finite). Real-time safe.
[[nodiscard]] bool reachable(const HexapodKinematics& hexapod, const PoseVector& pose) noexcept;

/// Per axis, the interval around neutral reachable moving that axis alone: from neutral outwards
/// to the first pose with a leg at its stroke (steps of 1 mm / 0.05 deg, then bisection to
/// `tolerance`). Searched up to 2 m and 90 deg.
[[nodiscard]] WorkspaceRanges single_axis_ranges(const HexapodKinematics& hexapod,
                                                 double tolerance = 1e-9);

/// The largest s in [0, 1] such that the box of the `axes` selected, [s min_k, s max_k] each
/// (the other axes at neutral), lies in the reachable set, checked on a grid of `points` values
/// per selected axis, corners included (bisection on s to `tolerance`). With one axis selected
/// and `box` = single_axis_ranges() the answer is 1.
[[nodiscard]] double box_scale(const HexapodKinematics& hexapod, const WorkspaceRanges& box,
                               const std::array<bool, kAxes>& axes, int points = 5,
                               double tolerance = 1e-6);

/// The reachable set in the plane of two axes (the others at neutral): for `samples` values of
/// axis `across` over its single-axis range, the interval of axis `along` reachable from 0
/// (NaN where none). For plots such as surge-pitch.
struct PairBoundary {
  Axis along = Axis::kSurge, across = Axis::kPitch;
  std::vector<double> across_values, along_min, along_max;
};
[[nodiscard]] PairBoundary pair_boundary(const HexapodKinematics& hexapod, Axis along, Axis across,
                                         int samples = 201);

}  // namespace mpcue
