#include "mpcue/evaluation/laps.hpp"

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace mpcue {

std::vector<Lap> split_laps(std::span<const VehicleSample> samples,
                            const LapSplitSettings& settings) {
  for (double v : {settings.close_radius, settings.min_lap_length})
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument("laps: close_radius and min_lap_length must be > 0 and finite");
  std::vector<Lap> laps{{0, samples.size(), false, 0.0}};
  std::optional<Eigen::Vector2d> start, last;
  // The heading the lap starts with: from the start to the first position a metre away (the
  // memory's first segment is one 0.5 m spacing; a metre keeps a standing start's jitter out).
  std::optional<Eigen::Vector2d> along;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    // A non-finite position (a log's gap, as read) is no position: it would poison the distance.
    if (!samples[k].has_position || !samples[k].position.head<2>().allFinite()) continue;
    const Eigen::Vector2d p = samples[k].position.head<2>();
    if (!start) {
      start = last = p;
      continue;
    }
    const Eigen::Vector2d moved = p - *last;
    laps.back().length += moved.norm();
    last = p;
    if (!along) {
      if ((p - *start).norm() >= 1.0) along = (p - *start).normalized();
      continue;
    }
    if (laps.back().length >= settings.min_lap_length &&
        (p - *start).norm() <= settings.close_radius && along->dot(p - *start) >= 0.0 &&
        along->dot(moved) > 0.0) {
      laps.back().end = k;
      laps.back().closed = true;
      // The step that crossed the start belongs to the lap it closed.
      laps.push_back({k, samples.size(), false, 0.0});
    }
  }
  return laps;
}

}  // namespace mpcue
