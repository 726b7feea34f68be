#pragma once
// What the driver perceives of the three signals a run is judged by (docs/perception.md, "What a
// run is judged on"): the unscaled vehicle (the ideal), the reference the cueing algorithm was
// asked to reproduce (after pre-processing) and the platform, each through its own vestibular
// system of one model set, at the driver's head. The offline run steps it once per tick; the
// metrics (run_metrics.hpp) are computed from what it reported.
//
// Set-up (the constructor) may allocate and throws std::invalid_argument on invalid parameters;
// step() allocates nothing and throws nothing.

#include <Eigen/Core>

#include "mpcue/cueing/cueing_algorithm.hpp"  // CueingReference
#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/perception/vestibular.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

/// One tick as the evaluation sees it.
struct PerceivedTick {
  HeadMotion vehicle_at_head;   ///< the unscaled vehicle at the driver's head
  HeadMotion platform_at_head;  ///< the platform's motion at the head, from its pose
  PerceivedMotion perceived_vehicle;
  PerceivedMotion perceived_reference;
  PerceivedMotion perceived_platform;
};

class EvaluationPerception {
 public:
  /// `head_offset`: the driver's head from the vehicle's reference point, body axes, m.
  EvaluationPerception(const VestibularParameters& vestibular, const Eigen::Vector3d& head_offset,
                       double sample_time);

  /// One tick. `vehicle`: the sample the chain validated (a kerb spike the chain clipped is not
  /// a motion the platform is asked to feel either); `reference`: what the cueing algorithm
  /// tracked (already at the head); `platform`: the pose the platform takes.
  PerceivedTick step(const VehicleSample& vehicle, const CueingReference& reference,
                     const PlatformCommand& platform) noexcept;

  [[nodiscard]] const VestibularParameters& vestibular() const noexcept {
    return vehicle_.parameters();
  }

 private:
  Eigen::Vector3d head_offset_;
  VestibularSystem vehicle_;
  VestibularSystem reference_;
  VestibularSystem platform_;
};

}  // namespace mpcue
