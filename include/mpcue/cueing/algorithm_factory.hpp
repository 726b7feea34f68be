#pragma once
// The cueing algorithms by name (`--algorithm`, the `run` and `serve` commands), each made from
// its own parameters. Set-up code: allocates, throws.

#include <memory>
#include <string>
#include <vector>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/platform/limits.hpp"

namespace mpcue {

/// The cueing algorithms `--algorithm` knows.
[[nodiscard]] std::vector<std::string> algorithm_names();

/// The algorithm called `name`, running every `sample_time` seconds: "washout" uses `washout`,
/// "mpc" uses `mpc`, the platform's limits and, when given, the hexapod's legs (MpcParameters::
/// workspace). Throws std::invalid_argument for an unknown name.
[[nodiscard]] std::unique_ptr<CueingAlgorithm> make_algorithm(
    const std::string& name, const WashoutParameters& washout, const MpcParameters& mpc,
    const PlatformLimits& platform, double sample_time, const HexapodGeometry* hexapod = nullptr);

}  // namespace mpcue
