#pragma once
// What the live view (`mpcue serve --http`, docs/live-view.md) shows of one control tick, and how
// the real-time loop hands it to the HTTP thread without ever waiting for it.
//
// LiveFrame is a fixed-size value (no pointer, no string). The loop publishes one per tick into a
// LiveFrameChannel, a seqlock: the writer never waits, never allocates and is never refused; a
// reader copies the frame and retries when a publish overlapped its copy, so that it never sees
// half of one tick and half of another. The frame's words are relaxed atomics, so that the
// overlapping copy is not a data race in the C++ memory model either (and ThreadSanitizer agrees).
//
// LiveFeed builds the frame from the server's state: besides the output packet, the perceived
// specific force f_x, f_y and yaw rate omega_z of the vehicle, the reference and the platform,
// through the same vestibular models and head offset the offline evaluation uses
// (EvaluationPerception; docs/perception.md).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "mpcue/config/configuration.hpp"
#include "mpcue/evaluation/evaluation_perception.hpp"
#include "mpcue/server/loop_statistics.hpp"
#include "mpcue/server/motion_server.hpp"
#include "mpcue/server/output_link.hpp"
#include "mpcue/telemetry/native_protocol.hpp"

namespace mpcue {

/// Perceived cues of one signal at the driver's head: m/s^2, m/s^2, rad/s (ISO 8855).
struct LiveCues {
  double f_x = 0.0, f_y = 0.0, omega_z = 0.0;
};

/// One tick as the live view shows it. Trivially copyable, fixed size.
struct LiveFrame {
  std::uint64_t tick = 0;  ///< control ticks since start (0: nothing published yet)
  double t = 0.0;          ///< s, the server's clock (the output packet's)
  std::uint32_t sequence = 0;
  std::uint16_t status = 0;  ///< native::OutputStatus bits of the tick's packet
  MotionState state = MotionState::kParked;
  bool input_stale = true;
  bool chain_ran = false;            ///< the cueing chain ran this tick (else vehicle cues only)
  std::array<double, kAxes> pose{};  ///< x y z (m), roll pitch yaw (rad), offsets from neutral
  std::array<double, kLegs> legs{};  ///< m (a Cartesian platform: zeros)
  LiveCues vehicle, reference, platform;                    ///< perceived, at the head
  std::array<std::uint64_t, kDecodeStatusCount> packets{};  ///< datagrams by DecodeStatus
  std::uint64_t stale_sequence = 0, watchdog_trips = 0, deadline_misses = 0;
  std::uint64_t packets_sent = 0, send_errors = 0;
  double period = 0.0;   ///< s, wake-up to wake-up of this tick (0 for the first)
  double compute = 0.0;  ///< s, MotionServer::tick of this tick
  LoopSummary window;    ///< the last one-second status window's loop figures
};
static_assert(std::is_trivially_copyable_v<LiveFrame>);

/// A single-writer seqlock holding the newest LiveFrame.
class LiveFrameChannel {
 public:
  /// The writer (one thread). Real-time: no allocation, no waiting, bounded time.
  void publish(const LiveFrame& frame) noexcept {
    std::array<std::uint64_t, kWords> words{};
    std::memcpy(words.data(), &frame, sizeof frame);
    const std::uint64_t s = sequence_.load(std::memory_order_relaxed);
    sequence_.store(s + 1, std::memory_order_relaxed);  // odd: a write in progress
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(words[i], std::memory_order_relaxed);
    sequence_.store(s + 2, std::memory_order_release);
  }

  /// Any thread: the newest frame published, whole. False (and `out` untouched) when nothing was
  /// published yet or when `attempts` copies all overlapped a publish (a writer at a rate far
  /// beyond a tick's); lock-free, never blocks the writer.
  bool read(LiveFrame& out, int attempts = 1000) const noexcept {
    for (int k = 0; k < attempts; ++k) {
      const std::uint64_t before = sequence_.load(std::memory_order_acquire);
      if (before == 0) return false;
      if (before & 1u) continue;
      std::array<std::uint64_t, kWords> words{};
      for (std::size_t i = 0; i < kWords; ++i) words[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (sequence_.load(std::memory_order_relaxed) != before) continue;
      std::memcpy(static_cast<void*>(&out), words.data(), sizeof out);  // trivially copyable
      return true;
    }
    return false;
  }

  /// Frames published so far.
  [[nodiscard]] std::uint64_t published() const noexcept {
    return sequence_.load(std::memory_order_acquire) / 2;
  }

 private:
  static constexpr std::size_t kWords = (sizeof(LiveFrame) + 7) / 8;
  std::atomic<std::uint64_t> sequence_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

/// What the loop measured of one tick, besides what the server knows.
struct LiveTickTiming {
  double period = 0.0;   ///< s since the previous wake-up (negative or 0: none)
  double compute = 0.0;  ///< s spent in MotionServer::tick
  LoopSummary window;    ///< the last status window's figures
};

/// Builds each tick's LiveFrame (perception included) and publishes it.
class LiveFeed {
 public:
  /// Set-up (allocates): the vestibular models and head offset of `config.evaluation`.
  explicit LiveFeed(const RunConfiguration& config);

  /// After MotionServer::tick: the frame of that tick into channel(). Real-time: no allocation,
  /// no exceptions, no I/O.
  void publish(const MotionServer& server, const native::OutputPacket& packet,
               const OutputCounters& output, const LiveTickTiming& timing) noexcept;

  [[nodiscard]] const LiveFrameChannel& channel() const noexcept { return channel_; }

 private:
  EvaluationPerception perception_;
  LiveFrameChannel channel_;
  LiveFrame frame_;
};

}  // namespace mpcue
