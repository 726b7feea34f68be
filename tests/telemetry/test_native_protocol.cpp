// mpcue's native protocol: decoding hand-built packets laid out as docs/protocol.md documents,
// the encoders' bytes at the documented offsets, and every rejection reason.

#include "mpcue/telemetry/native_protocol.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "support/allocation_counter.hpp"
#include "telemetry/packet_bytes.hpp"

namespace mpcue {
namespace {

using test_packets::Bytes;

// A packet as the documentation's table describes it: a car braking (f_x < 0) in a left turn.
Bytes documented_input() {
  Bytes b(144);
  b.text(0, "MPCI").put<std::uint16_t>(4, 1).put<std::uint16_t>(6, 0b110).put<std::uint32_t>(8, 42);
  b.put(16, 12.5);
  b.put(24, -4.0).put(32, 6.0).put(40, 9.9);       // specific force
  b.put(48, 0.01).put(56, -0.02).put(64, 0.3);     // p q r
  b.put(72, 25.0).put(80, -0.7).put(88, 0.05);     // velocity
  b.put(96, 0.1).put(104, 0.2).put(112, -0.3);     // angular acceleration
  b.put(120, 0.02).put(128, -0.01).put(136, 1.5);  // roll pitch yaw
  return b;
}

TEST(NativeProtocol, DecodesTheDocumentedInputLayout) {
  native::InputPacket p;
  ASSERT_EQ(native::decode_input(documented_input().data, p), DecodeStatus::kOk);
  EXPECT_EQ(p.sequence, 42u);
  const VehicleSample& s = p.sample;
  EXPECT_EQ(s.t, 12.5);
  EXPECT_EQ(s.specific_force, Eigen::Vector3d(-4.0, 6.0, 9.9));
  EXPECT_EQ(s.angular_velocity, Eigen::Vector3d(0.01, -0.02, 0.3));
  EXPECT_EQ(s.velocity, Eigen::Vector3d(25.0, -0.7, 0.05));
  EXPECT_EQ(s.angular_acceleration, Eigen::Vector3d(0.1, 0.2, -0.3));
  EXPECT_EQ(s.attitude, Eigen::Vector3d(0.02, -0.01, 1.5));
  EXPECT_FALSE(s.paused);
  EXPECT_TRUE(s.has_attitude);
  EXPECT_TRUE(s.has_angular_acceleration);
}

TEST(NativeProtocol, FlagsSayWhichFieldsAreValid) {
  Bytes b = documented_input();
  b.put<std::uint16_t>(6, 0b1 | 0xF000);  // paused, no attitude, reserved bits ignored
  b.put(120, std::numeric_limits<double>::quiet_NaN());  // an undeclared field may be garbage
  native::InputPacket p;
  ASSERT_EQ(native::decode_input(b.data, p), DecodeStatus::kOk);
  EXPECT_TRUE(p.sample.paused);
  EXPECT_FALSE(p.sample.has_attitude);
  EXPECT_FALSE(p.sample.has_angular_acceleration);
  EXPECT_EQ(p.sample.attitude, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.sample.angular_acceleration, Eigen::Vector3d::Zero());
}

TEST(NativeProtocol, EncodesInputAtTheDocumentedOffsets) {
  native::InputPacket p;
  p.sequence = 7;
  p.sample.t = 3.25;
  p.sample.specific_force = {1.0, 2.0, 9.81};
  p.sample.angular_velocity = {0.1, 0.2, 0.3};
  p.sample.velocity = {30.0, 1.0, 0.0};
  p.sample.paused = true;
  p.sample.has_attitude = true;
  p.sample.attitude = {0.05, 0.06, -2.0};
  Bytes b(144);
  native::encode_input(p, std::span<std::uint8_t, 144>(b.data.data(), 144));
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(b.data.data()), 4), "MPCI");
  EXPECT_EQ(b.get<std::uint16_t>(4), 1);
  EXPECT_EQ(b.get<std::uint16_t>(6), 0b011);
  EXPECT_EQ(b.get<std::uint32_t>(8), 7u);
  EXPECT_EQ(b.get<std::uint32_t>(12), 0u);
  EXPECT_EQ(b.get<double>(16), 3.25);
  EXPECT_EQ(b.get<double>(40), 9.81);
  EXPECT_EQ(b.get<double>(64), 0.3);
  EXPECT_EQ(b.get<double>(72), 30.0);
  EXPECT_EQ(b.get<double>(96), 0.0);  // no angular acceleration declared: zero on the wire
  EXPECT_EQ(b.get<double>(136), -2.0);
  native::InputPacket back;
  ASSERT_EQ(native::decode_input(b.data, back), DecodeStatus::kOk);
  EXPECT_EQ(back.sample.specific_force, p.sample.specific_force);
  EXPECT_EQ(back.sample.attitude, p.sample.attitude);
  EXPECT_TRUE(back.sample.paused);
}

// Version 2 as the documentation's table lays it out: version 1's 144 bytes with version 2 in
// the version field, then the world position, the lap distance and the distance travelled.
Bytes documented_input_v2(std::uint16_t flags) {
  Bytes v1 = documented_input();
  Bytes b(184);
  std::copy(v1.data.begin(), v1.data.end(), b.data.begin());
  b.put<std::uint16_t>(4, 2).put<std::uint16_t>(6, flags);
  b.put(144, 612.5).put(152, -1203.25).put(160, 4.75);  // x y z, m
  b.put(168, 1534.0);                                   // lap distance, m
  b.put(176, 9876.5);                                   // distance travelled, m
  return b;
}

TEST(NativeProtocol, Version1StillDecodesWithoutAPosition) {
  native::InputPacket p;
  ASSERT_EQ(native::decode_input(documented_input().data, p), DecodeStatus::kOk);
  EXPECT_FALSE(p.sample.has_position);
  EXPECT_FALSE(p.sample.has_lap_distance);
  EXPECT_FALSE(p.sample.has_distance_travelled);
  // Bits 3-5 are reserved in version 1: set, they declare nothing.
  Bytes b = documented_input();
  b.put<std::uint16_t>(6, 0b111110);
  ASSERT_EQ(native::decode_input(b.data, p), DecodeStatus::kOk);
  EXPECT_FALSE(p.sample.has_position);
  EXPECT_FALSE(p.sample.has_lap_distance);
  EXPECT_FALSE(p.sample.has_distance_travelled);
  EXPECT_EQ(p.sample.position, Eigen::Vector3d::Zero());
}

TEST(NativeProtocol, Version2DecodesThePositionAndDistances) {
  native::InputPacket p;
  ASSERT_EQ(native::decode_input(documented_input_v2(0b111110).data, p), DecodeStatus::kOk);
  const VehicleSample& s = p.sample;
  EXPECT_EQ(p.sequence, 42u);
  EXPECT_EQ(s.specific_force, Eigen::Vector3d(-4.0, 6.0, 9.9));  // the version 1 part as before
  EXPECT_EQ(s.attitude, Eigen::Vector3d(0.02, -0.01, 1.5));
  EXPECT_TRUE(s.has_position);
  EXPECT_EQ(s.position, Eigen::Vector3d(612.5, -1203.25, 4.75));
  EXPECT_TRUE(s.has_lap_distance);
  EXPECT_EQ(s.lap_distance, 1534.0);
  EXPECT_TRUE(s.has_distance_travelled);
  EXPECT_EQ(s.distance_travelled, 9876.5);

  // Each flag alone: undeclared fields are zero whatever the bytes say.
  ASSERT_EQ(native::decode_input(documented_input_v2(0b001110).data, p), DecodeStatus::kOk);
  EXPECT_TRUE(p.sample.has_position);
  EXPECT_FALSE(p.sample.has_lap_distance);
  EXPECT_EQ(p.sample.lap_distance, 0.0);
  EXPECT_FALSE(p.sample.has_distance_travelled);
  ASSERT_EQ(native::decode_input(documented_input_v2(0b010110).data, p), DecodeStatus::kOk);
  EXPECT_FALSE(p.sample.has_position);
  EXPECT_EQ(p.sample.position, Eigen::Vector3d::Zero());
  EXPECT_TRUE(p.sample.has_lap_distance);
  EXPECT_EQ(p.sample.lap_distance, 1534.0);
}

TEST(NativeProtocol, Version2RejectsBadPositionsOnlyWhereDeclared) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto status_of = [](const Bytes& b) {
    native::InputPacket p;
    p.sequence = 999;
    const DecodeStatus s = native::decode_input(b.data, p);
    if (s != DecodeStatus::kOk) {
      EXPECT_EQ(p.sequence, 999u);
    }
    return s;
  };
  EXPECT_EQ(status_of(documented_input_v2(0b111110).put(152, nan)), DecodeStatus::kNonFinite);
  EXPECT_EQ(status_of(documented_input_v2(0b111110).put(144, 2e7)), DecodeStatus::kAbsurd);
  EXPECT_EQ(status_of(documented_input_v2(0b111110).put(168, nan)), DecodeStatus::kNonFinite);
  EXPECT_EQ(status_of(documented_input_v2(0b111110).put(176, -1e9)), DecodeStatus::kAbsurd);
  // Not declared: garbage there is not read.
  EXPECT_EQ(status_of(documented_input_v2(0b000110).put(152, nan).put(168, nan)),
            DecodeStatus::kOk);
  Bytes longer = documented_input_v2(0);
  longer.data.push_back(0);
  EXPECT_EQ(status_of(longer), DecodeStatus::kTooLong);
  Bytes shorter = documented_input_v2(0);
  shorter.data.pop_back();
  EXPECT_EQ(status_of(shorter), DecodeStatus::kTooShort);
  // 184 bytes saying version 1: a version 1 packet with 40 bytes too many.
  EXPECT_EQ(status_of(documented_input_v2(0).put<std::uint16_t>(4, 1)), DecodeStatus::kTooLong);
}

TEST(NativeProtocol, EncodesVersion2AtTheDocumentedOffsets) {
  native::InputPacket p;
  p.sequence = 9;
  p.sample.t = 1.5;
  p.sample.velocity = {30.0, 1.0, 0.0};
  p.sample.has_position = true;
  p.sample.position = {-5.5, 7.25, 0.125};
  p.sample.has_distance_travelled = true;
  p.sample.distance_travelled = 42.5;
  p.sample.lap_distance = 99.0;  // not declared: not sent
  Bytes b(184);
  native::encode_input(p, std::span<std::uint8_t, 184>(b.data.data(), 184));
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(b.data.data()), 4), "MPCI");
  EXPECT_EQ(b.get<std::uint16_t>(4), 2);
  EXPECT_EQ(b.get<std::uint16_t>(6), 0b101000);
  EXPECT_EQ(b.get<std::uint32_t>(8), 9u);
  EXPECT_EQ(b.get<double>(16), 1.5);
  EXPECT_EQ(b.get<double>(72), 30.0);
  EXPECT_EQ(b.get<double>(144), -5.5);
  EXPECT_EQ(b.get<double>(152), 7.25);
  EXPECT_EQ(b.get<double>(160), 0.125);
  EXPECT_EQ(b.get<double>(168), 0.0);
  EXPECT_EQ(b.get<double>(176), 42.5);
  // Version 1 from the same sample: 144 bytes, version 1, no position flags.
  Bytes v1(144);
  native::encode_input(p, std::span<std::uint8_t, 144>(v1.data.data(), 144));
  EXPECT_EQ(v1.get<std::uint16_t>(4), 1);
  EXPECT_EQ(v1.get<std::uint16_t>(6), 0);
}

// Every reason, each leaving the caller's packet untouched.
TEST(NativeProtocol, RejectsBadInputWithItsReasonAndLeavesTheOutputAlone) {
  auto status_of = [](const Bytes& b) {
    native::InputPacket p;
    p.sequence = 999;
    const DecodeStatus s = native::decode_input(b.data, p);
    if (s != DecodeStatus::kOk) {
      EXPECT_EQ(p.sequence, 999u) << to_string(s);
    }
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(status_of(Bytes(0)), DecodeStatus::kTooShort);
  EXPECT_EQ(status_of(Bytes(3)), DecodeStatus::kTooShort);
  Bytes shorter = documented_input();
  shorter.data.pop_back();
  EXPECT_EQ(status_of(shorter), DecodeStatus::kTooShort);
  Bytes longer = documented_input();
  longer.data.push_back(0);
  EXPECT_EQ(status_of(longer), DecodeStatus::kTooLong);
  EXPECT_EQ(status_of(documented_input().text(0, "MPCO")), DecodeStatus::kBadMagic);
  EXPECT_EQ(status_of(documented_input().put<std::uint16_t>(4, 3)), DecodeStatus::kBadVersion);
  // Version 2 is 184 bytes: 144 saying version 2 is a truncated version 2 packet.
  EXPECT_EQ(status_of(documented_input().put<std::uint16_t>(4, 2)), DecodeStatus::kTooShort);
  EXPECT_EQ(status_of(documented_input().put<std::uint16_t>(4, 0)), DecodeStatus::kBadVersion);
  EXPECT_EQ(status_of(documented_input().put(16, nan)), DecodeStatus::kNonFinite);
  EXPECT_EQ(status_of(documented_input().put(40, inf)), DecodeStatus::kNonFinite);
  EXPECT_EQ(status_of(documented_input().put(136, -inf)), DecodeStatus::kNonFinite);
  EXPECT_EQ(status_of(documented_input().put(24, 1e6)), DecodeStatus::kAbsurd);    // 100 000 g
  EXPECT_EQ(status_of(documented_input().put(64, 100.0)), DecodeStatus::kAbsurd);  // 16 rev/s
  EXPECT_EQ(status_of(documented_input().put(72, -1e4)), DecodeStatus::kAbsurd);
  EXPECT_EQ(status_of(documented_input().put(120, 4.0)), DecodeStatus::kAbsurd);  // roll > pi
  EXPECT_EQ(status_of(documented_input().put(16, 1e12)), DecodeStatus::kAbsurd);
  // Just inside the bounds is motion, not garbage.
  EXPECT_EQ(status_of(documented_input().put(24, -199.0)), DecodeStatus::kOk);
}

TEST(NativeProtocol, DecodingDoesNotAllocate) {
  const Bytes good = documented_input();
  const Bytes bad = Bytes(10);
  native::InputPacket p;
  TelemetrySample t;
  const long before = test_support::allocations();
  for (int i = 0; i < 100; ++i) {
    (void)native::decode_input(good.data, p);
    (void)native::decode_input(bad.data, p);
    (void)decode_native_telemetry(good.data, t);
  }
  EXPECT_EQ(test_support::allocations(), before);
}

ActuatorCommand sample_command() {
  ActuatorCommand c;
  for (int a = 0; a < kAxes; ++a) {
    c.pose.axes[a] = {0.01 * (a + 1), -0.1 * (a + 1), 1.0 * (a + 1)};
  }
  for (int i = 0; i < kLegs; ++i) c.legs[i].length = 0.9 + 0.01 * i;
  c.limited = true;
  return c;
}

TEST(NativeProtocol, EncodesOutputAtTheDocumentedOffsets) {
  const native::OutputPacket out =
      native::make_output(11, 4.5, sample_command(), MotionState::kCueing, native::kInputStale);
  Bytes b(216);
  native::encode_output(out, std::span<std::uint8_t, 216>(b.data.data(), 216));
  EXPECT_EQ(std::string_view(reinterpret_cast<const char*>(b.data.data()), 4), "MPCO");
  EXPECT_EQ(b.get<std::uint16_t>(4), 1);
  EXPECT_EQ(b.get<std::uint16_t>(6), 0b11);  // envelope limited (from the command) + input stale
  EXPECT_EQ(b.get<std::uint32_t>(8), 11u);
  EXPECT_EQ(b.data[12], 2);  // cueing
  EXPECT_EQ(b.get<double>(16), 4.5);
  // Axis a at 24 + 24 a: position, velocity, acceleration.
  EXPECT_EQ(b.get<double>(24), 0.01);                      // surge position
  EXPECT_DOUBLE_EQ(b.get<double>(24 + 24 * 2 + 8), -0.3);  // heave velocity
  EXPECT_EQ(b.get<double>(24 + 24 * 5 + 16), 6.0);         // yaw acceleration
  EXPECT_EQ(b.get<double>(168), 0.9);                      // leg 1
  EXPECT_DOUBLE_EQ(b.get<double>(168 + 8 * 5), 0.95);      // leg 6

  native::OutputPacket back;
  ASSERT_EQ(native::decode_output(b.data, back), DecodeStatus::kOk);
  EXPECT_EQ(back.sequence, 11u);
  EXPECT_EQ(back.state, MotionState::kCueing);
  EXPECT_EQ(back.pose.axes[4].velocity, -0.5);
  EXPECT_DOUBLE_EQ(back.leg_lengths[3], 0.93);
}

TEST(NativeProtocol, MotionStatesHaveFixedWireNumbers) {
  EXPECT_EQ(native::to_wire(MotionState::kParked), native::WireMotionState{0});
  EXPECT_EQ(native::to_wire(MotionState::kStarting), native::WireMotionState{1});
  EXPECT_EQ(native::to_wire(MotionState::kCueing), native::WireMotionState{2});
  EXPECT_EQ(native::to_wire(MotionState::kParking), native::WireMotionState{3});
  EXPECT_EQ(native::to_wire(MotionState::kEmergencyStop), native::WireMotionState{4});
  EXPECT_EQ(native::to_wire(MotionState::kStopped), native::WireMotionState{5});
  for (int s = 0; s <= 5; ++s) {
    const auto w = static_cast<native::WireMotionState>(s);
    EXPECT_EQ(native::to_wire(native::from_wire(w)), w);
  }
}

TEST(NativeProtocol, RejectsBadOutputPackets) {
  Bytes b(216);
  native::encode_output(native::make_output(1, 0.0, sample_command(), MotionState::kParked, 0),
                        std::span<std::uint8_t, 216>(b.data.data(), 216));
  native::OutputPacket p;
  EXPECT_EQ(native::decode_output(std::span(b.data).first(215), p), DecodeStatus::kTooShort);
  Bytes state = b;
  state.data[12] = 6;
  EXPECT_EQ(native::decode_output(state.data, p), DecodeStatus::kAbsurd);
  Bytes leg = b;
  leg.put(168 + 16, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(native::decode_output(leg.data, p), DecodeStatus::kNonFinite);
  Bytes magic = b;
  magic.text(0, "MPCI");
  EXPECT_EQ(native::decode_output(magic.data, p), DecodeStatus::kBadMagic);
}

TEST(DecodeCounters, CountsEachReason) {
  DecodeCounters c;
  c.record(DecodeStatus::kOk);
  c.record(DecodeStatus::kOk);
  c.record(DecodeStatus::kTooShort);
  c.record(DecodeStatus::kAbsurd);
  EXPECT_EQ(c.accepted(), 2u);
  EXPECT_EQ(c.rejected(), 2u);
  EXPECT_EQ(c.total(), 4u);
  EXPECT_EQ(c[DecodeStatus::kAbsurd], 1u);
  EXPECT_EQ(c[DecodeStatus::kBadMagic], 0u);
  EXPECT_STREQ(to_string(DecodeStatus::kNonFinite), "non_finite");
}

}  // namespace
}  // namespace mpcue
