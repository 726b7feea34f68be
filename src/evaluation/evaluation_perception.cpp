#include "mpcue/evaluation/evaluation_perception.hpp"

namespace mpcue {

EvaluationPerception::EvaluationPerception(const VestibularParameters& vestibular,
                                           const Eigen::Vector3d& head_offset, double sample_time)
    : head_offset_(head_offset),
      vehicle_(vestibular, sample_time),
      reference_(vestibular, sample_time),
      platform_(vestibular, sample_time) {}

PerceivedTick EvaluationPerception::step(const VehicleSample& vehicle,
                                         const CueingReference& reference,
                                         const PlatformCommand& platform) noexcept {
  PerceivedTick p;
  p.vehicle_at_head = vehicle_motion_at_head(vehicle, head_offset_);
  p.platform_at_head = platform_motion_at_head(platform);
  p.perceived_vehicle =
      vehicle_.step(p.vehicle_at_head.specific_force, p.vehicle_at_head.angular_velocity);
  p.perceived_reference = reference_.step(reference.specific_force, reference.angular_velocity);
  p.perceived_platform =
      platform_.step(p.platform_at_head.specific_force, p.platform_at_head.angular_velocity);
  return p;
}

}  // namespace mpcue
