// What one controller frame costs the control loop (docs/controller-output.md): formatting a
// text and a binary template, and a whole write() through a pseudo-terminal (the serial path)
// and over UDP to loopback.
#include <fcntl.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/server/controller_frame.hpp"
#include "mpcue/server/controller_output.hpp"

namespace {

using namespace mpcue;

const PlatformDescription& hexapod() {
  static const PlatformDescription p = resolve_platform_description("generic-hexapod");
  return p;
}

native::OutputPacket packet() {
  native::OutputPacket p;
  for (int i = 0; i < kLegs; ++i) p.leg_lengths[static_cast<std::size_t>(i)] = 1.2 + 0.03 * i;
  for (int a = 0; a < kAxes; ++a) p.pose.axes[static_cast<std::size_t>(a)].position = 0.01 * a;
  p.state = MotionState::kCueing;
  return p;
}

void format(benchmark::State& state, const char* frame) {
  const FrameProgram program = compile_frame_template(frame, hexapod());
  const native::OutputPacket p = packet();
  std::array<std::uint8_t, kMaxControllerFrame> out{};
  std::uint32_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(program.format(p, seq++, out));
    benchmark::ClobberMemory();
  }
}
void BM_FormatSixLegText(benchmark::State& s) {
  format(s,
         "A{leg1:0:4095}B{leg2:0:4095}C{leg3:0:4095}D{leg4:0:4095}E{leg5:0:4095}F{leg6:0:4095}\\n");
}
void BM_FormatFlyptHubBinary(benchmark::State& s) {
  format(s, find_controller_preset("flypt-hub")->frame.data());
}
void BM_FormatVrHeadPose(benchmark::State& s) {
  format(s, find_controller_preset("vr-head-pose")->frame.data());
}

void BM_WriteSerialPseudoTerminal(benchmark::State& state) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) std::abort();
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  ControllerOutputSettings s;
  s.device = ::ptsname(master);
  s.frame =
      "A{leg1:0:4095}B{leg2:0:4095}C{leg3:0:4095}D{leg4:0:4095}E{leg5:0:4095}F{leg6:0:4095}\\n";
  {
    ControllerOutput out(s, hexapod());
    const native::OutputPacket p = packet();
    std::array<char, 65536> drain{};
    for (auto _ : state) {
      benchmark::DoNotOptimize(out.write(p));
      state.PauseTiming();
      while (::read(master, drain.data(), drain.size()) > 0) {
      }
      state.ResumeTiming();
    }
  }
  ::close(master);
}

void BM_WriteUdpLoopback(benchmark::State& state) {
  const UdpSocket receiver(UdpEndpoint{kLoopbackAddress, 0});
  ControllerOutputSettings s;
  s.transport = ControllerOutputSettings::Transport::kUdp;
  s.address = to_string(receiver.local_endpoint());
  s.preset = "vr-head-pose";
  ControllerOutput out(s, hexapod());
  const native::OutputPacket p = packet();
  std::array<std::uint8_t, 512> buf{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(out.write(p));
    state.PauseTiming();
    while (receiver.receive(buf).has_datagram()) {
    }
    state.ResumeTiming();
  }
}

}  // namespace

BENCHMARK(BM_FormatSixLegText);
BENCHMARK(BM_FormatFlyptHubBinary);
BENCHMARK(BM_FormatVrHeadPose);
BENCHMARK(BM_WriteSerialPseudoTerminal);
BENCHMARK(BM_WriteUdpLoopback);
BENCHMARK_MAIN();
