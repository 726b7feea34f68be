#include "mpcue/cueing/track_preview.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mpcue {
namespace {

// Faster than this between two ticks is not driving but a jump (a reset to the grid, a teleport):
// the vehicle is located on the whole memory again.
constexpr double kMaxPlausibleSpeed = 150.0;  // m/s
constexpr double kJumpSlack = 10.0;           // m
constexpr double kSpeedSmoothing = 0.1;       // s, first-order filter of the position-derived speed
constexpr double kGlobalSearchPeriod = 0.1;   // s between whole-memory searches while lost
// The speed profile: accelerations are read from the remembered speeds over kProfileWindow
// (over one 0.5 m spacing the position-derived speed is noise); a braking zone is where they
// fell faster than kBrakingThreshold, plausible up to kBrakingPlausible x the profile's braking
// (beyond, a seam between laps, not a brake). The workspace reaches kProfileReach ahead.
constexpr double kProfileWindow = 10.0;      // m
constexpr double kBrakingThreshold = 3.0;    // m/s^2 (drag and engine braking stay below it)
constexpr double kBrakingPlausible = 1.5;    // x the profile's braking
constexpr double kProfileReach = 1000.0;     // m
constexpr double kMinProfileBraking = 2.0;   // m/s^2: a memory that never braked: no profile
constexpr double kMaxCalibratedRate = 60.0;  // m/s^2: faster speed changes are glitches
constexpr double kNoLimit = 1000.0;          // m/s: an envelope no braking point bounds
constexpr double kMaxReferencePerAcceleration = 10.0;  // the longitudinal gain's range
// Beyond any vehicle's specific force (m/s^2) or rotation rate (rad/s): a hostile reference is
// clamped to it, so that the memory's sums and differences (the smoothing window, the offset
// from the memory) stay finite.
constexpr double kMaxChannel = 1e6;

// The acceleration that takes speed v0 to v1 over ds metres: (v1^2 - v0^2) / (2 ds).
double acceleration_over(double v0, double v1, double ds) noexcept {
  return (v1 * v1 - v0 * v0) / (2.0 * std::max(ds, 1e-6));
}

}  // namespace

void validate(const TrackPreviewSettings& s) {
  const auto positive = [](double v, const char* key) {
    if (!(std::isfinite(v) && v > 0.0))
      throw std::invalid_argument(std::string("[mpc.track_preview] ") + key +
                                  " must be a positive number");
  };
  positive(s.spacing, "spacing");
  positive(s.max_lap_length, "max_lap_length");
  positive(s.match_radius, "match_radius");
  positive(s.max_heading_error, "max_heading_error");
  positive(s.close_radius, "close_radius");
  positive(s.min_lap_length, "min_lap_length");
  positive(s.min_speed, "min_speed");
  positive(s.drop_after, "drop_after");
  positive(s.blend_time, "blend_time");
  positive(s.settle_time, "settle_time");
  positive(s.fallback_decay_time, "fallback_decay_time");
  if (!(s.speed_profile_braking >= 0.0 && s.speed_profile_braking <= 1.5))
    throw std::invalid_argument(
        "[mpc.track_preview] speed_profile_braking must be within [0, 1.5]");
  if (!(std::isfinite(s.longitudinal_speed_ratio_end) && s.longitudinal_speed_ratio_start >= 1.0 &&
        s.longitudinal_speed_ratio_start < s.longitudinal_speed_ratio_end))
    throw std::invalid_argument(
        "[mpc.track_preview] longitudinal_speed_ratio_start must be at least 1 and below "
        "longitudinal_speed_ratio_end");
  if (!(s.force_smoothing_time >= 0.0 && s.force_smoothing_time <= 1.0))
    throw std::invalid_argument("[mpc.track_preview] force_smoothing_time must be within [0, 1]");
  if (!(s.lateral_speed_exponent >= 0.0 && s.lateral_speed_exponent <= 4.0))
    throw std::invalid_argument("[mpc.track_preview] lateral_speed_exponent must be within [0, 4]");
  if (!(s.yaw_memory_weight >= 0.0 && s.yaw_memory_weight <= 1.0))
    throw std::invalid_argument("[mpc.track_preview] yaw_memory_weight must be within [0, 1]");
  if (!(std::isfinite(s.max_speed_ratio) && s.max_speed_ratio >= 1.0))
    throw std::invalid_argument("[mpc.track_preview] max_speed_ratio must be at least 1");
  if (s.max_heading_error >= 3.14159)
    throw std::invalid_argument("[mpc.track_preview] max_heading_error must be below pi");
  if (s.max_lap_length / s.spacing > 1e7)
    throw std::invalid_argument(
        "[mpc.track_preview] max_lap_length / spacing must be at most 1e7 points");
  if (s.min_lap_length <= 2.0 * s.close_radius || s.min_lap_length > s.max_lap_length)
    throw std::invalid_argument(
        "[mpc.track_preview] min_lap_length must exceed 2 close_radius and not max_lap_length");
}

TrackPreview::TrackPreview(const TrackPreviewSettings& settings, double sample_time)
    : settings_(settings), sample_time_(sample_time) {
  validate(settings);
  if (!(std::isfinite(sample_time) && sample_time > 0.0))
    throw std::invalid_argument("track preview: the sample time must be positive");
  memory_.resize(static_cast<std::size_t>(std::ceil(settings.max_lap_length / settings.spacing)) +
                 2);
  ahead_.resize(static_cast<std::size_t>(std::ceil(
                    std::min(kProfileReach, settings.max_lap_length) / settings.spacing)) +
                2);
}

double TrackPreview::memory_bytes_per_km(const TrackPreviewSettings& settings) noexcept {
  return 1000.0 / settings.spacing * static_cast<double>(sizeof(Point));
}

void TrackPreview::forget() noexcept {
  count_ = 0;
  closed_ = false;
  recorded_length_ = lap_length_ = 0.0;
  index_ = 0;
  fraction_ = 0.0;
  offline_distance_ = 0.0;
  state_ = TrackPreviewState::kRecording;
  reference_per_acceleration_ = profile_braking_ = 0.0;
}

void TrackPreview::reset() noexcept {
  forget();
  confidence_ = 0.0;
  longitudinal_confidence_ = 0.0;
  has_position_ = has_speed_ = false;
  speed_ = 0.0;
  rho_ = 1.0;
  now_.setZero();
  paused_ = false;
  t_ = 0.0;
}

void TrackPreview::start_recording(const Eigen::Vector2d& position) noexcept {
  if (count_ > 0) ++dropped_;
  forget();
  memory_[0] = Point{.position = position, .length = 0.0, .speed = speed_, .reference = now_};
  count_ = 1;
}

void TrackPreview::record(const Eigen::Vector2d& position) noexcept {
  if (count_ == 0) {
    start_recording(position);
    return;
  }
  Point& last = memory_[count_ - 1];
  // The lap closes when the vehicle crosses the first point's normal near it, heading the way the
  // lap started (not when it first comes near: the closing segment stays one spacing long).
  if (count_ >= 3 && recorded_length_ >= settings_.min_lap_length) {
    const Eigen::Vector2d start = memory_[0].position;
    const Eigen::Vector2d along = (memory_[1].position - start).normalized();
    const Eigen::Vector2d moved = position - last.position;
    if ((position - start).norm() <= settings_.close_radius && along.dot(position - start) >= 0.0 &&
        along.dot(moved) > 0.0) {
      last.length = (start - last.position).norm();
      lap_length_ = recorded_length_ + last.length;
      closed_ = true;
      calibrate_profile();
      index_ = 0;
      // The vehicle is at the first point: this lap starts overwriting there. (Left to the
      // first global search, the first metres kept the standing start's speeds, and the time
      // warp then crawled over them: ~1 s of lap 1's start previewed as lap 2 ended.)
      memory_[0].speed = speed_;
      memory_[0].reference = now_;
      const Eigen::Vector2d ab = memory_[1].position - start;
      fraction_ = std::clamp(ab.dot(position - start) / ab.squaredNorm(), 0.0, 1.0);
      return;
    }
  }
  const double step = (position - last.position).norm();
  if (step < settings_.spacing) return;
  if (count_ == memory_.size()) {  // longer than max_lap_length: not a lap, start again
    start_recording(position);
    return;
  }
  last.length = step;
  recorded_length_ += step;
  memory_[count_++] =
      Point{.position = position, .length = 0.0, .speed = speed_, .reference = now_};
}

bool TrackPreview::locate(const Eigen::Vector2d& position, const Eigen::Vector2d& course,
                          bool global) noexcept {
  const double cos_max = std::cos(settings_.max_heading_error);
  std::size_t first = 0, span = count_;
  if (!global) {
    // From two points behind to as far as this tick can have gone, plus slack.
    const double reach = speed_ * sample_time_ + 2.0 * settings_.spacing;
    span = std::min(count_, static_cast<std::size_t>(std::ceil(reach / settings_.spacing)) + 5);
    first = (index_ + count_ - std::min<std::size_t>(2, count_ - 1)) % count_;
  }
  double best = std::numeric_limits<double>::infinity(), best_fraction = 0.0;
  std::size_t best_index = index_;
  std::size_t j = first;
  for (std::size_t n = 0; n < span; ++n, j = next(j)) {
    const Eigen::Vector2d a = memory_[j].position;
    const Eigen::Vector2d ab = memory_[next(j)].position - a;
    const double length2 = ab.squaredNorm();
    if (length2 < 1e-12) continue;
    if (course.dot(ab) < cos_max * std::sqrt(length2)) continue;  // heading off (or reversed)
    const double f = std::clamp(ab.dot(position - a) / length2, 0.0, 1.0);
    const double d = (position - (a + f * ab)).norm();
    if (d < best) {
      best = d;
      best_index = j;
      best_fraction = f;
    }
  }
  if (!(best <= settings_.match_radius)) return false;
  index_ = best_index;
  fraction_ = best_fraction;
  return true;
}

void TrackPreview::observe(const Eigen::Vector2d& position,
                           const CueingReference& reference) noexcept {
  t_ = reference.t;
  paused_ = reference.paused;
  now_ = finite_channels(reference).cwiseMax(-kMaxChannel).cwiseMin(kMaxChannel);
  double target = 0.0, longitudinal_target = 0.0;
  if (position.allFinite()) {
    double step = 0.0;
    Eigen::Vector2d course = Eigen::Vector2d::Zero();
    if (has_position_) {
      step = (position - last_position_).norm();
      if (step > 1e-9) course = (position - last_position_) / step;
    }
    const bool jump = has_position_ && step > kMaxPlausibleSpeed * sample_time_ + kJumpSlack;
    if (has_position_ && !jump) {
      // The first step sets the speed: filtered up from 0, a drive joined at speed would read as
      // a launch (and the speed profile calibrate on it).
      const double a = has_speed_ ? std::min(1.0, sample_time_ / kSpeedSmoothing) : 1.0;
      speed_ += a * (step / sample_time_ - speed_);
      has_speed_ = true;
    }
    last_position_ = position;
    has_position_ = true;

    if (!closed_) {
      if (jump || paused_)
        start_recording(position);  // a lap is one continuous drive
      else
        record(position);
      state_ = TrackPreviewState::kRecording;
    } else {
      const std::size_t before = index_;
      const bool was_on = state_ == TrackPreviewState::kPreviewing;
      // Still recording last tick, yet closed: the lap closed then.
      const bool just_closed = state_ == TrackPreviewState::kRecording;
      bool on = false;
      if (speed_ >= settings_.min_speed && course.squaredNorm() > 0.0 && !paused_) {
        on = !jump && was_on && locate(position, course, false);
        // Lost (or jumped): the whole memory, at most every kGlobalSearchPeriod.
        const auto period = static_cast<std::uint64_t>(
            std::max(1.0, std::round(kGlobalSearchPeriod / sample_time_)));
        // Just closed: at once, so this lap overwrites its first metres too. (Not locally from
        // the first point: a standing start's first points lie off the racing line, and
        // followed from there the preview crawled along the launch, measured on TORCS.)
        if (!on && (jump || was_on || just_closed || ++search_ticks_ % period == 0))
          on = locate(position, course, true);
      }
      if (on) {
        target = 1.0;
        offline_distance_ = 0.0;
        // The time warp from the speed remembered at the next point, which this lap has not
        // overwritten yet (the one behind it has).
        const double remembered = memory_[next(index_)].speed;
        const double ratio = speed_ / std::max(remembered, settings_.min_speed);
        rho_ = std::clamp(ratio, 1.0 / settings_.max_speed_ratio, settings_.max_speed_ratio);
        // The remembered f_x holds at the speed it was driven at: far from it (lap 1's standing
        // start under a flying lap, a slow lap after a spin) it fades to the live guess.
        const double off = std::abs(std::log(ratio));
        const double from = std::log(settings_.longitudinal_speed_ratio_start);
        const double to = std::log(settings_.longitudinal_speed_ratio_end);
        longitudinal_target = std::clamp((to - off) / (to - from), 0.0, 1.0);
        // The latest lap overwrites the points it passed (continuously on the line only).
        if (was_on && !jump) {
          for (std::size_t j = next(before), n = 0; j != next(index_) && n < count_;
               j = next(j), ++n) {
            memory_[j].speed = speed_;
            memory_[j].reference = now_;
          }
        }
        state_ = TrackPreviewState::kPreviewing;
      } else {
        state_ = TrackPreviewState::kDeparted;
        if (!jump) offline_distance_ += step;
        if (offline_distance_ > settings_.drop_after) start_recording(position);
      }
    }
  } else if (closed_) {
    state_ = TrackPreviewState::kDeparted;  // no position: the live guess
  }
  const double rate = sample_time_ / settings_.blend_time;
  const auto blend = [rate](double share, double to) {
    return std::clamp(share + std::clamp(to - share, -rate, rate), 0.0, 1.0);
  };
  confidence_ = blend(confidence_, target);
  longitudinal_confidence_ = blend(longitudinal_confidence_, longitudinal_target);
}

TrackPreview::Vector6 TrackPreview::memory_at(std::size_t index, double fraction) const noexcept {
  return (1.0 - fraction) * memory_[index].reference + fraction * memory_[next(index)].reference;
}

std::size_t TrackPreview::profile_window_points() const noexcept {
  return static_cast<std::size_t>(std::max(1.0, std::round(kProfileWindow / settings_.spacing)));
}

void TrackPreview::calibrate_profile() noexcept {
  // From the lap just closed: the reference's f_x per m/s^2 of speed change (least squares, so
  // that any pre-processing's longitudinal gain is found, 0.5 in Table 1's) and the hardest
  // braking, each acceleration over a window of kProfileWindow: (v_b^2 - v_a^2) / (2 ds).
  reference_per_acceleration_ = profile_braking_ = 0.0;
  const std::size_t w = profile_window_points();
  if (count_ <= w) return;
  double window = 0.0;  // m from point j to point j + w
  for (std::size_t k = 0; k < w; ++k) window += memory_[k].length;
  double fa = 0.0, aa = 0.0, hardest = 0.0;
  for (std::size_t j = 0; j + w < count_; ++j) {
    const Point& a = memory_[j];
    const Point& b = memory_[j + w];
    if (window > 1e-3 && a.speed >= settings_.min_speed) {
      const double acceleration = acceleration_over(a.speed, b.speed, window);
      if (std::abs(acceleration) <= kMaxCalibratedRate) {
        fa += acceleration * memory_[j + w / 2].reference(0);
        aa += acceleration * acceleration;
        hardest = std::max(hardest, -acceleration);
      }
    }
    window += memory_[j + w].length - a.length;
  }
  if (!(aa > 0.0) || hardest < kMinProfileBraking) return;
  // Within the pre-processing's own range of gains ([preprocessing.longitudinal] gain: [0, 10]):
  // a hostile reference fits a wild gain, and the profile then brakes no harder than that.
  reference_per_acceleration_ = std::clamp(fa / aa, 0.0, kMaxReferencePerAcceleration);
  profile_braking_ = settings_.speed_profile_braking * hardest;
}

std::size_t TrackPreview::plan_profile(double reach) const noexcept {
  // The memory ahead. Its first point is the vehicle's segment's start, which this lap has
  // overwritten already: it takes the next point's speed, or lap 1's standing start would read
  // as a braking zone right ahead.
  std::size_t n = 0;
  std::size_t j = index_;
  double distance = -fraction_ * memory_[j].length;
  while (n < ahead_.size() && n < count_ && distance < reach) {
    ahead_[n] = Ahead{.distance = distance, .speed = memory_[n == 0 ? next(j) : j].speed};
    distance += memory_[j].length;
    j = next(j);
    ++n;
  }
  // Backwards: the envelope is the fastest speed from which braking at profile_braking_ still
  // meets every point where a remembered braking zone ended (the speed it braked down to).
  const std::size_t w = profile_window_points();
  const auto rate = [this](std::size_t from, std::size_t to) {
    return acceleration_over(ahead_[from].speed, ahead_[to].speed,
                             ahead_[to].distance - ahead_[from].distance);
  };
  double envelope = kNoLimit;
  for (std::size_t m = n; m-- > 0;) {
    if (m + 1 < n) {
      const double ds = ahead_[m + 1].distance - ahead_[m].distance;
      envelope = std::min(kNoLimit, std::sqrt(envelope * envelope + 2.0 * profile_braking_ * ds));
      if (m >= w && m + w < n) {
        const double behind = rate(m - w, m), after = rate(m, m + w);
        if (behind < -kBrakingThreshold && behind > -kBrakingPlausible * profile_braking_ &&
            after >= -kBrakingThreshold)
          envelope = std::min(envelope, ahead_[m].speed);
      }
    }
    ahead_[m].envelope = envelope;
  }
  return n;
}

void TrackPreview::slide(ForceWindow& w, double centre, double half) const noexcept {
  const auto force = [this](std::size_t j) -> Eigen::Vector3d {
    return memory_[j].reference.head<3>();
  };
  while (w.points < count_ && w.end_at <= centre + half) {  // enter ahead
    w.sum += force(w.end);
    w.end_at += memory_[w.end].length;
    w.end = next(w.end);
    ++w.points;
  }
  while (w.points > 0 && w.points < count_) {  // enter behind (the window widened)
    const std::size_t j = previous(w.first);
    const double at = w.first_at - memory_[j].length;
    if (at < centre - half) break;
    w.sum += force(j);
    w.first = j;
    w.first_at = at;
    ++w.points;
  }
  while (w.points > 0 && w.first_at < centre - half) {  // leave behind
    w.sum -= force(w.first);
    w.first_at += memory_[w.first].length;
    w.first = next(w.first);
    --w.points;
  }
  while (w.points > 0) {  // leave ahead (the window narrowed)
    const std::size_t j = previous(w.end);
    const double at = w.end_at - memory_[j].length;
    if (at <= centre + half) break;
    w.sum -= force(j);
    w.end = j;
    w.end_at = at;
    --w.points;
  }
}

void TrackPreview::predict(std::span<CueingReference> future,
                           std::span<const CueingReference> live) const noexcept {
  const double T = sample_time_;
  const bool use_memory = closed_ && confidence_ > 0.0 && count_ >= 2;
  std::size_t i = index_;
  double f = fraction_;
  Vector6 offset = Vector6::Zero();
  if (use_memory) offset = now_ - memory_at(i, f);
  // Faster than the memory, on it, with a live guess: f_x from the speed profile, planned as far
  // as the horizon and a full stop's braking from the current speed reach. (Departed, where the
  // vehicle is on the memory is stale: the blend back goes to the live guess.)
  const bool profile = use_memory && state_ == TrackPreviewState::kPreviewing && !live.empty() &&
                       rho_ > 1.0 && profile_braking_ > 0.0;
  std::size_t ahead = 0;
  if (profile) {
    const double horizon = static_cast<double>(future.size()) * T;
    ahead = plan_profile(speed_ * horizon + speed_ * speed_ / (2.0 * profile_braking_) +
                         kProfileWindow);
  }
  // The profile's speed at a distance ahead: the current speed held (and not regained once
  // braked from), or the remembered speed where that is faster, within the braking envelope.
  std::size_t at = 0;
  double travelled = 0.0, hold = speed_;
  const auto profile_speed = [&](double distance) {
    while (at + 1 < ahead && ahead_[at + 1].distance <= distance) ++at;
    const Ahead& a = ahead_[at];
    const Ahead& b = ahead_[at + 1 < ahead ? at + 1 : at];
    const double u = b.distance > a.distance
                         ? std::clamp((distance - a.distance) / (b.distance - a.distance), 0.0, 1.0)
                         : 0.0;
    const double remembered = a.speed + u * (b.speed - a.speed);
    const double envelope = a.envelope + u * (b.envelope - a.envelope);
    return std::min(envelope, std::max(hold, remembered));
  };
  double speed = profile ? profile_speed(0.0) : 0.0;
  // The remembered force averaged over the memory around each predicted point, at this lap's
  // pace: the MPC plans better for the force a kerb or a bump gives on average than for a spike
  // that comes 50 ms earlier or later on this lap's line (measured on the corpus, docs/mpc.md).
  const double start_at = use_memory ? -f * memory_[i].length : 0.0;
  ForceWindow window{.first = i, .end = i, .first_at = start_at, .end_at = start_at};
  double along = 0.0;  // m along the memory from the vehicle to the predicted point
  // A faster (slower) lap than the memory corners with a larger (smaller) lateral force, v^2
  // times the curvature: as far as the speeds differ enough that f_x leaves the memory.
  const double lateral_scale =
      std::pow(rho_, settings_.lateral_speed_exponent * (1.0 - longitudinal_confidence_));
  for (std::size_t k = 0; k < future.size(); ++k) {
    const double tau = static_cast<double>(k + 1) * T;
    Vector6 r;
    if (k < live.size())
      r << live[k].specific_force, live[k].angular_velocity;
    else
      r = now_ * std::exp(-tau / settings_.fallback_decay_time);
    if (use_memory) {
      // Along the memory for T more seconds, each segment at its remembered speed times rho.
      double remaining = T;
      for (std::size_t n = 0; remaining > 0.0 && n < count_; ++n) {
        const Point& a = memory_[i];
        const double v = std::max(a.speed, settings_.min_speed) * rho_;
        const double left = (1.0 - f) * a.length / v;
        if (a.length > 1e-9 && left > remaining) {
          f += remaining * v / a.length;
          along += remaining * v;
          remaining = 0.0;
        } else {
          remaining -= a.length > 1e-9 ? left : 0.0;
          along += (1.0 - f) * a.length;
          i = next(i);
          f = 0.0;
        }
      }
      Vector6 at_memory = memory_at(i, f);
      const double half =
          std::max(memory_[i].speed, settings_.min_speed) * rho_ * settings_.force_smoothing_time;
      if (half > 0.0) {
        slide(window, along, half);
        if (window.points > 0)
          at_memory.head<3>() = window.sum / static_cast<double>(window.points);
      }
      const Vector6 remembered = at_memory + offset * std::exp(-tau / settings_.settle_time);
      // The yaw mix, the longitudinal force's speed rule and the lateral force's speed scale are
      // with a given live guess (the linear guess, where they were measured): the decay
      // fallback knows nothing of the corner ahead, and mixed with it the vehicle mode's yaw
      // rate lost.
      const bool mix = k < live.size();
      const double yaw_share = confidence_ * (mix ? settings_.yaw_memory_weight : 1.0);
      const double longitudinal_share = mix ? longitudinal_confidence_ : confidence_;
      const Vector6 guess = r;
      double longitudinal_guess = guess(0);
      if (profile && mix) {
        // The profile's acceleration, bounded (braking at most at its rate, accelerating at
        // half of it: a step where the envelope lifts is not a push). The live guess carries
        // the braking under way now, the profile the braking ahead: the stronger of the two.
        travelled += speed * T;
        const double v = std::clamp(profile_speed(travelled), speed - profile_braking_ * T,
                                    speed + 0.5 * profile_braking_ * T);
        longitudinal_guess = std::min(guess(0), reference_per_acceleration_ * (v - speed) / T);
        speed = v;
        hold = std::min(hold, v);
      }
      r = confidence_ * remembered + (1.0 - confidence_) * guess;
      r(0) = longitudinal_share * remembered(0) + (1.0 - longitudinal_share) * longitudinal_guess;
      if (mix) r(1) = confidence_ * lateral_scale * remembered(1) + (1.0 - confidence_) * guess(1);
      r(5) = yaw_share * remembered(5) + (1.0 - yaw_share) * guess(5);
    }
    CueingReference& out = future[k];
    out.t = t_ + tau;
    out.paused = paused_;
    out.specific_force = r.head<3>();
    out.angular_velocity = r.tail<3>();
  }
}

}  // namespace mpcue
