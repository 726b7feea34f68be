// The simulator adapters: physical sign tests on synthesised packets (bytes at the offsets each
// format's published layout gives), a recorded TORCS lap sent as live datagrams, and the
// rejection of malformed packets.

#include "mpcue/telemetry/telemetry_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpcue/telemetry/beamng.hpp"
#include "mpcue/telemetry/forza.hpp"
#include "mpcue/telemetry/torcs.hpp"
#include "support/allocation_counter.hpp"
#include "telemetry/packet_bytes.hpp"

namespace mpcue {
namespace {

using test_packets::Bytes;
constexpr double kTol = 1e-4;  // float32 on the wire

TelemetrySample decoded(std::string_view format, const Bytes& b) {
  TelemetrySample s;
  const DecodeStatus status = make_telemetry_adapter(format)->decode(b.data, s);
  EXPECT_EQ(status, DecodeStatus::kOk) << format << ": " << to_string(status);
  return s;
}

TEST(TelemetryAdapters, FactoryKnowsEveryFormatAndNamesThemOnError) {
  for (std::string_view name : telemetry_format_names()) {
    EXPECT_EQ(make_telemetry_adapter(name)->name(), name);
  }
  EXPECT_EQ(telemetry_format_names().size(), 4u);
  try {
    (void)make_telemetry_adapter("rfactor");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rfactor"), std::string::npos);
    for (std::string_view name : telemetry_format_names()) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

// ---- TORCS: 19 float32 (t x y z roll pitch yaw vx vy vz p q r ax ay az pdot qdot rdot) ----
struct Torcs {
  std::array<float, 19> v{};
  float& operator[](std::string_view column) {
    for (std::size_t i = 0; i < kTorcsColumns.size(); ++i) {
      if (kTorcsColumns[i] == column) return v[i];
    }
    throw std::out_of_range(std::string(column));
  }
  Bytes bytes() const {
    Bytes b(76);
    for (std::size_t i = 0; i < v.size(); ++i) b.put(4 * i, v[i]);
    return b;
  }
};

TEST(TorcsTelemetry, AtRestTheDriverFeelsOneG) {
  Torcs p;
  p["t"] = 1.5f;
  const VehicleSample s = decoded("torcs", p.bytes()).vehicle;
  EXPECT_NEAR(s.specific_force.z(), kGravity, kTol);
  EXPECT_NEAR(s.specific_force.head<2>().norm(), 0.0, kTol);
  EXPECT_NEAR(s.t, 1.5, 1e-6);
}

TEST(TorcsTelemetry, SignsOfAcceleratingTurningLeftAndNoseUp) {
  Torcs accelerating;
  accelerating["ax"] = 3.0f;
  EXPECT_NEAR(decoded("torcs", accelerating.bytes()).vehicle.specific_force.x(), 3.0, kTol);

  // Left turn at 20 m/s, yaw rate 0.5 rad/s: centripetal acceleration 10 m/s^2 to the left.
  Torcs left;
  left["vx"] = 20.0f;
  left["r"] = 0.5f;
  left["ay"] = 10.0f;
  const VehicleSample l = decoded("torcs", left.bytes()).vehicle;
  EXPECT_GT(l.angular_velocity.z(), 0.4);
  EXPECT_NEAR(l.specific_force.y(), 10.0, kTol);
  EXPECT_NEAR(l.velocity.x(), 20.0, kTol);

  // Nose up 0.1 rad at rest (ISO pitch < 0): gravity presses the driver into the seat back.
  Torcs nose_up;
  nose_up["pitch"] = -0.1f;
  nose_up["q"] = -0.2f;
  const VehicleSample n = decoded("torcs", nose_up.bytes()).vehicle;
  EXPECT_NEAR(n.specific_force.x(), kGravity * std::sin(0.1), kTol);
  EXPECT_LT(n.attitude.y(), 0.0);
  EXPECT_LT(n.angular_velocity.y(), 0.0);
}

TEST(TorcsTelemetry, RejectsMalformedDatagrams) {
  TelemetrySample s;
  Torcs p;
  Bytes b = p.bytes();
  b.data.pop_back();
  EXPECT_EQ(decode_torcs_telemetry(b.data, s), DecodeStatus::kTooShort);
  b.data.resize(77);
  EXPECT_EQ(decode_torcs_telemetry(b.data, s), DecodeStatus::kTooLong);
  Torcs nan;
  nan["x"] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(decode_torcs_telemetry(nan.bytes().data, s), DecodeStatus::kNonFinite);
  Torcs spike;
  spike["az"] = 5000.0f;
  EXPECT_EQ(decode_torcs_telemetry(spike.bytes().data, s), DecodeStatus::kAbsurd);
}

// The world position is columns 2-4 (bytes 4, 8, 12), in TORCS's world frame, which is ISO's.
TEST(TorcsTelemetry, CarriesTheWorldPosition) {
  Torcs p;
  p["x"] = 602.75f;
  p["y"] = -1167.5f;
  p["z"] = 4.125f;
  Bytes b = p.bytes();
  EXPECT_EQ(b.get<float>(4), 602.75f);  // the documented offset, independently of the code
  const VehicleSample s = decoded("torcs", b).vehicle;
  EXPECT_TRUE(s.has_position);
  EXPECT_EQ(s.position, Eigen::Vector3d(602.75, -1167.5, 4.125));
  EXPECT_FALSE(s.has_lap_distance);  // the recorder sends none
  // An absurd position is dropped, the motion kept (it was accepted before positions were read).
  Torcs far;
  far["x"] = 1e30f;
  const VehicleSample f = decoded("torcs", far.bytes()).vehicle;
  EXPECT_FALSE(f.has_position);
  EXPECT_NEAR(f.specific_force.z(), kGravity, kTol);
}

// The recorded lap (data/), each row sent as the live datagram: the sample keeps the physics
// of the lap (eq. 12 of the paper: lateral specific force ~ v_x r in steady cornering).
TEST(TorcsTelemetry, RecordedLapAsLiveDatagramsKeepsItsPhysics) {
  std::ifstream in(std::string(MPCUE_DATA_DIR) + "/torcs_forza_berniw_100hz.csv");
  ASSERT_TRUE(in) << "the repository's TORCS lap (data/) is missing";
  std::string line;
  std::getline(in, line);  // header
  const auto adapter = make_telemetry_adapter("torcs");
  double sum_fz = 0, sxy = 0, sxx = 0, syy = 0, sx = 0, sy = 0;
  int n = 0;
  while (std::getline(in, line)) {
    Torcs p;
    std::stringstream row(line);
    std::string cell;
    for (std::size_t i = 0; i < 19 && std::getline(row, cell, ','); ++i) p.v[i] = std::stof(cell);
    TelemetrySample s;
    if (adapter->decode(p.bytes().data, s) != DecodeStatus::kOk) continue;  // kerb spikes
    const double fy = s.vehicle.specific_force.y();
    const double vr = s.vehicle.velocity.x() * s.vehicle.angular_velocity.z();
    sum_fz += s.vehicle.specific_force.z();
    sx += fy, sy += vr, sxy += fy * vr, sxx += fy * fy, syy += vr * vr;
    ++n;
  }
  ASSERT_GT(n, 1000);
  const double corr = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
  EXPECT_GT(corr, 0.9);
  EXPECT_NEAR(sum_fz / n, kGravity, 0.5);
}

// ---- Forza Data Out, Sled part: local X right, Y up, Z forward ----
Bytes forza(std::size_t size = 232) {
  Bytes b(size);
  b.put<std::int32_t>(0, 1).put<std::uint32_t>(4, 123456);
  return b;
}

TEST(ForzaTelemetry, AtRestTheDriverFeelsOneG) {
  const TelemetrySample s = decoded("forza", forza());
  EXPECT_NEAR(s.vehicle.specific_force.z(), kGravity, kTol);
  EXPECT_NEAR(s.vehicle.specific_force.head<2>().norm(), 0.0, kTol);
  EXPECT_FALSE(s.vehicle.paused);
  EXPECT_TRUE(s.has_sequence);
  EXPECT_EQ(s.sequence, 123456u);
  EXPECT_NEAR(s.vehicle.t, 123.456, 1e-9);
}

TEST(ForzaTelemetry, SignsOfAcceleratingTurningLeftAndNoseUp) {
  // Forward acceleration is +Z, forward velocity +Z.
  const VehicleSample a = decoded("forza", forza().put(28, 3.0f).put(40, 20.0f)).vehicle;
  EXPECT_NEAR(a.specific_force.x(), 3.0, kTol);
  EXPECT_NEAR(a.velocity.x(), 20.0, kTol);
  // Left turn: acceleration towards the left is -X; yaw left about Y up is negative under the
  // left-hand rule.
  const VehicleSample l = decoded("forza", forza().put(20, -10.0f).put(48, -0.5f)).vehicle;
  EXPECT_NEAR(l.specific_force.y(), 10.0, kTol);
  EXPECT_NEAR(l.angular_velocity.z(), 0.5, kTol);
  // Nose up: about X right, the left-hand rule turns forward (Z) up for a negative angle.
  const VehicleSample n = decoded("forza", forza().put(60, -0.1f).put(44, -0.2f)).vehicle;
  EXPECT_NEAR(n.specific_force.x(), kGravity * std::sin(0.1), kTol);
  EXPECT_LT(n.attitude.y(), 0.0);
  EXPECT_LT(n.angular_velocity.y(), 0.0);
  // Right side down (roll right): about Z forward, X right goes down for a negative angle.
  const VehicleSample r = decoded("forza", forza().put(64, -0.1f)).vehicle;
  EXPECT_GT(r.attitude.x(), 0.0);
  EXPECT_NEAR(r.specific_force.y(), kGravity * std::sin(0.1), kTol);
}

TEST(ForzaTelemetry, RaceOffIsPausedAndEveryVariantIsRead) {
  EXPECT_TRUE(decoded("forza", forza().put<std::int32_t>(0, 0)).vehicle.paused);
  for (std::size_t size : {232u, 311u, 324u, 331u}) {
    EXPECT_NEAR(decoded("forza", forza(size).put(28, 2.0f)).vehicle.specific_force.x(), 2.0, kTol);
  }
}

// The Dash tail (Turn 10's documentation): PositionX, Y, Z at its start and DistanceTraveled
// 48 bytes on (after Speed, Power, Torque, TireTemp x4, Boost, Fuel); the tail starts at 232 in
// FM7's 311-byte and FM2023's 331-byte packets, at 244 in Forza Horizon's 324-byte one.
TEST(ForzaTelemetry, DashVariantsCarryTheWorldPositionAndDistance) {
  struct Variant {
    std::size_t size, tail;
  };
  for (const Variant v : {Variant{311, 232}, Variant{324, 244}, Variant{331, 232}}) {
    // World X right, Y up, Z forward (left-handed) -> ISO x = Z, y = -X, z = Y.
    Bytes b = forza(v.size)
                  .put(v.tail, 3.5f)
                  .put(v.tail + 4, 2.25f)
                  .put(v.tail + 8, 100.5f)
                  .put(v.tail + 48, 1234.5f);
    const VehicleSample s = decoded("forza", b).vehicle;
    EXPECT_TRUE(s.has_position) << v.size;
    EXPECT_EQ(s.position, Eigen::Vector3d(100.5, -3.5, 2.25)) << v.size;
    EXPECT_TRUE(s.has_distance_travelled) << v.size;
    EXPECT_EQ(s.distance_travelled, 1234.5) << v.size;
    EXPECT_FALSE(s.has_lap_distance) << v.size;  // DistanceTraveled counts on across laps
  }
  // The Sled packet has no tail.
  const VehicleSample sled = decoded("forza", forza(232)).vehicle;
  EXPECT_FALSE(sled.has_position);
  EXPECT_FALSE(sled.has_distance_travelled);
  // A NaN position or distance is dropped; the sample (motion) is kept as before.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const VehicleSample bad =
      decoded("forza", forza(311).put(236, nan).put(280, nan).put(28, 2.0f)).vehicle;
  EXPECT_FALSE(bad.has_position);
  EXPECT_EQ(bad.position, Eigen::Vector3d::Zero());
  EXPECT_FALSE(bad.has_distance_travelled);
  EXPECT_NEAR(bad.specific_force.x(), 2.0, kTol);
}

TEST(ForzaTelemetry, RejectsMalformedDatagrams) {
  TelemetrySample s;
  EXPECT_EQ(decode_forza_telemetry(forza(231).data, s), DecodeStatus::kTooShort);
  EXPECT_EQ(decode_forza_telemetry(forza(332).data, s), DecodeStatus::kTooLong);
  EXPECT_EQ(decode_forza_telemetry(forza(300).data, s), DecodeStatus::kBadVersion);
  EXPECT_EQ(decode_forza_telemetry(forza().put<std::int32_t>(0, 7).data, s), DecodeStatus::kAbsurd);
  EXPECT_EQ(decode_forza_telemetry(forza().put(36, std::numeric_limits<float>::infinity()).data, s),
            DecodeStatus::kNonFinite);
  EXPECT_EQ(decode_forza_telemetry(forza().put(52, 300.0f).data, s), DecodeStatus::kAbsurd);
}

// ---- BeamNG MotionSim BNG1: vehicle X right, Y forward, Z up ----
Bytes beamng() {
  Bytes b(88);
  b.text(0, "BNG1").put(48, 1.0f);  // up vector = world up
  return b;
}

TEST(BeamngTelemetry, AtRestTheDriverFeelsOneG) {
  const VehicleSample s = decoded("beamng", beamng()).vehicle;
  EXPECT_NEAR(s.specific_force.z(), kGravity, kTol);
  EXPECT_NEAR(s.specific_force.head<2>().norm(), 0.0, kTol);
  EXPECT_TRUE(s.has_angular_acceleration);
}

TEST(BeamngTelemetry, SignsOfAcceleratingTurningLeftAndNoseUp) {
  const VehicleSample a =
      decoded("beamng", beamng().put(32, 3.0f).put(16, 12.0f).put(20, 16.0f)).vehicle;
  EXPECT_NEAR(a.specific_force.x(), 3.0, kTol);
  EXPECT_NEAR(a.velocity.x(), 20.0, kTol);  // the world velocity's magnitude
  // Left turn: acceleration to the left is -X; yaw > 0 is a right turn in the packet.
  const VehicleSample l = decoded("beamng", beamng().put(28, -10.0f).put(72, -0.5f)).vehicle;
  EXPECT_NEAR(l.specific_force.y(), 10.0, kTol);
  EXPECT_NEAR(l.angular_velocity.z(), 0.5, kTol);
  // Nose up is pitch > 0 in the packet.
  const VehicleSample n = decoded("beamng", beamng().put(56, 0.1f).put(68, 0.2f)).vehicle;
  EXPECT_NEAR(n.specific_force.x(), kGravity * std::sin(0.1), kTol);
  EXPECT_LT(n.attitude.y(), 0.0);
  EXPECT_LT(n.angular_velocity.y(), 0.0);
}

// posX, posY, posZ at bytes 4, 8, 12 (motionSim.lua), world frame, z up.
TEST(BeamngTelemetry, CarriesTheWorldPosition) {
  const VehicleSample s =
      decoded("beamng", beamng().put(4, -250.5f).put(8, 731.25f).put(12, 12.75f)).vehicle;
  EXPECT_TRUE(s.has_position);
  EXPECT_EQ(s.position, Eigen::Vector3d(-250.5, 731.25, 12.75));
  EXPECT_FALSE(s.has_lap_distance);
  const VehicleSample far = decoded("beamng", beamng().put(4, 3e38f)).vehicle;
  EXPECT_FALSE(far.has_position);
}

TEST(BeamngTelemetry, RejectsMalformedDatagrams) {
  TelemetrySample s;
  Bytes shorter = beamng();
  shorter.data.pop_back();
  EXPECT_EQ(decode_beamng_telemetry(shorter.data, s), DecodeStatus::kTooShort);
  Bytes longer = beamng();
  longer.data.resize(92);  // an OutGauge packet is 92 bytes
  EXPECT_EQ(decode_beamng_telemetry(longer.data, s), DecodeStatus::kTooLong);
  EXPECT_EQ(decode_beamng_telemetry(beamng().text(0, "BNG2").data, s), DecodeStatus::kBadMagic);
  EXPECT_EQ(
      decode_beamng_telemetry(beamng().put(80, std::numeric_limits<float>::quiet_NaN()).data, s),
      DecodeStatus::kNonFinite);
  EXPECT_EQ(decode_beamng_telemetry(beamng().put(36, 1e5f).data, s), DecodeStatus::kAbsurd);
}

TEST(TelemetryAdapters, DecodeIntoAVehicleSampleOnlyOnSuccess) {
  const auto adapter = make_telemetry_adapter("beamng");
  VehicleSample s;
  s.t = 7.0;
  EXPECT_EQ(adapter->decode(beamng().text(0, "XXXX").data, s), DecodeStatus::kBadMagic);
  EXPECT_EQ(s.t, 7.0);
  ASSERT_EQ(adapter->decode(beamng().put(32, 2.0f).data, s), DecodeStatus::kOk);
  EXPECT_NEAR(s.specific_force.x(), 2.0, kTol);
}

// Real-time: decoding, accepted or rejected, never allocates (the adapters are made at set-up).
TEST(TelemetryAdapters, DecodingDoesNotAllocate) {
  std::vector<std::unique_ptr<TelemetryAdapter>> adapters;
  for (std::string_view name : telemetry_format_names()) {
    adapters.push_back(make_telemetry_adapter(name));
  }
  const std::vector<Bytes> packets{forza(),         forza(311), beamng(),
                                   Torcs{}.bytes(), Bytes(144), Bytes(3)};
  TelemetrySample s;
  VehicleSample v;
  int accepted = 0;
  const long before = test_support::allocations();
  for (const auto& adapter : adapters) {
    for (const Bytes& p : packets) {
      accepted += adapter->decode(p.data, s) == DecodeStatus::kOk;
      accepted += adapter->decode(p.data, v) == DecodeStatus::kOk;
    }
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_EQ(accepted, 2 * 4);  // forza x2, beamng, torcs; each decoded twice
}

TEST(NativeTelemetry, CarriesTheSequenceNumber) {
  Bytes b(144);
  b.text(0, "MPCI").put<std::uint16_t>(4, 1).put<std::uint32_t>(8, 77).put(40, kGravity);
  const TelemetrySample s = decoded("mpcue", b);
  EXPECT_TRUE(s.has_sequence);
  EXPECT_EQ(s.sequence, 77u);
  EXPECT_EQ(s.vehicle.specific_force.z(), kGravity);
}

TEST(TelemetrySequence, NewerAcrossTheWrapDuplicatesAndOldAreNot) {
  EXPECT_TRUE(sequence_is_newer(2, 1));
  EXPECT_FALSE(sequence_is_newer(1, 2));           // out of order
  EXPECT_FALSE(sequence_is_newer(5, 5));           // duplicate
  EXPECT_TRUE(sequence_is_newer(0, 0xFFFFFFFFu));  // wrap
  EXPECT_TRUE(sequence_is_newer(3, 0xFFFFFFF0u));
  EXPECT_FALSE(sequence_is_newer(0xFFFFFFF0u, 3));
  EXPECT_TRUE(sequence_is_newer(0x7FFFFFFFu, 0));
  EXPECT_FALSE(sequence_is_newer(0x80000000u, 0));  // half a range away: treated as old
}

}  // namespace
}  // namespace mpcue
