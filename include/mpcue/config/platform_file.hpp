#pragma once
// `--platform PRESET|FILE`: a named preset or a TOML platform description (docs/platform.md).

#include <string>

#include "mpcue/platform/platform_description.hpp"

namespace mpcue {

/// A preset name (all_platform_preset_names()) or the path of a TOML file: `name`, a table per
/// axis (x, y, z, roll, pitch, yaw) holding min_position, max_position, max_velocity,
/// max_acceleration in SI (rad for the rotations), and optionally a [hexapod] table (then the
/// axis tables may be left out and are derived from the geometry). Throws ConfigError naming
/// the problem.
[[nodiscard]] PlatformDescription resolve_platform_description(const std::string& preset_or_file);
/// The Cartesian limits of resolve_platform_description().
[[nodiscard]] PlatformLimits resolve_platform(const std::string& preset_or_file);
/// The TOML form of a platform (what resolve_platform_description reads).
[[nodiscard]] std::string platform_to_toml(const PlatformDescription& platform);
[[nodiscard]] std::string platform_to_toml(const PlatformLimits& limits);

}  // namespace mpcue
