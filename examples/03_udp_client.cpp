// Example 3: reading mpcue's output packets. A minimal client of mpcue's native protocol
// (docs/protocol.md): sends input packets (a car in a slalom, synthesised) at a fixed rate to the
// server and prints the output packets it gets back. mpcue's UdpSocket
// (include/mpcue/telemetry/udp_socket.hpp), no dependencies besides mpcue::telemetry.
//
//   03_udp_client [--send 127.0.0.1:5601] [--listen 127.0.0.1:5602] [--rate 100] [--seconds 5]
//                 [--version 2]
//
// The defaults are `mpcue serve`'s own (it listens on 127.0.0.1:5601 for the native format,
// `--format mpcue`, and sends its output packets to 127.0.0.1:5602), so that `build/mpcue serve`
// and `build/examples/03_udp_client` talk to each other with no option.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

namespace {

constexpr const char* kUsage =
    "usage: 03_udp_client [--send HOST:PORT] [--listen HOST:PORT] [--rate HZ] [--seconds S]\n"
    "                     [--version 1|2]\n"
    "Sends mpcue native input packets (a synthesised 20 m/s slalom) and prints every 50th\n"
    "output packet the server sends back, then the counts by status (docs/protocol.md).\n"
    "  --send HOST:PORT    where the server listens for input (default 127.0.0.1:5601,\n"
    "                      `mpcue serve --listen`'s default)\n"
    "  --listen HOST:PORT  where this client receives output (default 127.0.0.1:5602,\n"
    "                      `mpcue serve --send`'s default)\n"
    "  --rate HZ           input packets per second, 1 to 10000 (default 100)\n"
    "  --seconds S         how long to send, 0 to 86400 (default 5)\n"
    "  --version 1|2       input packet version: 2 (default) adds the car's position and\n"
    "                      distance travelled, 1 is the 144-byte packet without them\n"
    "  --help              this text\n";

// A number in [lo, hi] or a one-line error naming the option (exit 2).
double parse_number(const std::string& key, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !(v >= lo && v <= hi)) {
    std::fprintf(stderr, "03_udp_client: %s must be a number in [%g, %g], got '%s'\n", key.c_str(),
                 lo, hi, text.c_str());
    std::exit(2);
  }
  return v;
}

// HOST:PORT (IPv4) or a one-line error naming the option (exit 2).
mpcue::UdpEndpoint parse_address(const char* key, const std::string& text) {
  try {
    return mpcue::parse_udp_endpoint(text);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "03_udp_client: %s: %s (want IPv4:PORT)\n", key, e.what());
    std::exit(2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string send_to = "127.0.0.1:5601", listen_on = "127.0.0.1:5602";
  double rate = 100.0, seconds = 5.0;
  int version = 2;
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "03_udp_client: %s needs a value (--help for the options)\n",
                   key.c_str());
      return 2;
    }
    const std::string value = argv[i + 1];
    if (key == "--send") {
      send_to = value;
    } else if (key == "--listen") {
      listen_on = value;
    } else if (key == "--rate") {
      rate = parse_number(key, value, 1.0, 10000.0);
    } else if (key == "--seconds") {
      seconds = parse_number(key, value, 0.0, 86400.0);
    } else if (key == "--version") {
      if (value != "1" && value != "2") {
        std::fprintf(stderr, "03_udp_client: --version must be 1 or 2, got '%s'\n", value.c_str());
        return 2;
      }
      version = value == "1" ? 1 : 2;
    } else {
      std::fprintf(stderr, "03_udp_client: unknown option %s (--help for the options)\n",
                   key.c_str());
      return 2;
    }
  }
  const mpcue::UdpEndpoint server = parse_address("--send", send_to),
                           local = parse_address("--listen", listen_on);
  std::printf("03_udp_client: input to %s, output expected on %s, %g Hz for %g s\n",
              send_to.c_str(), listen_on.c_str(), rate, seconds);
  std::fflush(stdout);
  std::optional<mpcue::UdpSocket> bound;
  try {
    bound.emplace(local);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "03_udp_client: %s\n", e.what());
    return 1;
  }
  const mpcue::UdpSocket& sock = *bound;

  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto start = Clock::now();
  mpcue::DecodeCounters received;
  const int ticks = static_cast<int>(seconds * rate);
  // The car's place in the world (version 2), integrated from its heading: yaw' = r.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  for (int k = 0; k < ticks; ++k) {
    // Slalom at 20 m/s: yaw rate r = 0.3 sin(w t), lateral specific force v_x r (steady turn).
    const double t = k / rate, r = 0.3 * std::sin(std::numbers::pi * t);
    mpcue::native::InputPacket in;
    in.sequence = static_cast<std::uint32_t>(k);
    in.sample.t = t;
    in.sample.velocity = {20.0, 0.0, 0.0};
    in.sample.angular_velocity = {0.0, 0.0, r};
    in.sample.specific_force = {0.0, 20.0 * r, mpcue::kGravity};
    // yaw = integral of r: 0.3 / w (1 - cos w t), w = pi.
    const double yaw = 0.3 / std::numbers::pi * (1.0 - std::cos(std::numbers::pi * t));
    in.sample.position = position;
    in.sample.has_position = true;
    in.sample.distance_travelled = 20.0 * t;
    in.sample.has_distance_travelled = true;
    position += 20.0 / rate * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    if (version == 2) {
      std::array<std::uint8_t, mpcue::native::kInputPacketSizeV2> bytes{};
      mpcue::native::encode_input(in, bytes);
      (void)sock.send(bytes, server);
    } else {
      std::array<std::uint8_t, mpcue::native::kInputPacketSize> bytes{};
      mpcue::native::encode_input(in, bytes);
      (void)sock.send(bytes, server);
    }

    // Read what has come back until the next send time.
    const auto next = start + std::chrono::duration_cast<Clock::duration>(period * (k + 1));
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now());
      if (left.count() <= 0 || !sock.wait_readable(static_cast<int>(left.count()))) break;
      std::array<std::uint8_t, 2048> buffer{};
      const mpcue::UdpReceipt n = sock.receive(buffer);
      if (!n.has_datagram()) break;
      mpcue::native::OutputPacket out;
      const mpcue::DecodeStatus status =
          mpcue::native::decode_output(std::span(buffer.data(), n.size), out);
      received.record(status);
      if (status == mpcue::DecodeStatus::kOk && out.sequence % 50 == 0) {
        std::printf("out #%u t=%.2f state=%u y=%.4f m roll=%.4f rad leg1=%.4f m status=0x%x\n",
                    out.sequence, out.t, static_cast<unsigned>(mpcue::native::to_wire(out.state)),
                    out.pose.axes[1].position, out.pose.axes[3].position, out.leg_lengths[0],
                    out.status);
      }
    }
    std::this_thread::sleep_until(next);
  }
  std::printf("sent %d input packets; received %llu output packets, %llu rejected", ticks,
              static_cast<unsigned long long>(received.accepted()),
              static_cast<unsigned long long>(received.rejected()));
  for (std::size_t s = 1; s < mpcue::kDecodeStatusCount; ++s) {
    if (received.by_status[s] > 0) {
      std::printf(" %s=%llu", mpcue::to_string(static_cast<mpcue::DecodeStatus>(s)),
                  static_cast<unsigned long long>(received.by_status[s]));
    }
  }
  std::printf("\n");
  return 0;
}
