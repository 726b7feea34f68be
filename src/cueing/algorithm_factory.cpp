#include "mpcue/cueing/algorithm_factory.hpp"

#include <stdexcept>

namespace mpcue {

std::vector<std::string> algorithm_names() { return {"washout", "mpc"}; }

std::unique_ptr<CueingAlgorithm> make_algorithm(const std::string& name,
                                                const WashoutParameters& washout,
                                                const MpcParameters& mpc,
                                                const PlatformLimits& platform, double sample_time,
                                                const HexapodGeometry* hexapod) {
  if (name == "washout") return std::make_unique<ClassicalWashout>(washout, sample_time);
  if (name == "mpc") return std::make_unique<MpcCueing>(mpc, platform, sample_time, hexapod);
  std::string known;
  for (const std::string& n : algorithm_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown algorithm '" + name + "' (known: " + known + ")");
}

}  // namespace mpcue
