// Example 1: the cueing chain inside a simulator's loop, tick by tick (docs/library.md).
//
// A driving simulator computes its car's motion every control period and asks mpcue where to put
// the motion platform. Here the "simulator" is a few lines: a car at 20 m/s that drives straight,
// takes a steady left turn (yaw rate 0.3 rad/s from t = 2 s to 6 s) and drives straight again.
// Each tick it hands mpcue one VehicleSample (body axes, ISO 8855, SI; specific force f = a - g)
// and gets back the platform command, always inside the platform's limits.
//
//   01_simulator_loop [mpc|washout]
//
// Set-up (the constructor) may allocate and throw; tick() never does: it is real-time safe.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "mpcue/config/configuration.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/version.hpp"

namespace {

// The simulator's car: yaw rate r (rad/s) at time t; at speed v its lateral specific force in a
// steady turn is v r (centripetal, to the left for r > 0).
constexpr double kSpeed = 20.0;  // m/s
double yaw_rate(double t) { return t >= 2.0 && t < 6.0 ? 0.3 : 0.0; }

}  // namespace

int main(int argc, char** argv) {
  const std::string algorithm = argc > 1 ? argv[1] : "mpc";
  try {
    // Set-up, once: the defaults of `mpcue config`, a platform preset, an algorithm.
    const mpcue::RunConfiguration config = mpcue::default_configuration();
    const mpcue::PlatformLimits platform = mpcue::platform_preset("generic-mid");
    mpcue::MotionCueingChain chain(config.input_limits, config.preprocessing,
                                   mpcue::make_algorithm(algorithm, config, platform), platform,
                                   config.sample_time);
    std::printf("mpcue %s, %s on %s, control period %.0f ms\n", mpcue::kVersion, algorithm.c_str(),
                platform.name.c_str(), 1e3 * config.sample_time);
    std::printf("     t   car f_y   car r  platform y    roll   (m/s^2, rad/s, m, rad)\n");

    const int ticks = static_cast<int>(std::lround(10.0 / config.sample_time));
    int inside = 0;
    double peak_roll = 0.0, peak_sway = 0.0;
    std::vector<double> tick_us;
    tick_us.reserve(static_cast<std::size_t>(ticks));
    mpcue::PlatformCommand last;
    for (int k = 0; k < ticks; ++k) {
      // The simulator's step: the car's motion at the head, body axes.
      mpcue::VehicleSample sample;
      sample.t = k * config.sample_time;
      const double r = yaw_rate(sample.t);
      sample.velocity = {kSpeed, 0.0, 0.0};
      sample.angular_velocity = {0.0, 0.0, r};
      sample.specific_force = {0.0, kSpeed * r, mpcue::kGravity};

      // mpcue's step: one call per control period.
      const auto start = std::chrono::steady_clock::now();
      const mpcue::ChainTick& out = chain.tick(sample);
      tick_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count());

      // The platform's step: send out.command to the motion controller (here: print it).
      const mpcue::PlatformCommand& command = out.command;
      if (mpcue::contains(platform, command)) ++inside;
      peak_roll = std::max(peak_roll, command[mpcue::Axis::kRoll].position);
      peak_sway = std::max(peak_sway, std::abs(command[mpcue::Axis::kSway].position));
      if (k % 50 == 0) {
        std::printf("%6.2f %9.3f %7.3f %11.4f %7.4f\n", sample.t, sample.specific_force.y(), r,
                    command[mpcue::Axis::kSway].position, command[mpcue::Axis::kRoll].position);
      }
      last = command;
    }

    std::sort(tick_us.begin(), tick_us.end());
    double end_offset = 0.0;  // how far from neutral the platform ends, m or rad
    for (const mpcue::AxisState& axis : last.axes)
      end_offset = std::max(end_offset, std::abs(axis.position));
    std::printf("ticks: %d, commands inside the limits: %d\n", ticks, inside);
    std::printf("peak roll in the left turn: %.4f rad (positive: tilted to give f_y > 0)\n",
                peak_roll);
    std::printf("peak |sway|: %.4f m of %.4f m\n", peak_sway,
                platform[mpcue::Axis::kSway].max_position);
    std::printf("largest offset from neutral at the end: %.4f\n", end_offset);
    std::printf("limit hits: %llu\n", static_cast<unsigned long long>(chain.limit_hits().ticks));
    std::printf("tick time: median %.1f us, max %.1f us\n", tick_us[tick_us.size() / 2],
                tick_us.back());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "01_simulator_loop: %s\n", e.what());
    return 1;
  }
  return 0;
}
