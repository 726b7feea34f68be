// The pose in `mpcue serve`'s output packets for a hexapod (issue 9, items 8 and 12): on every
// packet, at the ticks and between them (--output-rate), the pose is the one the legs take, the
// legs are inside their strokes, and while cueing without an envelope intervention the pose is
// inside the Cartesian box (the guarantee of docs/platform.md, "What every output guarantees").
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/server/motion_server.hpp"
#include "support/hexapod_truth.hpp"
#include "support/on_the_wire.hpp"

namespace mpcue {
namespace {

using test_support::on_the_wire;

// Lateral and longitudinal 5 g steps, alternating in sign, each held 1.5 s, at 20 m/s.
VehicleSample five_g_steps(double t) {
  VehicleSample s;
  s.t = t;
  s.velocity = {20.0, 0.0, 0.0};
  const int phase = static_cast<int>(std::floor(t / 1.5));
  const double g5 = 5.0 * kGravity * ((phase / 2) % 2 == 0 ? 1.0 : -1.0);
  s.specific_force = {phase % 4 == 1 ? g5 : 0.0, phase % 4 == 3 ? g5 : 0.0, kGravity};
  s.angular_velocity = {0.0, 0.0, s.specific_force.y() / 20.0};
  return s;
}

class ServedPose : public ::testing::TestWithParam<std::string> {};

TEST_P(ServedPose, EveryPacketCarriesThePoseOfItsLegs) {
  const PlatformDescription platform = resolve_platform_description(GetParam());
  ASSERT_TRUE(platform.hexapod);
  const HexapodGeometry& g = *platform.hexapod;
  // The MPC planning in the Cartesian box, so that the steps drive the legs into the envelope
  // (planning inside the legs it does not: MpcInsideTheLegsLeavesTheEnvelopeAlone below).
  RunConfiguration config = default_configuration();
  config.mpc.workspace = "box";
  MotionServer s(config, "mpc", platform, ServerSettings{});
  const double T = s.sample_time();
  const int per_tick = 4;
  double worst = 0.0;
  std::size_t packets = 0, boxed = 0, limited = 0;
  const auto check = [&](const native::OutputPacket& p) {
    ++packets;
    ASSERT_TRUE(is_finite(p.pose));
    const LegVector L = test::leg_lengths_of(g, pose_of(p.pose));
    for (int i = 0; i < kLegs; ++i) {
      ASSERT_GE(p.leg_lengths[i], g.actuators[i].min_length - 1e-12) << packets;
      ASSERT_LE(p.leg_lengths[i], g.actuators[i].max_length + 1e-12) << packets;
      worst = std::max(worst, std::abs(L[i] - p.leg_lengths[i]));
    }
    if (p.status & native::kEnvelopeLimited) ++limited;
    if (p.state == MotionState::kCueing && !(p.status & native::kEnvelopeLimited)) {
      ++boxed;
      ASSERT_TRUE(contains(platform.limits, p.pose, 1e-9)) << packets;
    }
  };
  for (std::uint32_t k = 0; k < 2000; ++k) {
    const double t = T * k;
    std::array<std::uint8_t, native::kInputPacketSize> bytes{};
    native::encode_input({k + 1, five_g_steps(t)}, bytes);
    s.receive(bytes);
    check(on_the_wire(s.tick(t)));
    for (int j = 1; j < per_tick; ++j)
      check(on_the_wire(s.extrapolate(t + T * j / per_tick, T * j / per_tick)));
  }
  EXPECT_LT(worst, 1e-6) << "m: a packet's pose is not the pose its legs take";
  EXPECT_GT(boxed, 500u);
  EXPECT_GT(limited, 50u);  // the steps drive the legs into the envelope
}

TEST_P(ServedPose, MpcInsideTheLegsLeavesTheEnvelopeAlone) {
  // The same 5 g steps served with the default MPC, which plans inside the legs (docs/mpc.md,
  // "Leg constraints"): the envelope alters at most 1 % of the ticks, the legs stay inside.
  const PlatformDescription platform = resolve_platform_description(GetParam());
  const HexapodGeometry& g = *platform.hexapod;
  MotionServer s(default_configuration(), "mpc", platform, ServerSettings{});
  std::size_t limited = 0;
  constexpr std::uint32_t kTicks = 2000;
  for (std::uint32_t k = 0; k < kTicks; ++k) {
    const double t = s.sample_time() * k;
    std::array<std::uint8_t, native::kInputPacketSize> bytes{};
    native::encode_input({k + 1, five_g_steps(t)}, bytes);
    s.receive(bytes);
    const native::OutputPacket p = on_the_wire(s.tick(t));
    for (int i = 0; i < kLegs; ++i) {
      ASSERT_GE(p.leg_lengths[i], g.actuators[i].min_length - 1e-12) << k;
      ASSERT_LE(p.leg_lengths[i], g.actuators[i].max_length + 1e-12) << k;
    }
    if (p.status & native::kEnvelopeLimited) ++limited;
  }
  EXPECT_LE(limited, kTicks / 100);
}

INSTANTIATE_TEST_SUITE_P(Hexapods, ServedPose, ::testing::Values("generic-hexapod", "dim-hexapod"));

}  // namespace
}  // namespace mpcue
