#pragma once
// Named driving scenarios of the built-in GT car: the paper's double S curve and the standard
// manoeuvres a simulator engineer uses to look at a motion cueing algorithm.

#include <string>
#include <string_view>
#include <vector>

#include "mpcue/types.hpp"
#include "mpcue/vehicle/simulation.hpp"

namespace mpcue {

struct ScenarioInfo {
  std::string name;
  std::string description;  ///< one line
  double duration_s = 0.0;
};

/// All scenarios, in a fixed order.
const std::vector<ScenarioInfo>& scenario_catalogue();

/// Runs a scenario and returns its samples at `sample_time_s` (t = 0 .. duration). Throws
/// std::invalid_argument("unknown scenario 'x'; known: ...") or for a non-positive sample time.
std::vector<VehicleSample> run_scenario(std::string_view name, double sample_time_s = 0.01);

/// The same run with the model states, driver inputs and path error (for tests and plots).
SimulationRecord simulate_scenario(std::string_view name, double sample_time_s = 0.01);

}  // namespace mpcue
