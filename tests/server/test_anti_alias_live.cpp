// The live intake's anti-aliasing (issue 9, item 5): `mpcue serve` fed a 1 kHz stream with a
// 110 Hz, 3 m/s^2 heave vibration no longer turns it into a 10 Hz heave buzz on the platform
// (newest-wins did: about 0.5 m/s^2 rms), and a stream at the control rate is cued exactly as
// the same samples offline.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/run/drive.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/server/motion_server.hpp"

namespace mpcue {
namespace {

constexpr double kPi = std::numbers::pi;

std::array<std::uint8_t, native::kInputPacketSize> packet(std::uint32_t sequence,
                                                          const VehicleSample& s) {
  std::array<std::uint8_t, native::kInputPacketSize> bytes{};
  native::encode_input({sequence, s}, bytes);
  return bytes;
}

VehicleSample driving(double t, double vibration) {
  VehicleSample s;
  s.t = t;
  s.velocity.x() = 20.0;
  s.specific_force.y() = std::sin(2 * kPi * 0.5 * t);
  s.specific_force.z() = kGravity + vibration * std::sin(2 * kPi * 110.0 * t);
  return s;
}

// Platform heave acceleration per tick, the server fed `per_tick` packets of a stream at
// 100 * per_tick Hz.
std::vector<double> heave_acceleration(double vibration, int per_tick, double seconds) {
  MotionServer server(default_configuration(), "washout",
                      resolve_platform_description("generic-mid"), ServerSettings{});
  std::vector<double> out;
  std::uint32_t sequence = 0;
  const auto ticks = static_cast<int>(seconds * 100);
  for (int k = 1; k <= ticks; ++k) {
    for (int i = per_tick - 1; i >= 0; --i) {
      const VehicleSample s = driving(0.01 * k - 0.01 * i / per_tick, vibration);
      server.receive(packet(++sequence, s));
    }
    out.push_back(server.tick(0.01 * k).pose[Axis::kHeave].acceleration);
  }
  return out;
}

TEST(LiveAntiAlias, AHighRateStreamDoesNotBuzzThePlatform) {
  const std::vector<double> with = heave_acceleration(3.0, 10, 4.0);
  const std::vector<double> without = heave_acceleration(0.0, 10, 4.0);
  double sum = 0.0;
  for (std::size_t k = 0; k < with.size(); ++k) sum += std::pow(with[k] - without[k], 2);
  EXPECT_LT(std::sqrt(sum / static_cast<double>(with.size())), 0.05);
}

TEST(LiveAntiAlias, AStreamAtTheControlRateIsCuedAsTheSameSamplesOffline) {
  RunSettings settings;
  settings.config = default_configuration();
  settings.platform = resolve_platform("generic-mid");
  std::vector<VehicleSample> samples;
  for (int k = 0; k < 300; ++k) samples.push_back(driving(0.01 * k, 1.0));
  const RunResult offline = run_offline(make_drive("x", samples, 0.01), settings);
  MotionServer server(settings.config, "washout", resolve_platform_description("generic-mid"),
                      ServerSettings{});
  for (std::size_t k = 0; k < samples.size(); ++k) {
    server.receive(packet(static_cast<std::uint32_t>(k + 1), samples[k]));
    const native::OutputPacket& live = server.tick(0.01 * static_cast<double>(k));
    for (int a = 0; a < 6; ++a) {
      const Axis axis = static_cast<Axis>(a);
      ASSERT_EQ(live.pose[axis].position, offline.ticks[k].chain.command[axis].position)
          << k << " " << a;
    }
  }
}

}  // namespace
}  // namespace mpcue
