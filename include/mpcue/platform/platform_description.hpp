#pragma once
// A whole platform: what the cueing algorithms and the platform tail need to know of it
// (docs/platform.md). config/platform_file.hpp reads and writes it as TOML.

#include <optional>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/limits.hpp"

namespace mpcue {

/// A platform: the Cartesian limits the cueing algorithms respect and, for a hexapod, the
/// geometry and actuator limits the actuator envelope enforces.
struct PlatformDescription {
  PlatformLimits limits;
  std::optional<HexapodGeometry> hexapod;
};

}  // namespace mpcue
