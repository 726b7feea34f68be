#pragma once
// Track preview (lap memory, issue 12): racing drives repeat a circuit, so from the second lap on
// most of the reference's future is known. The memory is the line the vehicle drove on its first
// lap, a point every `spacing` metres, each with the vehicle's speed and the pre-processed
// reference there; later laps overwrite each point as they pass it, so the memory is the latest
// lap. Each tick the vehicle is located on that line (nearest point, projected on the segment),
// and the reference over the horizon is read ahead along it, time-warped to the current speed
// (a segment of length ds remembered at speed v takes ds / (v rho), rho = current over remembered
// speed). The current reference's offset from the memory fades within `settle_time`, so the
// prediction starts where the reference is. The yaw rate is a fixed mix of the memory and a
// given live guess (`yaw_memory_weight`; the memory alone against the decay fallback): the two
// guesses' errors are independent enough that their mix beats either, measured on the corpus.
// The remembered f_x fades where the current speed is far from the remembered one
// (`longitudinal_speed_ratio_*`): a flying lap over lap 1's standing start accelerates less and
// brakes elsewhere, while the corners (f_y, yaw) are still where they were. Faster than the
// memory, f_x comes from a speed profile re-planned along it (the current speed held, braking
// curves back from the speeds the memory braked down to, at `speed_profile_braking` of its
// hardest braking), taking the stronger braking of it and the live guess; slower, from the live
// guess.
// Where the drive departs from the memory (another line, a spin, the pits, reverse driving, a
// different car's speed, the first lap) the prediction blends, within `blend_time`, back to the
// live guess (the reference decaying with `fallback_decay_time`, the MPC's default `decay`). Driven
// `drop_after` metres off the memory (a new track, or reverse laps), it is dropped and a new lap
// recorded: never misapplied.
//
// Memory: `max_lap_length / spacing` points of 80 bytes, allocated at set-up (160 kB per km of
// lap at the default 0.5 m; 4 MB for the default 25 km), and the speed profile's workspace of
// 24 bytes a point over 1 km ahead (48 kB). observe() and predict() allocate nothing, throw
// nothing; their cost is bounded by the memory size (a whole-memory search only when the vehicle
// is lost, one pass over the memory when a lap closes).

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mpcue/cueing/cueing_algorithm.hpp"

namespace mpcue {

struct TrackPreviewSettings {
  double spacing = 0.5;             ///< m between remembered points
  double max_lap_length = 25000.0;  ///< m: the longest lap remembered (sets the memory size)
  double match_radius = 6.0;        ///< m off the remembered line: farther, the drive departed
  double max_heading_error = 0.6;   ///< rad between the course and the line: more, departed
  double close_radius = 25.0;       ///< m from the lap's first point: the first lap closes
  double min_lap_length = 400.0;    ///< m driven before a lap can close
  double min_speed = 5.0;           ///< m/s: slower (pits, a spin, standing), nothing matches
  double drop_after = 1000.0;       ///< m driven off the memory: dropped, a new lap recorded
  double max_speed_ratio = 1.5;     ///< the time warp rho is kept in [1/this, this]
  double blend_time = 0.5;          ///< s to blend between memory and live guess
  double settle_time = 0.3;         ///< s: the current reference's offset from the memory fades
  double yaw_memory_weight = 0.6;   ///< the memory's share of the yaw rate; the rest: live guess
  /// Current against remembered speed (either way) from which the remembered f_x fades to the
  /// live guess, and at which it is the live guess alone.
  double longitudinal_speed_ratio_start = 1.0;
  double longitudinal_speed_ratio_end = 1.3;
  /// Share of the memory's hardest braking the speed profile of a faster lap brakes with
  /// (0: no profile, a faster lap's f_x is the live guess as a slower one's).
  double speed_profile_braking = 0.9;
  /// s at this lap's pace: the remembered specific force is the mean over +- this of the memory
  /// around each predicted point (a kerb or a bump recurs at the same place, not to the 10 ms).
  double force_smoothing_time = 0.06;
  /// Off the remembered speed (as far as f_x leaves the memory) the remembered f_y scales with
  /// (current / remembered speed)^this: the same corner at another speed (v^2 times curvature).
  double lateral_speed_exponent = 2.0;
  double fallback_decay_time = 0.5;  ///< s: the live guess, the reference decaying to zero
};
/// Throws std::invalid_argument naming the [mpc.track_preview] key of an invalid setting.
void validate(const TrackPreviewSettings& settings);

enum class TrackPreviewState : std::uint8_t {
  kRecording,   ///< the first lap (or a new track): nothing to preview yet
  kPreviewing,  ///< on the remembered line
  kDeparted,    ///< off it (or too slow): the live guess
};

class TrackPreview {
 public:
  /// Set-up: allocates the memory; throws std::invalid_argument on invalid settings.
  TrackPreview(const TrackPreviewSettings& settings, double sample_time);

  /// One control period: the vehicle's world position (x, y, m) and the reference now.
  /// Real-time: no allocation, no exceptions.
  void observe(const Eigen::Vector2d& position, const CueingReference& reference) noexcept;
  /// The reference of the ticks after the last observed one: future[k] at t + (k + 1) T. Where
  /// the memory has nothing it is the live guess: `live` (as long as future) when given, else
  /// the reference decaying with fallback_decay_time.
  void predict(std::span<CueingReference> future,
               std::span<const CueingReference> live = {}) const noexcept;
  /// Drops the memory (a new drive).
  void reset() noexcept;

  /// The remembered lap as text (track_memory_file.cpp; docs/mpc.md, "A lap memory kept between
  /// drives"), `reference` naming what the remembered reference is (the pre-processing). Not
  /// real-time. Throws std::runtime_error without a lap (has_lap()).
  void save(std::ostream& out, std::string_view reference) const;
  /// Replaces the memory by a lap save() wrote, the vehicle not yet on it: the whole-memory
  /// search finds it once it drives (and a drive elsewhere departs and drops it). Not real-time.
  /// Throws std::runtime_error naming `source` (and the line) for a file that is not one, a
  /// reference other than `reference`, another spacing, or a lap longer than max_lap_length;
  /// the memory is then as it was.
  void load(std::istream& in, const std::string& source, std::string_view reference);

  [[nodiscard]] TrackPreviewState state() const noexcept { return state_; }
  /// 0 (the live guess only) .. 1 (the memory only), blended over blend_time.
  [[nodiscard]] double confidence() const noexcept { return confidence_; }
  [[nodiscard]] bool has_lap() const noexcept { return closed_; }
  [[nodiscard]] std::size_t memory_points() const noexcept { return count_; }
  [[nodiscard]] double lap_length() const noexcept { return closed_ ? lap_length_ : 0.0; }
  [[nodiscard]] std::uint64_t memories_dropped() const noexcept { return dropped_; }
  /// Bytes the memory takes per km of lap (set-up reserves max_lap_length of it).
  [[nodiscard]] static double memory_bytes_per_km(const TrackPreviewSettings& settings) noexcept;

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  struct Point {
    Eigen::Vector2d position;
    double length = 0.0;  ///< m to the next point (the last: to the first once the lap closed)
    double speed = 0.0;   ///< m/s when last passed
    Vector6 reference = Vector6::Zero();
  };
  static_assert(sizeof(Point) == 80, "the documented memory size");

  void record(const Eigen::Vector2d& position) noexcept;  // this tick's speed_ and now_
  bool locate(const Eigen::Vector2d& position, const Eigen::Vector2d& course, bool global) noexcept;
  void forget() noexcept;  // the memory and where the vehicle is on it, not the vehicle's speed
  void start_recording(const Eigen::Vector2d& position) noexcept;
  [[nodiscard]] Vector6 memory_at(std::size_t index, double fraction) const noexcept;
  // The speed profile (f_x of a lap faster than the memory): calibrated once a lap closes.
  void calibrate_profile() noexcept;
  // Points spanning the window accelerations are read over (kProfileWindow).
  [[nodiscard]] std::size_t profile_window_points() const noexcept;
  struct Ahead {
    double distance = 0.0;  ///< m from the vehicle along the memory
    double speed = 0.0;     ///< m/s remembered there
    double envelope = 0.0;  ///< m/s: the fastest from which the braking points ahead are met
  };
  // The remembered specific force's mean over a window sliding along the memory with the
  // prediction (force_smoothing_time): a point enters and leaves it at most once per predict().
  struct ForceWindow {
    std::size_t first = 0;  ///< the points first .. end (exclusive) are in it
    std::size_t end = 0;
    double first_at = 0.0;  ///< m along the memory from the vehicle to point first
    double end_at = 0.0;    ///< m to point end
    std::size_t points = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  };
  // Moves the window to the points within `half` metres of `centre` (m from the vehicle).
  void slide(ForceWindow& w, double centre, double half) const noexcept;
  // Fills ahead_ for `reach` metres from the vehicle; returns how many points.
  [[nodiscard]] std::size_t plan_profile(double reach) const noexcept;
  [[nodiscard]] std::size_t next(std::size_t i) const noexcept {
    return i + 1 < count_ ? i + 1 : 0;
  }
  [[nodiscard]] std::size_t previous(std::size_t i) const noexcept {
    return i > 0 ? i - 1 : count_ - 1;
  }

  TrackPreviewSettings settings_;
  double sample_time_;
  std::vector<Point> memory_;  // capacity fixed at set-up
  std::size_t count_ = 0;
  bool closed_ = false;
  double recorded_length_ = 0.0;  // m from the first point to the last, while recording
  double lap_length_ = 0.0;
  // Where the vehicle is on the memory: segment index_ -> next, fraction_ along it.
  std::size_t index_ = 0;
  double fraction_ = 0.0;
  double offline_distance_ = 0.0;  // m driven off the memory since it last matched
  TrackPreviewState state_ = TrackPreviewState::kRecording;
  double confidence_ = 0.0;
  double longitudinal_confidence_ = 0.0;  // the memory's share of f_x (the speed rule)
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
  bool has_position_ = false;
  bool has_speed_ = false;
  double speed_ = 0.0;                       // m/s from successive positions, smoothed
  double rho_ = 1.0;                         // time warp: current speed / remembered speed here
  double reference_per_acceleration_ = 0.0;  // f_x of the reference per m/s^2 of speed change
  double profile_braking_ = 0.0;             // m/s^2 the profile brakes at (0: no profile)
  mutable std::vector<Ahead> ahead_;         // predict()'s workspace, sized at set-up
  Vector6 now_ = Vector6::Zero();
  bool paused_ = false;
  double t_ = 0.0;
  std::uint64_t search_ticks_ = 0;  // ticks lost, for the whole-memory search's period
  std::uint64_t dropped_ = 0;
};

}  // namespace mpcue
