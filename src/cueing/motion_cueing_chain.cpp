#include "mpcue/cueing/motion_cueing_chain.hpp"

#include <limits>
#include <stdexcept>

namespace mpcue {

MotionCueingChain::MotionCueingChain(const InputLimits& input_limits,
                                     const PreprocessingParameters& preprocessing,
                                     std::unique_ptr<CueingAlgorithm> algorithm,
                                     const PlatformLimits& platform, double sample_time)
    : sample_time_(sample_time),
      validator_(input_limits, sample_time),
      preprocessor_(preprocessing, sample_time),
      algorithm_(std::move(algorithm)),
      limiter_(platform, sample_time) {
  if (!algorithm_) throw std::invalid_argument("motion cueing chain: no cueing algorithm");
  prediction_.resize(algorithm_->prediction_length());
  if (const TrackPreviewSettings* track = algorithm_->track_preview_settings())
    track_.emplace(*track, sample_time);
}

const ChainTick& MotionCueingChain::tick(const VehicleSample& sample) noexcept {
  last_.vehicle = validator_.step(sample);
  last_.reference = preprocessor_.step(last_.vehicle);
  if (track_) {
    // Where the vehicle is (not validated: the memory refuses what does not fit its line).
    const Eigen::Vector2d position =
        sample.has_position ? sample.position.head<2>().eval()
                            : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    track_->observe(position, last_.reference);
    track_->predict(prediction_);
    algorithm_->preview(prediction_);
  } else if (!prediction_.empty()) {
    preprocessor_.predict(prediction_, algorithm_->prediction_transient_time());
    algorithm_->preview(prediction_);
  }
  last_.desired = algorithm_->step(last_.reference);
  last_.command = limiter_.limit(last_.desired);
  last_.limited = limiter_.intervened();
  algorithm_->track_actual(last_.command);
  return last_;
}

void MotionCueingChain::reset() noexcept {
  validator_.reset();
  preprocessor_.reset();
  algorithm_->reset();
  limiter_.reset();
  if (track_) track_->reset();
  last_ = ChainTick{};
}

}  // namespace mpcue
