#pragma once
// The cueing chain of one tick (docs/design.md §3): vehicle sample -> input validation and limiting
// -> pre-processing -> cueing algorithm -> final limiter (safety envelope) -> platform command. The
// same object runs offline on a log and online on a stream; only the source and the sink differ.
// This is the library call a simulator makes every control period.

#include <iosfwd>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/cueing/input_validation.hpp"
#include "mpcue/cueing/linear_guess.hpp"
#include "mpcue/cueing/preprocessing.hpp"
#include "mpcue/cueing/track_preview.hpp"
#include "mpcue/platform/final_limiter.hpp"

namespace mpcue {

/// Everything one tick produced, stage by stage (data flows one way, top to bottom).
struct ChainTick {
  VehicleSample vehicle;      ///< validated and limited input
  CueingReference reference;  ///< pre-processed
  PlatformCommand desired;    ///< the cueing algorithm's command
  PlatformCommand command;    ///< after the final limiter: always inside the limits
  bool limited = false;       ///< the final limiter altered the command
};

class MotionCueingChain {
 public:
  /// Set-up: throws std::invalid_argument on invalid parameters or a null algorithm.
  MotionCueingChain(const InputLimits& input_limits, const PreprocessingParameters& preprocessing,
                    std::unique_ptr<CueingAlgorithm> algorithm, const PlatformLimits& platform,
                    double sample_time);

  /// One control period. Real-time: no allocation, no exceptions, no I/O. The returned command
  /// is finite and inside the platform limits for any input.
  const ChainTick& tick(const VehicleSample& sample) noexcept;
  /// Offline only: the pre-processed references after the next tick, for oracle prediction.
  void preview(std::span<const CueingReference> future) noexcept {
    algorithm_->preview(future, Foresight::kKnown);
  }
  /// Back to neutral at rest, every stage cleared (a new drive).
  void reset() noexcept;
  /// The same but for the lap memory, which describes the track, not the platform: `serve`
  /// resets the chain while the platform is parked (a pause), and the next lap still previews.
  /// A restart from the grid is a jump its whole-memory search finds again; a new track departs
  /// from the memory and drops it (track_preview.hpp).
  void reset_keeping_lap_memory() noexcept;
  /// The lap memory kept between drives (docs/mpc.md, "A lap memory kept between drives"): its
  /// remembered lap written (false: nothing remembered yet, nothing written), or a lap written
  /// before loaded in its place. Not real-time. Both throw std::runtime_error when the algorithm
  /// has no lap memory ([mpc] prediction = "track"); load() as TrackPreview::load().
  bool save_lap_memory(std::ostream& out) const;
  void load_lap_memory(std::istream& in, const std::string& source);
  /// Throws that std::runtime_error when the algorithm keeps no lap memory: to refuse a lap
  /// memory file before a drive.
  void require_lap_memory() const;

  [[nodiscard]] const InputValidationCounters& input_counters() const noexcept {
    return validator_.counters();
  }
  [[nodiscard]] const LimitHits& limit_hits() const noexcept { return limiter_.hits(); }
  [[nodiscard]] const Preprocessor& preprocessor() const noexcept { return preprocessor_; }
  /// The references predicted for the algorithm this tick (the vehicle or track prediction;
  /// empty when the algorithm predicts for itself).
  [[nodiscard]] std::span<const CueingReference> prediction() const noexcept { return prediction_; }
  /// The lap memory, when the algorithm predicts by track preview (else nullptr).
  [[nodiscard]] const TrackPreview* track_preview() const noexcept {
    return track_ ? &*track_ : nullptr;
  }
  [[nodiscard]] const CueingAlgorithm& algorithm() const noexcept { return *algorithm_; }
  [[nodiscard]] const PlatformLimits& platform() const noexcept { return limiter_.limits(); }
  [[nodiscard]] double sample_time() const noexcept { return sample_time_; }

 private:
  double sample_time_;
  InputValidator validator_;
  Preprocessor preprocessor_;
  std::unique_ptr<CueingAlgorithm> algorithm_;
  FinalLimiter limiter_;
  std::vector<CueingReference> prediction_;  ///< sized at set-up: no allocation in tick()
  std::optional<TrackPreview> track_;        ///< the lap memory of a track-preview prediction
  std::optional<LinearGuess> linear_;        ///< the linear guess, when the algorithm wants it
  std::vector<CueingReference> live_;        ///< its guess under a track preview (set-up sized)
  ChainTick last_;
};

}  // namespace mpcue
