#pragma once
// Counting of a safety stage's interventions, shared by the final limiter (per axis) and the
// actuator envelope (per leg): a hit on a channel is a tick in which the stage's output on it
// differs from the desired one, an episode is a run of consecutive such ticks; the same for
// "any channel". One definition, so that the two stages' counts mean the same.

#include <array>
#include <cstddef>
#include <cstdint>

namespace mpcue {

/// The counts of N channels (axes or legs).
template <std::size_t N>
struct InterventionCounts {
  std::array<std::uint64_t, N>& channel_ticks;
  std::array<std::uint64_t, N>& channel_episodes;
  std::uint64_t& ticks;     ///< ticks with a hit on any channel
  std::uint64_t& episodes;  ///< runs of such ticks
};

/// Which channels were altered last tick, and the counting of a tick. Real-time safe.
template <std::size_t N>
class InterventionCounter {
 public:
  /// One tick: `altered[i]` tells whether channel i was altered; adds to `counts`.
  void count(const std::array<bool, N>& altered, const InterventionCounts<N>& counts) noexcept {
    bool any = false;
    for (std::size_t i = 0; i < N; ++i) {
      if (altered[i]) {
        ++counts.channel_ticks[i];
        if (!altered_[i]) ++counts.channel_episodes[i];
        any = true;
      }
      altered_[i] = altered[i];
    }
    if (any) {
      ++counts.ticks;
      if (!any_altered_) ++counts.episodes;
    }
    any_altered_ = any;
  }

  /// Whether the last tick altered channel i / any channel.
  [[nodiscard]] bool altered(std::size_t i) const noexcept { return altered_[i]; }
  [[nodiscard]] bool altered() const noexcept { return any_altered_; }

  /// No channel altered (the next hit starts an episode).
  void reset() noexcept {
    altered_.fill(false);
    any_altered_ = false;
  }

 private:
  std::array<bool, N> altered_{};
  bool any_altered_ = false;
};

}  // namespace mpcue
