#pragma once
// Two small judgements `mpcue serve` makes about the telemetry before the cueing sees it (issue
// 9): which sequence numbers to take (a restarted simulator counts from 0 again) and when a
// `paused` flag is a real pause rather than a flicker. Real-time: no allocation, no exceptions.

#include <cstdint>

#include "mpcue/telemetry/telemetry_sample.hpp"

namespace mpcue {

/// Newest wins by sequence number, with re-synchronisation: a duplicate or a late packet is
/// dropped, but a sender that restarted (its sequence far behind the last one, or anything at
/// all once the input has gone stale) is followed again at once instead of being ignored until
/// its count passes the old one.
class SequenceFilter {
 public:
  enum class Verdict { kAccept, kStale, kResync };

  /// A sequence more than `resync_behind` behind the last one is a restart, not a late packet.
  explicit constexpr SequenceFilter(std::uint32_t resync_behind = 1000) noexcept
      : resync_behind_(resync_behind) {}

  /// The verdict on one valid packet's sequence; kAccept and kResync take it as the newest.
  constexpr Verdict admit(std::uint32_t sequence) noexcept {
    Verdict v = Verdict::kAccept;
    if (has_last_ && !sequence_is_newer(sequence, last_)) {
      const std::uint32_t behind = last_ - sequence;  // modulo 2^32
      if (!(follow_any_ || behind > resync_behind_)) return Verdict::kStale;
      v = Verdict::kResync;
    }
    last_ = sequence;
    has_last_ = true;
    follow_any_ = false;
    return v;
  }

  /// The input went stale (the watchdog tripped): the next sequence is taken whatever it is.
  constexpr void expect_restart() noexcept { follow_any_ = true; }

 private:
  std::uint32_t resync_behind_;
  std::uint32_t last_ = 0;
  bool has_last_ = false;
  bool follow_any_ = false;
};

/// The simulator's `paused` flag, debounced: a pause counts once the flag has been seen for
/// `pause_after` seconds in a row (a menu flicker of one packet does not park a rig); one sample
/// without it ends the pause at once. `pause_after` = 0: the first paused sample counts.
class PauseDebounce {
 public:
  /// `pause_after` >= 0 and `sample_time` > 0, s (checked by the caller).
  constexpr PauseDebounce(double pause_after, double sample_time) noexcept
      : pause_after_(pause_after), sample_time_(sample_time) {}

  /// One control period with the simulator saying `paused` or not; true while the pause counts.
  constexpr bool update(bool paused) noexcept {
    held_ = paused ? held_ + sample_time_ : 0.0;
    // Each tick stands for one period; the tolerance absorbs the sum's rounding.
    return paused && held_ >= pause_after_ - 1e-9 * sample_time_;
  }

  constexpr void reset() noexcept { held_ = 0.0; }

 private:
  double pause_after_;
  double sample_time_;
  double held_ = 0.0;  // s the flag has been seen in a row
};

}  // namespace mpcue
