// Random and mutated datagrams through every decoder (the suite's fuzzing on any compiler; the
// libFuzzer targets in fuzz/ do the coverage-guided version with clang). Under ASan/UBSan this
// also proves the decoders never read outside the datagram. Properties: a decoder never
// crashes; kOk only with a finite sample inside the documented bounds; anything else leaves the
// caller's sample untouched.

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "mpcue/telemetry/beamng.hpp"
#include "mpcue/telemetry/forza.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/telemetry/torcs.hpp"
#include "telemetry/packet_bytes.hpp"

namespace mpcue {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kPacketsPerDecoder = 500'000;  // ASan: a few times slower
#else
constexpr int kPacketsPerDecoder = 1'000'000;
#endif

DecodeStatus decode_output_as_telemetry(std::span<const std::uint8_t> bytes,
                                        TelemetrySample& out) noexcept {
  // The caller's sentinel goes into the packet and comes back out whatever the status, so that
  // a rejection that wrote into the packet shows (the sample bounds do not apply to it).
  native::OutputPacket p;
  p.t = out.vehicle.t;
  const DecodeStatus s = native::decode_output(bytes, p);
  out.vehicle.t = p.t;
  out.sequence = p.sequence;
  return s;
}

struct Format {
  const char* name;
  TelemetryDecoder decode;
  std::vector<std::uint8_t> valid;  // a well-formed datagram to mutate
};

std::vector<Format> formats() {
  using test_packets::Bytes;
  std::vector<Format> f;
  Bytes native(144);
  native.text(0, "MPCI").put<std::uint16_t>(4, 1).put<std::uint16_t>(6, 6).put(40, 9.81);
  f.push_back({"mpcue", &decode_native_telemetry, native.data});
  Bytes native_v2(184);  // with a position, lap distance and distance travelled declared
  native_v2.text(0, "MPCI").put<std::uint16_t>(4, 2).put<std::uint16_t>(6, 0b111110);
  native_v2.put(40, 9.81).put(144, 100.0).put(168, 50.0).put(176, 500.0);
  f.push_back({"mpcue v2", &decode_native_telemetry, native_v2.data});
  Bytes torcs(76);
  f.push_back({"torcs", &decode_torcs_telemetry, torcs.data});
  Bytes forza(324);
  forza.put<std::int32_t>(0, 1);
  f.push_back({"forza", &decode_forza_telemetry, forza.data});
  Bytes beamng(88);
  beamng.text(0, "BNG1");
  f.push_back({"beamng", &decode_beamng_telemetry, beamng.data});
  Bytes output(216);
  native::encode_output(native::OutputPacket{},
                        std::span<std::uint8_t, 216>(output.data.data(), 216));
  f.push_back({"mpcue output", &decode_output_as_telemetry, output.data});
  return f;
}

class Mutator {
 public:
  explicit Mutator(std::uint32_t seed) : rng_(seed) {}

  // Half pure noise of any length up to 400 bytes, half a valid packet with a few mutations.
  void next(const std::vector<std::uint8_t>& valid, std::vector<std::uint8_t>& out) {
    if (uniform(0, 1) == 0) {
      out.resize(static_cast<std::size_t>(uniform(0, 400)));
      for (auto& b : out) b = static_cast<std::uint8_t>(rng_());
      return;
    }
    out = valid;
    const int rounds = uniform(1, 4);
    for (int i = 0; i < rounds; ++i) mutate(out);
  }

 private:
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  void mutate(std::vector<std::uint8_t>& p) {
    static constexpr std::array<float, 6> kFloats{std::numeric_limits<float>::quiet_NaN(),
                                                  std::numeric_limits<float>::infinity(),
                                                  -std::numeric_limits<float>::infinity(),
                                                  3e38f,
                                                  1e-40f,
                                                  150.0f};
    static constexpr std::array<double, 5> kDoubles{std::numeric_limits<double>::quiet_NaN(),
                                                    -std::numeric_limits<double>::infinity(), 1e300,
                                                    5e-324, 199.0};
    if (p.empty()) {
      p.push_back(0);
      return;
    }
    const std::size_t at = static_cast<std::size_t>(uniform(0, static_cast<int>(p.size()) - 1));
    switch (uniform(0, 5)) {
      case 0:  // flip a bit
        p[at] ^= static_cast<std::uint8_t>(1u << uniform(0, 7));
        break;
      case 1:  // truncate
        p.resize(at);
        break;
      case 2:  // extend
        p.resize(p.size() + static_cast<std::size_t>(uniform(1, 8)), 0xAB);
        break;
      case 3:  // a special float at an aligned offset
        if (p.size() >= 4) {
          const float v = kFloats[static_cast<std::size_t>(uniform(0, kFloats.size() - 1))];
          std::memcpy(p.data() + (at & ~std::size_t{3}) % (p.size() - 3), &v, 4);
        }
        break;
      case 4:  // a special double at an aligned offset
        if (p.size() >= 8) {
          const double v = kDoubles[static_cast<std::size_t>(uniform(0, kDoubles.size() - 1))];
          std::memcpy(p.data() + (at & ~std::size_t{7}) % (p.size() - 7), &v, 8);
        }
        break;
      default:  // a random byte
        p[at] = static_cast<std::uint8_t>(rng_());
        break;
    }
  }

  std::mt19937 rng_;
};

TEST(TelemetryFuzz, RandomAndMutatedDatagramsNeverYieldABadSample) {
  std::vector<std::uint8_t> packet;
  packet.reserve(512);
  for (const Format& format : formats()) {
    Mutator mutate(20261212);
    DecodeCounters counts;
    for (int i = 0; i < kPacketsPerDecoder; ++i) {
      mutate.next(format.valid, packet);
      TelemetrySample s;
      s.vehicle.t = -12345.0;  // a sentinel: must survive every rejection
      const DecodeStatus status = format.decode(packet, s);
      counts.record(status);
      if (status == DecodeStatus::kOk) {
        if (format.decode != &decode_output_as_telemetry) {
          ASSERT_EQ(check_sample(s.vehicle), DecodeStatus::kOk) << format.name;
        }
      } else {
        ASSERT_EQ(s.vehicle.t, -12345.0) << format.name << " " << to_string(status);
      }
    }
    // The mutations reach past the first checks: both accepted and rejected samples occur, and
    // the value checks (not only the size and magic checks) fire.
    EXPECT_GT(counts.accepted(), 1000u) << format.name;
    EXPECT_GT(counts[DecodeStatus::kTooShort], 1000u) << format.name;
    EXPECT_GT(counts[DecodeStatus::kNonFinite] + counts[DecodeStatus::kAbsurd], 1000u)
        << format.name;
    EXPECT_EQ(counts.total(), static_cast<std::uint64_t>(kPacketsPerDecoder));
  }
}

}  // namespace
}  // namespace mpcue
