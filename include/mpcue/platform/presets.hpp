#pragma once
// Named platform limit presets (Cartesian box, velocities, accelerations; SI, rad).
// Sources and rationale: docs/platform.md.

#include <string>
#include <string_view>
#include <vector>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/limits.hpp"

namespace mpcue {

/// "generic-mid": a mid-size driving-simulator Stewart hexapod (docs/literature.md §7,
/// indicative ranges; the size of the DiM hexapod stage), roll/pitch kept to +-15 deg so that
/// the box stays reachable in combined motion.
[[nodiscard]] PlatformLimits generic_mid_limits();

/// "dim-hexapod": the single-axis excursions of the DiM hexapod stage modelled in MATMPC
/// examples/DiM.m (docs/literature.md §7), velocities and accelerations as generic-mid.
[[nodiscard]] PlatformLimits dim_hexapod_limits();

/// "generic-hexapod": the Cartesian box of generic_hexapod_geometry(), derived from it: 90 % of
/// its single-axis reachable ranges (docs/platform.md); velocities and accelerations as
/// generic-mid.
[[nodiscard]] PlatformLimits generic_hexapod_limits();

/// Cartesian limits derived from a hexapod's geometry, named after it: 90 % of its single-axis
/// reachable ranges, velocities and accelerations as generic-mid.
[[nodiscard]] PlatformLimits derived_cartesian_limits(const HexapodGeometry& geometry);

/// The Cartesian presets the cueing algorithms' tests run over: "generic-mid", "dim-hexapod".
[[nodiscard]] std::vector<std::string> platform_preset_names();
/// Every name platform_preset() accepts: the above and "generic-hexapod".
[[nodiscard]] std::vector<std::string> all_platform_preset_names();

/// Cartesian limits by name; throws std::invalid_argument listing the known names for an
/// unknown one.
[[nodiscard]] PlatformLimits platform_preset(std::string_view name);

/// "generic-hexapod": a mid-size 6-DOF hexapod chosen for mpcue (docs/platform.md): base joints
/// on a 1.0 m circle at 0/120/240 deg +- 10 deg, platform joints on a 0.6 m circle at
/// 60/180/300 deg -+ 10 deg (each leg to the nearer joint of the neighbouring pair), legs
/// 1.1-1.5 m (neutral 1.3 m), the head 0.6 m above the platform joints.
[[nodiscard]] HexapodGeometry generic_hexapod_geometry();
/// "dim-hexapod": a DiM-like hexapod with the MATMPC examples/DiM.m legs (1.045-1.375 m,
/// neutral 1.21 m) and joint circles fitted so that its single-axis excursions approximate
/// those of docs/literature.md §7 (docs/platform.md gives the fit and what it reaches).
[[nodiscard]] HexapodGeometry dim_hexapod_geometry();
/// Names with a hexapod geometry: "generic-hexapod", "dim-hexapod".
[[nodiscard]] std::vector<std::string> hexapod_preset_names();
/// Lookup by name; throws std::invalid_argument listing the hexapod presets for an unknown one.
[[nodiscard]] HexapodGeometry hexapod_preset(std::string_view name);

}  // namespace mpcue
