#pragma once
// `mpcue workspace`: a hexapod's reachable ranges and boxes, printed, as workspace.json, and its
// reachable set in the surge-pitch and sway-roll planes as CSV (drawn by mpcue.report, Python;
// docs/platform.md, "Workspace").

#include <filesystem>
#include <string>
#include <vector>

#include "mpcue/platform/platform_description.hpp"

namespace mpcue {

/// Computes the workspace of `platform` (which must have a hexapod), writes DIR/workspace.json
/// (with the Cartesian limits), DIR/workspace_surge_pitch.csv and DIR/workspace_sway_roll.csv
/// (the boundary of the reachable set, SI units), and returns the text to print.
/// `combination` (axis names, kAxisNames) adds the box reachable with those axes together.
/// Throws std::invalid_argument without a hexapod or for an unknown axis name, InputError if DIR
/// cannot be written.
std::string write_workspace_report(const PlatformDescription& platform,
                                   const std::filesystem::path& dir,
                                   const std::vector<std::string>& combination = {});

}  // namespace mpcue
