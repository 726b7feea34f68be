#pragma once
// What `mpcue serve` needs of the operating system to keep a fixed rate: a monotonic clock, an
// absolute sleep (so that the schedule does not drift by the loop's own run time), and, with
// --realtime, memory locked (no page fault in the loop) and the loop's thread under SCHED_FIFO.
// Linux/POSIX only.

#include <atomic>

namespace mpcue {

/// s on CLOCK_MONOTONIC (no jumps when the wall clock is set). Real-time.
[[nodiscard]] double monotonic_time() noexcept;

/// Sleeps until monotonic_time() reaches `t` (at once if it has), on an absolute schedule
/// (clock_nanosleep, TIMER_ABSTIME). A signal that sets `interrupt` ends the sleep early; any
/// other signal resumes it. Real-time.
void sleep_until(double t, const std::atomic<bool>& interrupt) noexcept;

/// Real-time scheduling of the calling thread; threads started before keep normal priority (the
/// status reporter: start it first).
struct RealTimeSettings {
  int priority = 50;  ///< SCHED_FIFO priority, 1..99
};

/// Locks the process's memory (mlockall, current and future pages) and runs the calling thread
/// under SCHED_FIFO at `settings.priority`. Set-up: throws std::invalid_argument for a priority
/// outside [1, 99] and std::runtime_error, saying what to do, when the system refuses.
void enter_real_time(const RealTimeSettings& settings);

}  // namespace mpcue
