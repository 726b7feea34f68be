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
  // The linear guess is fitted on side-slip references; in the other modes the guess is decay.
  if (algorithm_->wants_linear_guess() && preprocessing.mode == PreprocessingMode::kSideSlip) {
    linear_.emplace(sample_time, algorithm_->live_decay_time());
    if (track_) live_.resize(prediction_.size());
  } else if (algorithm_->wants_linear_guess() && !track_) {
    throw std::invalid_argument(
        "[mpc] prediction = \"linear\" needs the side-slip pre-processing (its fit); use "
        "\"decay\" or \"track\" with the others");
  }
}

const ChainTick& MotionCueingChain::tick(const VehicleSample& sample) noexcept {
  last_.vehicle = validator_.step(sample);
  last_.reference = preprocessor_.step(last_.vehicle);
  if (linear_) {
    linear_->observe(last_.reference, last_.vehicle, preprocessor_.plausible_side_slip());
    linear_->predict(track_ ? std::span<CueingReference>(live_) : prediction_);
  }
  if (track_) {
    // Where the vehicle is (not validated: the memory refuses what does not fit its line).
    const Eigen::Vector2d position =
        sample.has_position ? sample.position.head<2>().eval()
                            : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    track_->observe(position, last_.reference);
    track_->predict(prediction_, live_);
    // Known where the memory outweighs the guess it blends with.
    algorithm_->preview(prediction_,
                        track_->confidence() >= 0.5 ? Foresight::kKnown : Foresight::kGuessed);
  } else if (linear_) {
    algorithm_->preview(prediction_, Foresight::kGuessed);
  } else if (!prediction_.empty()) {
    preprocessor_.predict(prediction_, algorithm_->prediction_transient_time());
    algorithm_->preview(prediction_, Foresight::kGuessed);
  }
  last_.desired = algorithm_->step(last_.reference);
  last_.command = limiter_.limit(last_.desired);
  last_.limited = limiter_.intervened();
  algorithm_->track_actual(last_.command);
  return last_;
}

void MotionCueingChain::reset() noexcept {
  reset_keeping_lap_memory();
  if (track_) track_->reset();
}

void MotionCueingChain::require_lap_memory() const {
  if (!track_)
    throw std::runtime_error(
        "lap memory: the algorithm keeps none (it needs the MPC with [mpc] prediction = "
        "\"track\")");
}

bool MotionCueingChain::save_lap_memory(std::ostream& out) const {
  require_lap_memory();
  if (!track_->has_lap()) return false;
  track_->save(out, to_string(preprocessor_.parameters().mode));
  return true;
}

void MotionCueingChain::load_lap_memory(std::istream& in, const std::string& source) {
  require_lap_memory();
  track_->load(in, source, to_string(preprocessor_.parameters().mode));
}

void MotionCueingChain::reset_keeping_lap_memory() noexcept {
  validator_.reset();
  preprocessor_.reset();
  algorithm_->reset();
  limiter_.reset();
  if (linear_) linear_->reset();
  last_ = ChainTick{};
}

}  // namespace mpcue
