// The full control tick (input validation, pre-processing, MPC of all four subsystems, final
// limiter) over the double-s drive, at horizons of 50, 100 and 200 steps of 10 ms, with the
// default move blocking (5 steps per QP stage) and without (block 1), warm (the receding horizon
// as it runs) and cold (the warm start discarded every tick); the classical washout for scale.
// Results and commands: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/track_preview.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/vehicle/scenarios.hpp"

namespace {

constexpr double kDt = 0.01;
constexpr int kDriveTicks = 1001;   // double-s at 10 ms
constexpr int kTorcsTicks = 10000;  // the repository's TORCS lap (data/) at 10 ms
constexpr int kPasses = 5;

double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

const std::vector<mpcue::VehicleSample>& drive() {
  static const std::vector<mpcue::VehicleSample> samples = [] {
    auto s = mpcue::run_scenario("double-s", kDt);
    s.resize(kDriveTicks);
    return s;
  }();
  return samples;
}

// Runs the MPC tick with `p` over `samples`, kPasses times, warm or cold, on a platform preset
// (a hexapod's legs given to the MPC: p.workspace decides whether it plans inside them).
void run_mpc_ticks(benchmark::State& state, const std::vector<mpcue::VehicleSample>& samples,
                   const mpcue::MpcParameters& p, bool cold,
                   const std::string& platform = "generic-mid") {
  if (samples.empty()) {
    state.SkipWithError("drive not available");
    return;
  }
  std::optional<mpcue::HexapodGeometry> hexapod;
  if (platform != "generic-mid") hexapod = mpcue::hexapod_preset(platform);
  auto algorithm = std::make_unique<mpcue::MpcCueing>(p, mpcue::platform_preset(platform), kDt,
                                                      hexapod ? &*hexapod : nullptr);
  mpcue::MpcCueing* mpc = algorithm.get();
  mpc->set_warm_start(!cold);
  mpcue::MotionCueingChain chain(mpcue::InputLimits{}, mpcue::PreprocessingParameters::side_slip(),
                                 std::move(algorithm), mpcue::platform_preset(platform), kDt);
  std::size_t k = 0;
  double iterations = 0.0;
  std::int64_t qps = 0;
  std::uint64_t fallbacks = 0;
  // Per tick of the drive, the least thread CPU time over the passes: the drive is replayed
  // identically after each reset, so the minimum removes the other processes' interference on
  // this shared machine (preemption, steal time) and leaves the tick's own cost.
  std::vector<double> tick_us(samples.size(), std::numeric_limits<double>::infinity());
  for (auto _ : state) {
    const double before = thread_cpu_us();
    benchmark::DoNotOptimize(chain.tick(samples[k]));
    tick_us[k] = std::min(tick_us[k], thread_cpu_us() - before);
    for (int it : mpc->last_tick().iterations) iterations += it;
    qps += mpcue::kMpcSubsystems;
    k = (k + 1) % samples.size();
    if (k == 0) {
      fallbacks += mpc->counters().fallbacks;
      chain.reset();
    }
  }
  state.counters["iterations_per_qp"] =
      benchmark::Counter(iterations / static_cast<double>(std::max<std::int64_t>(qps, 1)));
  state.counters["fallbacks_per_pass"] =
      static_cast<double>(fallbacks) / static_cast<double>(kPasses);
  std::sort(tick_us.begin(), tick_us.end());
  const auto at = [&](double share) {
    return tick_us[static_cast<std::size_t>(share * static_cast<double>(tick_us.size() - 1))];
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = tick_us.back();
}

// state.range: horizon, block (control periods), warm.
void run_mpc_ticks(benchmark::State& state, const std::vector<mpcue::VehicleSample>& samples) {
  mpcue::MpcParameters p;
  p.block_times.clear();                                       // uniform stages
  p.horizon_time = static_cast<double>(state.range(0)) * kDt;  // ranges in control periods
  p.block_time = static_cast<double>(state.range(1)) * kDt;
  run_mpc_ticks(state, samples, p, state.range(2) == 0);
}

void BM_MpcTick(benchmark::State& state) { run_mpc_ticks(state, drive()); }
// kPasses passes over the 10 s drive (1001 ticks each): per-tick medians, p99 and worst case
// over the whole drive, constrained stretches included; the time column is the mean tick.
BENCHMARK(BM_MpcTick)
    ->ArgsProduct({{50, 100, 200}, {5, 1}, {1, 0}})
    ->ArgNames({"N", "block", "warm"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kDriveTicks);

// The TORCS lap of data/ (first kTorcsTicks samples), default block, warm.
const std::vector<mpcue::VehicleSample>& torcs_lap() {
  static const std::vector<mpcue::VehicleSample> samples = [] {
    const std::filesystem::path path =
        std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
    std::vector<mpcue::VehicleSample> s;
    if (std::filesystem::exists(path)) s = mpcue::read_vehicle_log(path).samples;
    if (s.size() < static_cast<std::size_t>(kTorcsTicks))
      return std::vector<mpcue::VehicleSample>{};
    s.resize(kTorcsTicks);
    return s;
  }();
  return samples;
}

void BM_MpcTickTorcs(benchmark::State& state) { run_mpc_ticks(state, torcs_lap()); }
BENCHMARK(BM_MpcTickTorcs)
    ->ArgsProduct({{100, 200}, {5}, {1}})
    ->ArgNames({"N", "block", "warm"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kTorcsTicks);

// Non-uniform move blocking (docs/mpc.md), all with 20 QP stages: state.range(0) = 0 is today's
// default (1 s of uniform 50 ms stages), 1, 2 and 3 the non-uniform lists of that many seconds
// of docs/mpc.md; range(1) picks the drive (0 double-s, 1 the TORCS lap). Warm.
void BM_MpcTickBlocks(benchmark::State& state) {
  mpcue::MpcParameters p;
  p.block_times.clear();
  if (state.range(0) == 1)
    p.block_times = {0.01, 0.01, 0.02, 0.02, 0.03, 0.03, 0.04, 0.04, 0.05, 0.05,
                     0.05, 0.05, 0.06, 0.06, 0.07, 0.07, 0.08, 0.08, 0.09, 0.09};
  if (state.range(0) == 2)
    p.block_times = {0.01, 0.02, 0.03, 0.04, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05,
                     0.1,  0.1,  0.1,  0.1,  0.15, 0.15, 0.2,  0.2,  0.25, 0.25};
  if (state.range(0) == 3)
    p.block_times = {0.01, 0.02, 0.03, 0.04, 0.05, 0.05, 0.05, 0.05, 0.1, 0.1,
                     0.1,  0.15, 0.15, 0.2,  0.2,  0.25, 0.3,  0.35, 0.4, 0.4};
  run_mpc_ticks(state, state.range(1) == 0 ? drive() : torcs_lap(), p, false);
}
BENCHMARK(BM_MpcTickBlocks)
    ->ArgsProduct({{0, 1, 2, 3}, {0}})
    ->ArgNames({"nonuniform_s", "torcs"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kDriveTicks);
BENCHMARK(BM_MpcTickBlocks)
    ->ArgsProduct({{0, 1, 2, 3}, {1}})
    ->ArgNames({"nonuniform_s", "torcs"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kTorcsTicks);

// Leg constraints (docs/mpc.md, "Leg constraints"): state.range(0) the platform (0 generic-mid,
// 1 generic-hexapod, 2 dim-hexapod), range(1) the workspace (0 the Cartesian box, 1 the legs),
// range(2) the drive (0 double-s, 1 the TORCS lap), range(3) the preview (1: 1 s of uniform
// 50 ms stages, 3: the default 3 s of 20 non-uniform stages). Warm.
void BM_MpcTickLegs(benchmark::State& state) {
  mpcue::MpcParameters p;
  if (state.range(3) == 1) p.block_times.clear();
  p.workspace = state.range(1) == 1 ? "legs" : "box";
  static const std::array<const char*, 3> platforms{"generic-mid", "generic-hexapod",
                                                    "dim-hexapod"};
  run_mpc_ticks(state, state.range(2) == 0 ? drive() : torcs_lap(), p, false,
                platforms[static_cast<std::size_t>(state.range(0))]);
}
BENCHMARK(BM_MpcTickLegs)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0}, {1, 3}})
    ->ArgNames({"platform", "legs", "torcs", "preview_s"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kDriveTicks);
BENCHMARK(BM_MpcTickLegs)
    ->ArgsProduct({{1, 2}, {0, 1}, {1}, {1, 3}})
    ->ArgNames({"platform", "legs", "torcs", "preview_s"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kTorcsTicks);

// Track preview's own share of the tick (observe and a 3 s predict with a live guess, as the MPC
// calls it): a 1.5 km circle with four 40 m corners at 20 m/s, accelerated out of at 4 m/s^2 and
// braked into at 8 m/s^2, remembered at 30 m/s on the straights; then kPreviewTicks of the next
// lap at 30 m/s (range(0) 0: the memory's speed) or at 40 m/s (1: faster, the speed profile);
// the remembered force smoothed (range(1) 1: the default force_smoothing_time) or not (0).
constexpr int kPreviewTicks = 3000;  // 30 s: less than a lap at 40 m/s, so it stays faster

void BM_TrackPreview(benchmark::State& state) {
  constexpr double kRadius = 240.0;
  const double lap = 2.0 * std::numbers::pi * kRadius;
  const auto speed = [lap](double s, double top) {
    const double quarter = lap / 4.0;
    const double d = std::fmod(s, quarter);  // a corner over each quarter's first 40 m
    if (d < 40.0) return 20.0;
    return std::min(
        {top, std::sqrt(400.0 + 8.0 * (d - 40.0)), std::sqrt(400.0 + 16.0 * (quarter - d))});
  };
  double s = 0.0, t = 0.0;
  const auto observe = [&](mpcue::TrackPreview& preview, double top) {
    mpcue::CueingReference r;
    r.t = t;
    const double ahead = speed(s + 0.5, top), behind = speed(s, top);
    r.specific_force.x() = 0.5 * (ahead * ahead - behind * behind);  // 0.5 v dv/ds over 0.5 m
    preview.observe({kRadius * std::cos(s / kRadius), kRadius * std::sin(s / kRadius)}, r);
    s += behind * kDt;
    t += kDt;
  };
  mpcue::TrackPreviewSettings settings;
  if (state.range(1) == 0) settings.force_smoothing_time = 0.0;
  mpcue::TrackPreview memory(settings, kDt);
  while (s < lap + 20.0) observe(memory, 30.0);
  const double top = state.range(0) == 1 ? 40.0 : 30.0;
  const double start_s = s, start_t = t;
  mpcue::TrackPreview preview = memory;
  std::vector<mpcue::CueingReference> live(300), future(300);
  std::vector<double> tick_us(kPreviewTicks, std::numeric_limits<double>::infinity());
  std::size_t k = 0;
  for (auto _ : state) {
    const double before = thread_cpu_us();
    observe(preview, top);
    preview.predict(future, live);
    benchmark::DoNotOptimize(future.data());
    tick_us[k] = std::min(tick_us[k], thread_cpu_us() - before);
    if (++k == tick_us.size()) {
      state.PauseTiming();
      k = 0;
      preview = memory;
      s = start_s;
      t = start_t;
      state.ResumeTiming();
    }
  }
  std::sort(tick_us.begin(), tick_us.end());
  state.counters["median_us"] = tick_us[tick_us.size() / 2];
  state.counters["max_us"] = tick_us.back();
}
BENCHMARK(BM_TrackPreview)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"faster", "smoothed"})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(kPasses* kPreviewTicks);

void BM_WashoutTick(benchmark::State& state) {
  mpcue::MotionCueingChain chain(
      mpcue::InputLimits{}, mpcue::PreprocessingParameters::side_slip(),
      std::make_unique<mpcue::ClassicalWashout>(mpcue::WashoutParameters{}, kDt),
      mpcue::platform_preset("generic-mid"), kDt);
  const auto& samples = drive();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.tick(samples[k]));
    k = (k + 1) % samples.size();
  }
}
BENCHMARK(BM_WashoutTick)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
