#pragma once
// The laps of a drive, from the vehicle's positions: for measuring cue quality per lap (a track
// preview only knows the future from the second lap on, docs/bound.md "Per lap").
//
// The rule is the lap memory's own (cueing/track_preview.hpp): a lap starts where the drive's
// first position is, heading the way the vehicle first moved, and closes when the vehicle, having
// driven at least min_lap_length since that lap began, crosses the start point's normal within
// close_radius of it, heading the same way. In the ground plane (x, y).
//
// Offline code: allocates.

#include <cstddef>
#include <span>
#include <vector>

#include "mpcue/types.hpp"

namespace mpcue {

struct LapSplitSettings {
  double close_radius = 25.0;     ///< m from the start point within which a lap closes
  double min_lap_length = 400.0;  ///< m driven in a lap before it can close
};

/// One lap: ticks [first, end) of the drive.
struct Lap {
  std::size_t first = 0;
  std::size_t end = 0;
  bool closed = false;  ///< ended by crossing the start (the last lap: the drive ended first)
  double length = 0.0;  ///< m driven in it (between its positions, in the ground plane)
};

/// The laps of a drive. Samples without a (finite) position neither start nor close a lap and add
/// no distance; a drive with no position at all is one lap, not closed. Throws
/// std::invalid_argument on settings that are not positive and finite.
[[nodiscard]] std::vector<Lap> split_laps(std::span<const VehicleSample> samples,
                                          const LapSplitSettings& settings = {});

}  // namespace mpcue
