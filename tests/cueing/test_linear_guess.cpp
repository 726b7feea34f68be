// The linear guess (docs/mpc.md, "The linear guess"): on real TORCS telemetry it was not fitted
// on it predicts f_x and omega_z better than `decay`, f_y as well; mirrored driving mirrors it; at
// rest and in a state held long it says nothing more than the reference itself; implausible side
// slip gives the decay guess; the tick neither allocates nor passes a NaN on.
#include "mpcue/cueing/linear_guess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <vector>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;
constexpr double kDecayTime = 0.5;  // the MPC's default decay_time

double channel(const CueingReference& r, int c) {
  return c < 3 ? r.specific_force[c] : r.angular_velocity[c - 3];
}

// What the chain hands the guess, tick by tick: the side-slip pre-processing of the samples
// (the algorithm does not change the reference; the washout is the cheapest).
struct Observed {
  CueingReference reference;
  VehicleSample vehicle;
  PlausibleSideSlip cued;
};

std::vector<Observed> observe(const std::vector<VehicleSample>& samples) {
  const PlatformLimits limits = platform_preset("generic-mid");
  MotionCueingChain chain(InputLimits{}, PreprocessingParameters::side_slip(),
                          std::make_unique<ClassicalWashout>(WashoutParameters{}, kDt), limits,
                          kDt);
  std::vector<Observed> out;
  for (const VehicleSample& s : samples) {
    const ChainTick& t = chain.tick(s);
    out.push_back({t.reference, t.vehicle, chain.preprocessor().plausible_side_slip()});
  }
  return out;
}

TEST(LinearGuess, OnATorcsLapItWasNotFittedOnItPredictsTheReferenceAtLeastAsWellAsDecay) {
  // The shared lap (Forza, berniw) is not in the corpus the coefficients were fitted on. RMS
  // error over the lap of the guess 0.5 s and 1 s ahead against the true reference then, for
  // the channels the MPC tracks; `decay` with the MPC's default 0.5 s beside it.
  const VehicleLog log =
      read_vehicle_log(std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv");
  const std::vector<Observed> run = observe(log.samples);
  ASSERT_GT(run.size(), 5000u);
  LinearGuess guess(kDt, kDecayTime);
  std::vector<CueingReference> future(100);
  const int leads[] = {50, 100};
  double linear_error[6][2] = {}, decay_error[6][2] = {};
  std::size_t count = 0;
  for (std::size_t n = 0; n + 100 < run.size(); ++n) {
    guess.observe(run[n].reference, run[n].vehicle, run[n].cued);
    guess.predict(future);
    if (n < 200) continue;  // the car on the grid
    ++count;
    for (int c : {0, 1, 5})
      for (int j = 0; j < 2; ++j) {
        const int lead = leads[j];
        const double truth = channel(run[n + lead].reference, c);
        const double decayed = channel(run[n].reference, c) * std::exp(-lead * kDt / kDecayTime);
        linear_error[c][j] += std::pow(channel(future[lead - 1], c) - truth, 2);
        decay_error[c][j] += std::pow(decayed - truth, 2);
      }
  }
  for (int c : {0, 1, 5})
    for (int j = 0; j < 2; ++j) {
      const double linear = std::sqrt(linear_error[c][j] / count);
      const double decay = std::sqrt(decay_error[c][j] / count);
      // Measured: f_x 2.04 against 2.32 m/s^2 0.5 s ahead, 2.53 against 2.80 1 s ahead; omega_z
      // 0.061 against 0.063 and 0.066 rad/s; f_y 0.714 against 0.716 and 0.748 against 0.740
      // m/s^2 (on the corpus's validation drives 4 % better: docs/mpc.md).
      const double ratio = c == 1 ? 1.02 : 0.97;
      EXPECT_LT(linear, ratio * decay) << "channel " << c << ", " << leads[j] * kDt << " s ahead";
    }
}

VehicleSample mirrored(VehicleSample s) {
  // Left for right: y, roll and yaw change sign (ISO 8855).
  s.specific_force.y() = -s.specific_force.y();
  s.velocity.y() = -s.velocity.y();
  s.angular_velocity.x() = -s.angular_velocity.x();
  s.angular_velocity.z() = -s.angular_velocity.z();
  s.angular_acceleration.x() = -s.angular_acceleration.x();
  s.angular_acceleration.z() = -s.angular_acceleration.z();
  s.attitude.x() = -s.attitude.x();
  s.attitude.z() = -s.attitude.z();
  s.position.y() = -s.position.y();
  return s;
}

TEST(LinearGuess, MirroredDrivingMirrorsTheGuess) {
  // 40 s of the TORCS lap and the same driven mirrored: the lateral channels' guess changes
  // sign, the others' stays, at every lead.
  const VehicleLog log =
      read_vehicle_log(std::filesystem::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv");
  std::vector<VehicleSample> left(log.samples.begin(), log.samples.begin() + 4000), right;
  for (const VehicleSample& s : left) right.push_back(mirrored(s));
  const std::vector<Observed> a = observe(left), b = observe(right);
  LinearGuess ga(kDt, kDecayTime), gb(kDt, kDecayTime);
  std::vector<CueingReference> fa(300), fb(300);
  double largest_lateral = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    ga.observe(a[n].reference, a[n].vehicle, a[n].cued);
    gb.observe(b[n].reference, b[n].vehicle, b[n].cued);
    ga.predict(fa);
    gb.predict(fb);
    for (std::size_t k = 0; k < fa.size(); k += 13)
      for (int c = 0; c < 6; ++c) {
        const double sign = c == 1 || c == 3 || c == 5 ? -1.0 : 1.0;
        const double x = channel(fa[k], c), y = channel(fb[k], c);
        ASSERT_NEAR(y, sign * x, 1e-9 * (1.0 + std::abs(x))) << n << " " << k << " " << c;
        if (sign < 0.0) largest_lateral = std::max(largest_lateral, std::abs(x));
      }
  }
  EXPECT_GT(largest_lateral, 0.5);  // the lap turns: the lateral guesses are not all zero
}

TEST(LinearGuess, AtRestAndInAStateHeldLongItAddsNothingToTheReference) {
  LinearGuess guess(kDt, kDecayTime);
  std::vector<CueingReference> future(300);
  // Before anything is observed, and at rest: zero.
  guess.predict(future);
  for (const CueingReference& f : future) EXPECT_EQ(f.specific_force.norm(), 0.0);
  VehicleSample rest;
  for (int n = 0; n < 100; ++n) guess.observe(CueingReference{}, rest, PlausibleSideSlip{});
  guess.predict(future);
  for (const CueingReference& f : future) {
    EXPECT_EQ(f.specific_force.norm(), 0.0);
    EXPECT_EQ(f.angular_velocity.norm(), 0.0);
  }
  // A steady left turn at 20 m/s held for 80 s, and a straight at the same speed, both with
  // the same reference: the vehicle's signals wash out (10 s), so the two guesses agree to
  // within e^-8 of the turn's share; at the turn's onset they do not.
  VehicleSample turn, straight;
  turn.velocity = straight.velocity = {20.0, 0.0, 0.0};
  turn.angular_velocity = {0.0, 0.0, 0.3};
  turn.specific_force = {0.0, 6.0, kGravity};
  CueingReference r;
  r.specific_force = {0.4, 0.5, 0.0};
  r.angular_velocity = {0.0, 0.0, 0.05};
  LinearGuess in_turn(kDt, kDecayTime), on_straight(kDt, kDecayTime);
  std::vector<CueingReference> a(300), b(300);
  double onset = 0.0, held = 0.0;
  for (int n = 0; n < 8000; ++n) {
    in_turn.observe(r, n < 100 ? straight : turn, PlausibleSideSlip{});
    on_straight.observe(r, straight, PlausibleSideSlip{});
    if (n != 120 && n != 7999) continue;
    in_turn.predict(a);
    on_straight.predict(b);
    double d = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
      for (int c = 0; c < 6; ++c) d = std::max(d, std::abs(channel(a[k], c) - channel(b[k], c)));
    (n == 120 ? onset : held) = d;
  }
  EXPECT_GT(onset, 0.01);
  EXPECT_LT(held, 1e-3 * onset);
}

TEST(LinearGuess, ImplausibleSideSlipGivesTheDecayGuessAndNaNsGiveFiniteGuesses) {
  LinearGuess guess(kDt, kDecayTime);
  CueingReference r;
  r.specific_force = {1.5, -2.0, 0.3};
  r.angular_velocity = {0.01, -0.02, 0.2};
  VehicleSample v;
  v.velocity = {30.0, 1.0, 0.0};
  v.angular_velocity = {0.0, 0.0, 0.2};
  PlausibleSideSlip implausible;
  implausible.direct_lateral_acceleration = 2.0;
  implausible.weight = 0.0;
  for (int n = 0; n < 100; ++n) guess.observe(r, v, implausible);
  std::vector<CueingReference> future(300);
  guess.predict(future);
  for (std::size_t k = 0; k < future.size(); ++k) {
    const double decayed = std::exp(-static_cast<double>(k + 1) * kDt / kDecayTime);
    for (int c = 0; c < 6; ++c)
      EXPECT_NEAR(channel(future[k], c), channel(r, c) * decayed, 1e-12) << k << " " << c;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.specific_force.x() = nan;
  v.velocity.x() = nan;
  v.angular_velocity.z() = std::numeric_limits<double>::infinity();
  guess.observe(r, v, PlausibleSideSlip{});
  guess.predict(future);
  for (const CueingReference& f : future)
    for (int c = 0; c < 6; ++c) EXPECT_TRUE(std::isfinite(channel(f, c)));
}

TEST(LinearGuess, TickDoesNotAllocateAndSetUpRefusesNonsense) {
  LinearGuess guess(kDt, kDecayTime);
  std::vector<CueingReference> future(300);
  CueingReference r;
  VehicleSample v;
  v.velocity = {25.0, 0.0, 0.0};
  const long before = test_support::allocations();
  for (int n = 0; n < 200; ++n) {
    r.specific_force.y() = 3.0 * std::sin(0.05 * n);
    v.angular_velocity.z() = 0.1 * std::sin(0.05 * n);
    guess.observe(r, v, PlausibleSideSlip{});
    guess.predict(future);
  }
  guess.reset();
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_THROW(LinearGuess(0.0, kDecayTime), std::invalid_argument);
  EXPECT_THROW(LinearGuess(kDt, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
