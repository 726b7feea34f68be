#pragma once
// The MPC's lap memory kept between drives in a file (docs/mpc.md, "A lap memory kept between
// drives"), for `mpcue run --lap-memory` and `mpcue serve --lap-memory`. Not real-time: before
// and after the drive, never in the tick.

#include <filesystem>

#include "mpcue/cueing/motion_cueing_chain.hpp"

namespace mpcue {

/// Gives the chain the lap in `file` when the file exists (true), else nothing (false). Throws
/// std::runtime_error naming the file (and line) for one it cannot read or that is not a lap
/// memory for this chain, for a file that does not exist and could not be written, and, file or
/// not, for a chain that keeps no lap memory.
bool read_lap_memory(MotionCueingChain& chain, const std::filesystem::path& file);

/// Writes the chain's remembered lap to `file` (true), beside it first and then renamed over it,
/// so that a failed write leaves the file there was; nothing when no lap is remembered (false).
/// Throws std::runtime_error naming the file when it cannot be written.
bool write_lap_memory(const MotionCueingChain& chain, const std::filesystem::path& file);

}  // namespace mpcue
