// The output to motion controllers (server/controller_frame.hpp, controller_output.hpp): frames
// through a pseudo-terminal pair (the serial port) and a UDP receiver on loopback decode, with the
// decoders written here from the template syntax, to the commanded legs within one count; bad
// templates are refused with one line; a serial error stops the output for good; a full port
// drops whole frames and never interleaves them; any value, however hostile, gives fields inside
// their integer ranges.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/server/controller_frame.hpp"
#include "mpcue/server/controller_output.hpp"
#include "mpcue/telemetry/udp_socket.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

// A pseudo-terminal pair: the stage opens the slave as its serial port, the test reads the
// master as the controller would.
struct PseudoTerminal {
  int master = -1;
  std::string slave;
  PseudoTerminal() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) std::abort();
    slave = ::ptsname(master);
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    ::fcntl(master, F_SETFD, FD_CLOEXEC);
  }
  ~PseudoTerminal() { close(); }
  void close() {
    if (master >= 0) ::close(master);
    master = -1;
  }
  std::vector<std::uint8_t> read_all() const {
    std::vector<std::uint8_t> out;
    std::uint8_t buffer[4096];
    for (;;) {
      const ssize_t r = ::read(master, buffer, sizeof buffer);
      if (r <= 0) return out;
      out.insert(out.end(), buffer, buffer + r);
    }
  }
};

const PlatformDescription& hexapod() {
  static const PlatformDescription p = resolve_platform_description("generic-hexapod");
  return p;
}

ControllerOutputSettings serial_settings(const std::string& device, const std::string& frame) {
  ControllerOutputSettings s;
  s.transport = ControllerOutputSettings::Transport::kSerial;
  s.device = device;
  s.baud = 115200;
  s.frame = frame;
  return s;
}

// Legs anywhere in their strokes, a pose anywhere inside the axis limits.
native::OutputPacket random_packet(std::mt19937& rng) {
  native::OutputPacket p;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& l = hexapod().hexapod->actuators[static_cast<std::size_t>(i)];
    p.leg_lengths[static_cast<std::size_t>(i)] =
        l.min_length + u(rng) * (l.max_length - l.min_length);
  }
  for (int a = 0; a < kAxes; ++a) {
    const AxisLimits& l = hexapod().limits.axes[static_cast<std::size_t>(a)];
    p.pose.axes[static_cast<std::size_t>(a)].position =
        l.min_position + u(rng) * (l.max_position - l.min_position);
    p.pose.axes[static_cast<std::size_t>(a)].velocity = (2.0 * u(rng) - 1.0) * l.max_velocity;
  }
  p.state = MotionState::kCueing;
  return p;
}

// The leg length a count stands for, LO..HI over the stroke.
double leg_of(int leg, double count, double lo, double hi) {
  const ActuatorLimits& l = hexapod().hexapod->actuators[static_cast<std::size_t>(leg)];
  return l.min_length + (count - lo) / (hi - lo) * (l.max_length - l.min_length);
}
double stroke(int leg) {
  const ActuatorLimits& l = hexapod().hexapod->actuators[static_cast<std::size_t>(leg)];
  return l.max_length - l.min_length;
}

// Independent decoder of "A<n>B<n>C<n>D<n>E<n>F<n>\n" frames from a byte stream.
std::vector<std::array<long, 6>> decode_text_frames(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::array<long, 6>> frames;
  std::size_t i = 0;
  while (i < bytes.size()) {
    std::array<long, 6> f{};
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(bytes[i], 'A' + k) << "at byte " << i;
      ++i;
      long v = 0;
      std::size_t digits = 0;
      while (i < bytes.size() && bytes[i] >= '0' && bytes[i] <= '9') {
        v = 10 * v + (bytes[i++] - '0');
        ++digits;
      }
      EXPECT_GT(digits, 0u);
      f[static_cast<std::size_t>(k)] = v;
    }
    EXPECT_EQ(bytes.at(i), '\n') << "raw 8N1: no \\r inserted";
    ++i;
    frames.push_back(f);
  }
  return frames;
}

constexpr const char* kTextLegs =
    "A{leg1:0:4095}B{leg2:0:4095}C{leg3:0:4095}D{leg4:0:4095}E{leg5:0:4095}F{leg6:0:4095}\\n";

TEST(ControllerOutput, TextFramesThroughAPseudoTerminalDecodeToTheCommandedLegsWithinOneCount) {
  PseudoTerminal pty;
  ControllerOutput out(serial_settings(pty.slave, kTextLegs), hexapod());
  std::mt19937 rng(7);
  std::vector<native::OutputPacket> sent;
  std::vector<std::uint8_t> stream;
  for (int n = 0; n < 200; ++n) {
    sent.push_back(random_packet(rng));
    EXPECT_FALSE(out.write(sent.back()));
    const std::vector<std::uint8_t> got = pty.read_all();  // as a controller reads its UART
    stream.insert(stream.end(), got.begin(), got.end());
  }
  const auto frames = decode_text_frames(stream);
  ASSERT_EQ(frames.size(), sent.size());
  EXPECT_EQ(out.counters().frames_sent, sent.size());
  EXPECT_EQ(out.counters().frames_dropped, 0u);
  for (std::size_t n = 0; n < frames.size(); ++n)
    for (int k = 0; k < kLegs; ++k)
      EXPECT_NEAR(leg_of(k, static_cast<double>(frames[n][static_cast<std::size_t>(k)]), 0, 4095),
                  sent[n].leg_lengths[static_cast<std::size_t>(k)], stroke(k) / 4095.0)
          << "frame " << n << " leg " << k + 1;
}

TEST(ControllerOutput, BinaryFramesOverUdpDecodeToTheCommandedLegsAndPoseWithinOneCount) {
  UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0});
  ControllerOutputSettings s;
  s.transport = ControllerOutputSettings::Transport::kUdp;
  s.address = to_string(receiver.local_endpoint());
  // Start and end markers, six legs big-endian u16 reversed (65535 at the shortest), the pose's
  // roll as i16 little-endian in 0.1 mrad, a u8 sequence.
  s.frame =
      "\\xAA\\x55{leg1:65535:0:u16be}{leg2:65535:0:u16be}{leg3:65535:0:u16be}"
      "{leg4:65535:0:u16be}{leg5:65535:0:u16be}{leg6:65535:0:u16be}{roll*10000:i16le}{seq:u8}"
      "\\r\\n";
  ControllerOutput out(s, hexapod());
  std::mt19937 rng(11);
  for (int n = 0; n < 300; ++n) {
    const native::OutputPacket p = random_packet(rng);
    EXPECT_FALSE(out.write(p));
    ASSERT_TRUE(receiver.wait_readable(1000));
    std::array<std::uint8_t, 64> b{};
    const UdpReceipt r = receiver.receive(b);
    ASSERT_EQ(r.size, 2u + 12u + 2u + 1u + 2u);
    EXPECT_EQ(b[0], 0xAA);
    EXPECT_EQ(b[1], 0x55);
    for (int k = 0; k < kLegs; ++k) {
      const double count = 256.0 * b[2 + 2 * k] + b[3 + 2 * k];
      EXPECT_NEAR(leg_of(k, count, 65535, 0), p.leg_lengths[static_cast<std::size_t>(k)],
                  stroke(k) / 65535.0);
    }
    const auto roll = static_cast<std::int16_t>(b[14] | (b[15] << 8));
    EXPECT_NEAR(roll / 10000.0, p.pose[Axis::kRoll].position, 0.5e-4 + 1e-12);
    EXPECT_EQ(b[16], n & 0xff);
    EXPECT_EQ(b[17], '\r');
    EXPECT_EQ(b[18], '\n');
  }
  EXPECT_EQ(out.counters().frames_sent, 300u);
}

TEST(ControllerOutput, TheSmc3PresetWritesTheFirmwaresFiveByteCommands) {
  // SMC3_v1_1.ino: '[', a motor letter, the target's high and low byte, ']', 0..1023.
  PseudoTerminal pty;
  ControllerOutputSettings s;
  s.preset = "smc3";
  s.device = pty.slave;
  ControllerOutput out(s, hexapod());
  EXPECT_EQ(out.settings().baud, 500000);
  std::mt19937 rng(3);
  const native::OutputPacket p = random_packet(rng);
  EXPECT_FALSE(out.write(p));
  const std::vector<std::uint8_t> b = pty.read_all();
  ASSERT_EQ(b.size(), 15u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(b[5 * k], '[');
    EXPECT_EQ(b[5 * k + 1], 'A' + k);
    EXPECT_EQ(b[5 * k + 4], ']');
    const int target = 256 * b[5 * k + 2] + b[5 * k + 3];
    EXPECT_LE(target, 1023);
    EXPECT_NEAR(leg_of(k, target, 0, 1023), p.leg_lengths[static_cast<std::size_t>(k)],
                stroke(k) / 1023.0);
  }
}

TEST(ControllerOutput, TheFlyptHubPresetOpensWithItsStartFrameAndClosesWithItsStopFrame) {
  PseudoTerminal pty;
  std::vector<std::uint8_t> b;
  {
    ControllerOutputSettings s;
    s.preset = "flypt-hub";
    s.device = pty.slave;
    ControllerOutput out(s, hexapod());
    std::mt19937 rng(5);
    EXPECT_FALSE(out.write(random_packet(rng)));
    b = pty.read_all();
  }
  const std::vector<std::uint8_t> stop = pty.read_all();
  ASSERT_EQ(b.size(), 3u + 3u + 6u * 3u + 1u);
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 3),
            (std::vector<std::uint8_t>{0xFF, 0xFF, 'S'}));
  EXPECT_EQ(b[3], 0xFF);
  EXPECT_EQ(b[4], 0xFF);
  EXPECT_EQ(b[5], 'F');
  for (int k = 0; k < 6; ++k) EXPECT_EQ(b[6 + 3 * k], '1' + k);
  EXPECT_EQ(b.back(), '!');
  EXPECT_EQ(stop, (std::vector<std::uint8_t>{0xFF, 0xFF, 'E'}));
}

TEST(ControllerOutput, TheVrPresetSendsThePoseAtTheHeadInMicrometresAndMicroradians) {
  UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0});
  ControllerOutputSettings s;
  s.preset = "vr-head-pose";
  s.transport = ControllerOutputSettings::Transport::kUdp;
  s.address = to_string(receiver.local_endpoint());
  ControllerOutput out(s, hexapod());
  std::mt19937 rng(9);
  native::OutputPacket p = random_packet(rng);
  p.t = 12.3456;
  EXPECT_FALSE(out.write(p));
  ASSERT_TRUE(receiver.wait_readable(1000));
  std::array<std::uint8_t, 256> b{};
  const UdpReceipt r = receiver.receive(b);
  const std::string line(reinterpret_cast<const char*>(b.data()), r.size);
  ASSERT_EQ(line.back(), '\n');
  char magic[8] = {};
  long seq = -1, state = -1, ms = -1;
  long v[6] = {};
  ASSERT_EQ(std::sscanf(line.c_str(), "%4s %ld %ld %ld %ld %ld %ld %ld %ld %ld", magic, &seq, &ms,
                        &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &state),
            10);
  EXPECT_EQ(ms, 12346) << "t = 12.3456 s in ms";
  EXPECT_STREQ(magic, "MPVR");
  EXPECT_EQ(seq, 0);
  for (int a = 0; a < kAxes; ++a)
    EXPECT_NEAR(static_cast<double>(v[a]) * 1e-6, p.pose.axes[static_cast<std::size_t>(a)].position,
                0.5e-6 + 1e-12);
  EXPECT_EQ(state, static_cast<long>(native::WireMotionState::kCueing));
}

TEST(ControllerOutput, ASerialErrorStopsTheOutputForGoodAndIsReportedOnce) {
  PseudoTerminal pty;
  ControllerOutput out(serial_settings(pty.slave, kTextLegs), hexapod());
  std::mt19937 rng(1);
  EXPECT_FALSE(out.write(random_packet(rng)));
  EXPECT_FALSE(pty.read_all().empty());
  pty.close();  // the controller is gone: the slave's writes fail with EIO
  EXPECT_TRUE(out.write(random_packet(rng)));
  EXPECT_TRUE(out.counters().stopped);
  EXPECT_EQ(out.counters().stop_error, EIO);
  const std::uint64_t sent = out.counters().frames_sent;
  for (int n = 0; n < 100; ++n) EXPECT_FALSE(out.write(random_packet(rng))) << "reported once";
  EXPECT_EQ(out.counters().frames_sent, sent) << "nothing is written after the error";
  EXPECT_NE(controller_status(out.counters()).find("STOPPED"), std::string::npos);
}

TEST(ControllerOutput, AFullPortDropsWholeFramesWithoutWaitingAndNeverInterleavesThem) {
  PseudoTerminal pty;
  ControllerOutput out(serial_settings(pty.slave, kTextLegs), hexapod());
  std::mt19937 rng(2);
  std::vector<native::OutputPacket> sent;
  // Nobody reads: the port fills, and every write still returns.
  for (int n = 0; n < 200000 && out.counters().frames_dropped < 50; ++n) {
    sent.push_back(random_packet(rng));
    EXPECT_FALSE(out.write(sent.back()));
  }
  ASSERT_GE(out.counters().frames_dropped, 50u);
  EXPECT_FALSE(out.counters().stopped);
  std::vector<std::uint8_t> stream = pty.read_all();
  EXPECT_FALSE(out.write(sent.back()));  // finishes a queued tail, if any, then a whole frame
  const std::vector<std::uint8_t> more = pty.read_all();
  stream.insert(stream.end(), more.begin(), more.end());
  const auto frames = decode_text_frames(stream);  // whole frames only, one after the other
  EXPECT_GE(frames.size() + out.counters().frames_dropped, sent.size());
  EXPECT_GT(frames.size(), 100u);
}

TEST(ControllerOutput, WritingAFrameAllocatesNothing) {
  PseudoTerminal pty;
  ControllerOutput out(serial_settings(pty.slave, kTextLegs), hexapod());
  std::mt19937 rng(4);
  const native::OutputPacket p = random_packet(rng);
  const long before = test_support::allocations();
  for (int n = 0; n < 100; ++n) (void)out.write(p);
  EXPECT_EQ(test_support::allocations(), before);
}

TEST(ControllerFrame, BadTemplatesAreRefusedWithOneLineNamingTheProblemAndWhere) {
  const PlatformDescription cartesian = resolve_platform_description("generic-mid");
  struct Case {
    const char* text;
    const char* says;
    bool cartesian = false;
  };
  const Case cases[] = {
      {"A{leg1:0:4095", "'{' without its '}'"},
      {"A{leg1:0:4095}}", "'}' without its '{'"},
      {"A{leg7:0:4095}", "unknown field 'leg7'"},
      {"A{leg1}", "needs a range"},
      {"A{leg1:0}", "unknown encoding '0'"},
      {"A{leg1:0:x}", "LO and HI must be integers"},
      {"A{leg1:5:5}", "LO and HI must differ"},
      {"A{leg1:0:70000:u16be}", "must fit the encoding u16be"},
      {"A{leg1:0:255:u12}", "unknown encoding 'u12'"},
      {"A{x*0}", "finite non-zero"},
      {"A{x*2:0:10}", "not both"},
      {"A{seq:0:10}", "no range"},
      {"A{seq:i16le}", "unsigned encoding"},
      {"A{leg1:0:4095}\\q", "unknown escape"},
      {"A{leg1:0:4095}\\x4", "two hexadecimal digits"},
      {"A{leg1:0:4095}\\", "ends the template"},
      {"ABC\\n", "no field"},
      {"", "no field"},
      {"A{leg1:0:4095}", "needs a hexapod platform", true},
      {"A{x:0:1:2:3}", "too many ':' parts"},
      {"A{t:0:1000}", "t takes a scale"},
  };
  for (const Case& c : cases) {
    try {
      (void)compile_frame_template(c.text, c.cartesian ? cartesian : hexapod());
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.says), std::string::npos) << c.text << " -> " << what;
      EXPECT_NE(what.find("at position "), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
  }
  // Too long: 40 decimal fields of up to 11 characters.
  std::string long_template;
  for (int i = 0; i < 40; ++i) long_template += "{x*1000}";
  EXPECT_THROW((void)compile_frame_template(long_template, hexapod()), std::invalid_argument);
  // The position is the field's: 1-based.
  try {
    (void)compile_frame_template("AB{nope:0:1}", hexapod());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at position 3 (field '{nope:0:1}')"), std::string::npos)
        << e.what();
  }
}

// Reads one field of `bytes` back as the template says it was written.
std::int64_t decode_field(const std::vector<std::uint8_t>& bytes, const std::string& encoding) {
  if (encoding == "dec") return std::stoll(std::string(bytes.begin(), bytes.end()));
  const bool big = encoding.ends_with("be");
  const bool is_signed = encoding[0] == 'i';
  const std::size_t n = bytes.size();
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < n; ++i)
    u |= std::uint64_t{bytes[big ? i : n - 1 - i]} << (8 * (n - 1 - i));
  if (is_signed && (u >> (8 * n - 1)) != 0)
    return static_cast<std::int64_t>(u) - (std::int64_t{1} << (8 * n));
  return static_cast<std::int64_t>(u);
}

TEST(ControllerFrame, AnyValueHoweverHostileGivesFieldsInsideTheirIntegerRanges) {
  const std::vector<std::string> names{"leg1", "leg4", "leg6",  "x",   "z",     "yaw", "vx",
                                       "vyaw", "roll", "pitch", "seq", "state", "t"};
  const std::vector<std::pair<std::string, int>> encodings{
      {"dec", 0},   {"u8", 1},    {"i8", 1},    {"u16le", 2}, {"u16be", 2}, {"i16le", 2},
      {"i16be", 2}, {"u32le", 4}, {"u32be", 4}, {"i32le", 4}, {"i32be", 4}};
  const double hostile[] = {std::numeric_limits<double>::quiet_NaN(),
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            1e300,
                            -1e300,
                            std::numeric_limits<double>::denorm_min(),
                            0.0,
                            -3.0,
                            2.5};
  std::mt19937 rng(42);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::string& name = names[rng() % names.size()];
    const auto& [encoding, bytes] = encodings[rng() % encodings.size()];
    const bool is_signed = encoding == "dec" || encoding[0] == 'i';
    const int bits = bytes == 0 ? 32 : 8 * bytes;
    const std::int64_t emin = is_signed ? -(std::int64_t{1} << (bits - 1)) : 0;
    const std::int64_t emax =
        is_signed ? (std::int64_t{1} << (bits - 1)) - 1 : (std::int64_t{1} << bits) - 1;
    std::string body = name;
    std::int64_t lo = emin, hi = emax;
    const bool count = name == "seq" || name == "state";
    if (count && is_signed && encoding != "dec") continue;  // refused, tested above
    if (count) {
      lo = 0;
      hi = encoding == "dec" ? std::numeric_limits<std::uint32_t>::max() : emax;
    } else if (rng() % 2 == 0 || name == "t") {
      body += "*" + std::to_string(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
    } else {
      std::uniform_int_distribution<std::int64_t> d(emin, emax);
      do {
        lo = d(rng);
        hi = d(rng);
      } while (lo == hi);
      body += ":" + std::to_string(lo) + ":" + std::to_string(hi);
      if (lo > hi) std::swap(lo, hi);
    }
    if (!count || encoding != "dec") body += ":" + encoding;
    const FrameProgram program = compile_frame_template("<{" + body + "}>", hexapod());
    native::OutputPacket p;
    for (double& l : p.leg_lengths) l = hostile[rng() % std::size(hostile)];
    for (AxisState& a : p.pose.axes) {
      a.position = hostile[rng() % std::size(hostile)];
      a.velocity = hostile[rng() % std::size(hostile)];
    }
    p.t = hostile[rng() % std::size(hostile)];
    p.state = static_cast<MotionState>(rng() % 6);
    std::array<std::uint8_t, kMaxControllerFrame> out{};
    const std::size_t n = program.format(p, static_cast<std::uint32_t>(rng()), out);
    ASSERT_GE(n, 3u);
    ASSERT_LE(n, program.max_length());
    ASSERT_EQ(out[0], '<');
    ASSERT_EQ(out[n - 1], '>');
    if (bytes > 0) {
      ASSERT_EQ(n, 2u + static_cast<std::size_t>(bytes)) << body;
    }
    const std::int64_t v = decode_field(
        std::vector<std::uint8_t>(out.begin() + 1, out.begin() + static_cast<long>(n) - 1),
        encoding);
    EXPECT_GE(v, lo) << body;
    EXPECT_LE(v, hi) << body;
  }
}

}  // namespace
}  // namespace mpcue
