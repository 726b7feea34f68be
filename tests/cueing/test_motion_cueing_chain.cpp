// Safety as a property of the whole chain: for any input stream (random, spiky, NaN, lost
// samples, garbage), every command is finite and within the platform limits.
#include "mpcue/cueing/motion_cueing_chain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/linear_guess.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/oval_circuit.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

MotionCueingChain make_chain(PreprocessingMode mode, const PlatformLimits& limits) {
  PreprocessingParameters p = mode == PreprocessingMode::kBaseline
                                  ? PreprocessingParameters::baseline()
                                  : PreprocessingParameters::side_slip();
  return MotionCueingChain(
      InputLimits{}, p, std::make_unique<ClassicalWashout>(WashoutParameters{}, kDt), limits, kDt);
}

void expect_safe(const PlatformLimits& limits, const ChainTick& tick, int k) {
  ASSERT_TRUE(contains(limits, tick.command, 1e-9)) << "tick " << k;
  EXPECT_TRUE(std::isfinite(tick.reference.specific_force.sum())) << "tick " << k;
  EXPECT_TRUE(std::isfinite(tick.reference.angular_velocity.sum())) << "tick " << k;
}

double garbage(std::mt19937_64& rng) {
  // Any bit pattern: NaNs, infinities, denormals, 1e308.
  return std::bit_cast<double>(rng());
}

TEST(MotionCueingChainSafety, RandomSpikyAndNonFiniteStreamsStayInsideTheLimits) {
  for (const std::string& preset : platform_preset_names()) {
    const PlatformLimits limits = platform_preset(preset);
    for (PreprocessingMode mode : {PreprocessingMode::kBaseline, PreprocessingMode::kSideSlip}) {
      MotionCueingChain chain = make_chain(mode, limits);
      std::mt19937_64 rng(42);
      std::normal_distribution<double> normal(0.0, 1.0);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      VehicleSample s;
      for (int k = 0; k < 20000; ++k) {
        const double kind = uniform(rng);
        s.t = k * kDt;
        if (kind < 0.6) {  // a wild but finite drive: up to 6 g, fast yaw, side slip
          s.specific_force = {8.0 * normal(rng), 15.0 * normal(rng), kGravity + 5.0 * normal(rng)};
          s.angular_velocity = {0.5 * normal(rng), 0.5 * normal(rng), 1.5 * normal(rng)};
          s.velocity = {30.0 + 20.0 * normal(rng), 5.0 * normal(rng), 0.0};
        } else if (kind < 0.7) {  // kerb strike spikes
          s.specific_force.y() = (uniform(rng) < 0.5 ? -1.0 : 1.0) * (60.0 + 1e6 * uniform(rng));
        } else if (kind < 0.8) {  // non-finite values
          s.specific_force.x() = NAN;
          s.angular_velocity.z() = INFINITY;
          s.velocity.x() = -INFINITY;
        } else if (kind < 0.9) {  // garbage bytes in every field
          for (int i = 0; i < 3; ++i) {
            s.specific_force[i] = garbage(rng);
            s.angular_velocity[i] = garbage(rng);
            s.velocity[i] = garbage(rng);
            s.attitude[i] = garbage(rng);
            s.angular_acceleration[i] = garbage(rng);
          }
          s.has_attitude = uniform(rng) < 0.5;
          s.t = garbage(rng);
        } else {
          // a lost packet: the simulator repeats the last sample (nothing changes)
        }
        s.paused = uniform(rng) < 0.01;
        expect_safe(limits, chain.tick(s), k);
        if (testing::Test::HasFatalFailure()) return;
      }
    }
  }
}

TEST(MotionCueingChainSafety, SustainedExtremeCorneringNeverLeavesTheLimits) {
  // 4.5 g for a minute with the side-slip feature and a sliding car: the washout alone would
  // be asked for far more than the workspace; the chain still stays inside.
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain = make_chain(PreprocessingMode::kSideSlip, limits);
  VehicleSample s;
  for (int k = 0; k < 6000; ++k) {
    s.t = k * kDt;
    const double sign = (k / 300) % 2 == 0 ? 1.0 : -1.0;
    s.specific_force = {-10.0 * sign, 44.0 * sign, kGravity};
    s.angular_velocity = {0.0, 0.0, 1.0 * sign};
    s.velocity = {40.0, 6.0 * sign, 0.0};
    expect_safe(limits, chain.tick(s), k);
  }
}

TEST(MotionCueingChain, AtRestTheCommandIsNeutral) {
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain = make_chain(PreprocessingMode::kSideSlip, limits);
  VehicleSample rest;
  ChainTick tick;
  for (int k = 0; k < 100; ++k) tick = chain.tick(rest);
  for (const AxisState& a : tick.command.axes) EXPECT_EQ(a.position, 0.0);
  EXPECT_EQ(chain.limit_hits().ticks, 0u);
}

MotionCueingChain make_mpc_chain(
    ReferencePrediction prediction, const PlatformLimits& limits,
    const std::string& live_guess = "linear",
    double force_smoothing_time = TrackPreviewSettings{}.force_smoothing_time) {
  MpcParameters m;
  m.prediction = prediction;
  m.live_guess = live_guess;
  m.track_preview.force_smoothing_time = force_smoothing_time;
  return MotionCueingChain(InputLimits{}, PreprocessingParameters::side_slip(),
                           std::make_unique<MpcCueing>(m, limits, kDt), limits, kDt);
}

TEST(MotionCueingChain, TrackPreviewPredictsTheReferenceFromTheSecondLap) {
  // The reference does not depend on the algorithm, so one run gives the true future of the
  // other: from lap 2 on the lap memory's prediction must be near it, far nearer than `decay`'s.
  // (Unsmoothed: by design the smoothed memory spreads the oval's curvature steps over +- 1.8 m,
  // the force's expected value, not its exact future; TrackPreview.* tests the smoothing.)
  const PlatformLimits limits = platform_preset("generic-mid");
  const double lap_time = test_support::kOvalLapLength / test_support::kOvalSpeed;
  const int ticks = static_cast<int>(3.0 * lap_time / kDt);
  std::vector<CueingReference> truth;
  {
    MotionCueingChain chain = make_mpc_chain(ReferencePrediction::kDecay, limits);
    for (int n = 0; n < ticks + 400; ++n)
      truth.push_back(
          chain.tick(test_support::oval_circuit_sample(30.0 * kDt * n, n * kDt, true)).reference);
  }
  MotionCueingChain chain = make_mpc_chain(ReferencePrediction::kTrack, limits, "linear", 0.0);
  ASSERT_NE(chain.track_preview(), nullptr);
  double track_error = 0.0, decay_error = 0.0;
  long count = 0;
  for (int n = 0; n < ticks; ++n) {
    const ChainTick& tick =
        chain.tick(test_support::oval_circuit_sample(30.0 * kDt * n, n * kDt, true));
    expect_safe(limits, tick, n);
    // Lap 3, and the end of lap 2, whose horizon runs into the lap's first metres (kept from
    // lap 1 until the closing tick overwrote them: 10 times this error).
    if (n * kDt < 2.0 * lap_time - 4.0) continue;
    ASSERT_EQ(chain.track_preview()->state(), TrackPreviewState::kPreviewing) << n;
    const std::span<const CueingReference> predicted = chain.prediction();
    // The default horizon (3 s) at 100 Hz, independently of the stage layout.
    ASSERT_EQ(predicted.size(), 300u);
    for (std::size_t k = 0; k < predicted.size(); ++k) {
      const CueingReference& future = truth[static_cast<std::size_t>(n) + k + 1];
      const double decayed = std::exp(-static_cast<double>(k + 1) * kDt / 0.5);
      track_error += std::pow(predicted[k].specific_force.y() - future.specific_force.y(), 2);
      decay_error +=
          std::pow(tick.reference.specific_force.y() * decayed - future.specific_force.y(), 2);
      ++count;
    }
  }
  // RMS over every tick of the last 4 s of lap 2 and of lap 3, and over every stage of the horizon,
  // m/s^2. (The maximum is not a fair measure: the curvature steps where straight meets circle, and
  // a step remembered 1 m apart is off by its whole height for a tick.)
  track_error = std::sqrt(track_error / count);
  decay_error = std::sqrt(decay_error / count);
  EXPECT_GT(decay_error, 0.1);                // the guess is poor at a curve's entry and exit
  EXPECT_LT(track_error, 0.1 * decay_error);  // the memory is not
}

TEST(MotionCueingChain, TheFirstLapIsPlannedAsAGuessAndTheRememberedLapsAsKnown) {
  // Until the memory previews (it closes the first lap when the vehicle passes its start again,
  // and its share then grows over blend_time) the MPC plans on the live guess, with the guess
  // weights; from then on with its own. Three laps of the oval, with positions and without.
  const PlatformLimits limits = platform_preset("generic-mid");
  const double lap_time = test_support::kOvalLapLength / test_support::kOvalSpeed;
  const int ticks = static_cast<int>(3.0 * lap_time / kDt);
  for (const bool positions : {true, false}) {
    SCOPED_TRACE(positions ? "with positions" : "without");
    MpcParameters m;
    auto mpc = std::make_unique<MpcCueing>(m, limits, kDt);
    const MpcCueing& planner = *mpc;
    MotionCueingChain chain(InputLimits{}, PreprocessingParameters::side_slip(), std::move(mpc),
                            limits, kDt);
    for (int n = 0; n < ticks; ++n)
      expect_safe(limits,
                  chain.tick(test_support::oval_circuit_sample(30.0 * kDt * n, n * kDt, positions)),
                  n);
    const double guessed = static_cast<double>(planner.counters().guessed_ticks) * kDt;
    if (positions) {
      // The first lap and at most 1 s more (the blend to the memory is half done in 0.25 s).
      EXPECT_GE(guessed, lap_time - 1.0);
      EXPECT_LE(guessed, lap_time + 1.0);
    } else {
      EXPECT_EQ(planner.counters().guessed_ticks, static_cast<std::uint64_t>(ticks));
    }
  }
}

TEST(MotionCueingChain, TrackPreviewWithoutPositionsIsTheLiveGuess) {
  // Three laps, no position sent: the memory never has anything, so the track preview is its live
  // guess exactly, `decay` or `linear` (the default) as [mpc] live_guess says.
  const PlatformLimits limits = platform_preset("generic-mid");
  for (const char* live : {"decay", "linear"}) {
    SCOPED_TRACE(live);
    MotionCueingChain track = make_mpc_chain(ReferencePrediction::kTrack, limits, live);
    MotionCueingChain guess = make_mpc_chain(
        std::string(live) == "decay" ? ReferencePrediction::kDecay : ReferencePrediction::kLinear,
        limits);
    for (int n = 0; n < 9000; ++n) {
      const VehicleSample s = test_support::oval_circuit_sample(30.0 * kDt * n, n * kDt, false);
      const ChainTick& a = track.tick(s);
      const ChainTick& b = guess.tick(s);
      for (int i = 0; i < kAxes; ++i)
        ASSERT_NEAR(a.command.axes[i].position, b.command.axes[i].position, 1e-12) << n;
    }
    EXPECT_EQ(track.track_preview()->memory_points(), 0u);
    EXPECT_FALSE(track.track_preview()->has_lap());
  }
}

TEST(MotionCueingChain, TheLinearGuessIsWhatTheMpcIsShownAndOnlyWithSideSlip) {
  // The chain hands the MPC exactly LinearGuess's prediction from the tick's validated vehicle,
  // reference and cued side slip.
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain = make_mpc_chain(ReferencePrediction::kLinear, limits);
  LinearGuess guess(kDt, MpcParameters{}.decay_time);
  std::vector<CueingReference> want(chain.prediction().size());
  ASSERT_EQ(want.size(), 300u);  // the default 3 s horizon
  for (int n = 0; n < 3000; ++n) {
    const ChainTick& t =
        chain.tick(test_support::oval_circuit_sample(30.0 * kDt * n, n * kDt, true));
    guess.observe(t.reference, t.vehicle, chain.preprocessor().plausible_side_slip());
    guess.predict(want);
    const std::span<const CueingReference> got = chain.prediction();
    for (std::size_t k = 0; k < want.size(); k += 7) {
      ASSERT_EQ(got[k].specific_force, want[k].specific_force) << n << " " << k;
      ASSERT_EQ(got[k].angular_velocity, want[k].angular_velocity) << n << " " << k;
    }
  }
  // Fitted on side-slip references: asked for with another pre-processing, a clear error.
  MpcParameters m;
  m.prediction = ReferencePrediction::kLinear;
  try {
    MotionCueingChain(InputLimits{}, PreprocessingParameters::baseline(),
                      std::make_unique<MpcCueing>(m, limits, kDt), limits, kDt);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[mpc] prediction = \"linear\" needs the side-slip"),
              std::string::npos)
        << e.what();
  }
  // The track preview's default live guess there is `decay`: it runs.
  m.prediction = ReferencePrediction::kTrack;
  EXPECT_NO_THROW(MotionCueingChain(InputLimits{}, PreprocessingParameters::baseline(),
                                    std::make_unique<MpcCueing>(m, limits, kDt), limits, kDt));
}

}  // namespace
}  // namespace mpcue
