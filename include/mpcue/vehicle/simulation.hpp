#pragma once
// Closed-loop run of the single-track model with a driver, sampled for the cueing chain.

#include <vector>

#include "mpcue/types.hpp"
#include "mpcue/vehicle/path_following_driver.hpp"
#include "mpcue/vehicle/single_track_model.hpp"

namespace mpcue {

/// The cueing chain's view of one model state: specific force from the model's forces
/// (flat road: f = (a_x, a_y, g)), angular velocity (0, 0, r), body velocity, r' and attitude.
VehicleSample make_vehicle_sample(double t, const VehicleState& s, const ModelEvaluation& e);

struct SimulationRecord {
  std::vector<VehicleSample> samples;
  std::vector<VehicleState> states;   ///< the model state at each sample
  std::vector<ControlInputs> inputs;  ///< the driver's inputs at each sample
  std::vector<double> lateral_error;  ///< m, distance from the path at each sample
};

/// Runs for `duration` s from `initial`, sampling every `sample_time` s (samples at 0, dt, ...,
/// duration); integrates with RK4 at the largest step <= max_step that divides the sample time,
/// the driver updating every step (its commands applied through a first-order hold). Throws
/// std::invalid_argument on non-positive times.
SimulationRecord simulate(const SingleTrackModel& model, PathFollowingDriver& driver,
                          const VehicleState& initial, double duration, double sample_time,
                          double max_step = 1e-3);

}  // namespace mpcue
