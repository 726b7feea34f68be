#include "mpcue/server/real_time.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

namespace mpcue {

double monotonic_time() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void sleep_until(double t, const std::atomic<bool>& interrupt) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(t));
  ts.tv_nsec = static_cast<long>((t - std::floor(t)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (interrupt.load()) return;
  }
}

void enter_real_time(const RealTimeSettings& settings) {
  const int priority = settings.priority;
  if (priority < 1 || priority > 99)
    throw std::invalid_argument(
        fmt::format("SCHED_FIFO priority {} is not in [1, 99]", settings.priority));
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    throw std::runtime_error(
        fmt::format("mlockall failed ({}); raise the locked-memory limit (ulimit -l, memlock in "
                    "/etc/security/limits.conf) or run with CAP_IPC_LOCK",
                    std::strerror(errno)));
  sched_param param{};
  param.sched_priority = priority;
  if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); err != 0)
    throw std::runtime_error(fmt::format(
        "SCHED_FIFO priority {} refused ({}); run as root, with CAP_SYS_NICE, or allow rtprio in "
        "/etc/security/limits.conf",
        priority, std::strerror(err)));
}

}  // namespace mpcue
