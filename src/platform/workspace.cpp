#include "mpcue/platform/workspace.hpp"
#include "mpcue/signals/units.hpp"

#include <cmath>
#include <numbers>

namespace mpcue {
namespace {

// Distance along `direction` from `origin` to the first unreachable pose: a scan with `step`
// up to `reach`, then bisection. Returns `reach` if it never leaves.
double first_exit(const HexapodKinematics& h, const PoseVector& origin, const PoseVector& direction,
                  double step, double reach, double tolerance) {
  if (!reachable(h, origin)) return 0.0;
  double inside = 0.0;
  const int steps = static_cast<int>(std::floor(reach / step + 1e-9));
  for (int i = 1; i <= steps; ++i) {
    const double s = i * step;
    if (!reachable(h, origin + s * direction)) {
      double outside = s;
      while (outside - inside > tolerance) {
        const double mid = 0.5 * (inside + outside);
        (reachable(h, origin + mid * direction) ? inside : outside) = mid;
      }
      return inside;
    }
    inside = s;
  }
  return reach;
}

bool linear(int axis) { return axis < 3; }

}  // namespace

bool reachable(const HexapodKinematics& hexapod, const PoseVector& pose) noexcept {
  if (!pose.allFinite()) return false;
  const LegVector L = hexapod.leg_lengths(pose);
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& a = hexapod.geometry().actuators[i];
    if (!(L[i] >= a.min_length && L[i] <= a.max_length)) return false;
  }
  return true;
}

WorkspaceRanges single_axis_ranges(const HexapodKinematics& hexapod, double tolerance) {
  WorkspaceRanges r{};
  for (int k = 0; k < kAxes; ++k) {
    const double step = linear(k) ? 1e-3 : deg_to_rad(0.05);
    const double reach = linear(k) ? 2.0 : 0.5 * std::numbers::pi;
    PoseVector d = PoseVector::Zero();
    d[k] = 1.0;
    r[k].max = first_exit(hexapod, PoseVector::Zero(), d, step, reach, tolerance);
    r[k].min = -first_exit(hexapod, PoseVector::Zero(), -d, step, reach, tolerance);
  }
  return r;
}

double box_scale(const HexapodKinematics& hexapod, const WorkspaceRanges& box,
                 const std::array<bool, kAxes>& axes, int points, double tolerance) {
  std::vector<int> selected;
  for (int k = 0; k < kAxes; ++k)
    if (axes[k]) selected.push_back(k);
  if (points < 2) points = 2;
  const auto inside = [&](double s) {
    // Every grid point of the box: a mixed-radix counter over the selected axes.
    std::vector<int> idx(selected.size(), 0);
    for (;;) {
      PoseVector q = PoseVector::Zero();
      for (std::size_t j = 0; j < selected.size(); ++j) {
        const AxisRange& a = box[selected[j]];
        const double f = static_cast<double>(idx[j]) / (points - 1);
        q[selected[j]] = s * (a.min + f * (a.max - a.min));
      }
      if (!reachable(hexapod, q)) return false;
      std::size_t j = 0;
      while (j < idx.size() && ++idx[j] == points) idx[j++] = 0;
      if (j == idx.size()) return true;
    }
  };
  if (inside(1.0)) return 1.0;
  double lo = 0.0, hi = 1.0;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

PairBoundary pair_boundary(const HexapodKinematics& hexapod, Axis along, Axis across, int samples) {
  const WorkspaceRanges single = single_axis_ranges(hexapod, 1e-7);
  const int a = static_cast<int>(along), b = static_cast<int>(across);
  PairBoundary p;
  p.along = along;
  p.across = across;
  const double step = linear(a) ? 1e-3 : deg_to_rad(0.05);
  const double reach = linear(a) ? 2.0 : 0.5 * std::numbers::pi;
  PoseVector d = PoseVector::Zero();
  d[a] = 1.0;
  for (int i = 0; i < samples; ++i) {
    const double f = samples > 1 ? static_cast<double>(i) / (samples - 1) : 0.5;
    PoseVector origin = PoseVector::Zero();
    origin[b] = single[b].min + f * (single[b].max - single[b].min);
    p.across_values.push_back(origin[b]);
    if (!reachable(hexapod, origin)) {
      p.along_min.push_back(NAN);
      p.along_max.push_back(NAN);
      continue;
    }
    p.along_max.push_back(first_exit(hexapod, origin, d, step, reach, 1e-7));
    p.along_min.push_back(-first_exit(hexapod, origin, -d, step, reach, 1e-7));
  }
  return p;
}

}  // namespace mpcue
