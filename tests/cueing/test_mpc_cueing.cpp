// The MPC motion cueing: its prediction model against the evaluation chain (independent code:
// exact kinematics plus the real-time vestibular models), tilt coordination emerging with the
// right signs, hard limits as a property, fallbacks, and no allocation in the tick.
#include "mpcue/cueing/mpc_cueing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;

// The defaults with uniform stages (1 s in 50 ms stages) instead of the default list.
MpcParameters uniform_defaults() {
  MpcParameters p;
  p.block_times.clear();
  return p;
}

MpcParameters short_horizon() {
  MpcParameters p;
  p.block_times.clear();  // uniform stages
  p.horizon_time = 40 * kDt;
  return p;
}

TEST(MpcModel, PredictsWhatTheEvaluationChainPerceives) {
  // Drive each subsystem model with small random inputs; turn its platform states into a
  // PlatformCommand and feed that through platform_motion_at_head + VestibularSystem. The
  // model's perceived rows must agree (up to the small-angle approximation of the tilt).
  const VestibularParameters vestibular = VestibularParameters::telban_cardullo();
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int s = 0; s < kMpcSubsystems; ++s) {
    const MpcSubsystemModel m =
        make_mpc_subsystem(static_cast<MpcSubsystemKind>(s), vestibular, kDt);
    VestibularSystem perception(vestibular, kDt);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(m.states());
    Eigen::VectorXd u = Eigen::VectorXd::Zero(m.inputs());
    double worst_f = 0.0, worst_w = 0.0, scale_f = 0.0, scale_w = 0.0;
    for (int k = 0; k < 1500; ++k) {
      if (k % 50 == 0)
        for (int i = 0; i < m.inputs(); ++i) u(i) = (i == m.linear_input ? 0.5 : 0.02) * n(rng);
      // Keep the tilt small so that sin(theta) ~ theta.
      if (m.angle >= 0 && std::abs(x(m.angle)) > 0.02) u(m.angular_input) = -x(m.rate) / kDt * 0.5;
      PlatformCommand cmd;
      if (m.position >= 0) cmd[m.linear_axis] = {x(m.position), x(m.velocity), u(m.linear_input)};
      if (m.angle >= 0) cmd[m.angular_axis] = {x(m.angle), x(m.rate), u(m.angular_input)};
      const HeadMotion head = platform_motion_at_head(cmd);
      const PerceivedMotion p = perception.step(head.specific_force, head.angular_velocity);
      if (m.has_force) {
        worst_f = std::max(worst_f,
                           std::abs(m.perceived_force.dot(x) - p.specific_force[m.force_channel]));
        scale_f = std::max(scale_f, std::abs(p.specific_force[m.force_channel]));
      }
      if (m.has_rate) {
        worst_w = std::max(worst_w,
                           std::abs(m.perceived_rate.dot(x) - p.angular_velocity[m.rate_channel]));
        scale_w = std::max(scale_w, std::abs(p.angular_velocity[m.rate_channel]));
      }
      x = m.Ad * x + m.Bd * u;
    }
    // The perception of the evaluation sees the input of tick k at tick k (ZOH over the tick);
    // the model's states at tick k have integrated it only up to tick k: a one-sample skew.
    if (m.has_force) {
      EXPECT_LT(worst_f, 0.05 * scale_f) << to_string(m.kind);
    }
    if (m.has_rate) {
      EXPECT_LT(worst_w, 0.05 * scale_w) << to_string(m.kind);
    }
    EXPECT_GT(scale_f + scale_w, 0.0);
  }
}

// The largest difference of any axis's position between two runs' commands, m or rad.
double largest_difference(const std::vector<PlatformCommand>& a,
                          const std::vector<PlatformCommand>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int i = 0; i < kAxes; ++i)
      d = std::max(d, std::abs(a[k].axes[i].position - b[k].axes[i].position));
  return d;
}

PlatformCommand run_constant(MpcCueing& mpc, const CueingReference& ref, int ticks) {
  PlatformCommand cmd;
  for (int k = 0; k < ticks; ++k) cmd = mpc.step(ref);
  return cmd;
}

TEST(MpcCueing, SustainedForwardAccelerationIsCuedNoseUp) {
  // Tilt coordination emerges from the optimisation: a sustained f_x > 0 is reproduced by the
  // gravity component of a nose-up tilt (theta < 0, docs/design.md §2), within the 3 deg/s tilt
  // rate.
  MpcCueing mpc(short_horizon(), platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {1.0, 0.0, 0.0};
  double max_rate = 0.0;
  PlatformCommand cmd;
  for (int k = 0; k < 1500; ++k) {
    cmd = mpc.step(ref);
    max_rate = std::max(max_rate, std::abs(cmd[Axis::kPitch].velocity));
  }
  EXPECT_LT(cmd[Axis::kPitch].position, -0.02);
  EXPECT_LE(max_rate, mpc.parameters().max_tilt_rate + 1e-6);
  EXPECT_NEAR(cmd[Axis::kRoll].position, 0.0, 1e-6);
}

TEST(MpcCueing, SustainedLeftTurnIsCuedRightSideDown) {
  MpcCueing mpc(short_horizon(), platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {0.0, 1.0, 0.0};
  const PlatformCommand cmd = run_constant(mpc, ref, 1500);
  EXPECT_GT(cmd[Axis::kRoll].position, 0.02);
}

TEST(MpcCueing, OnsetOfAccelerationMovesThePlatformTheSameWay) {
  // The first response to a lateral step is a translation in the step's direction.
  MpcCueing mpc(short_horizon(), platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {0.0, 2.0, 0.0};
  double first_acc = 0.0;
  for (int k = 0; k < 5; ++k) first_acc = mpc.step(ref)[Axis::kSway].acceleration;
  EXPECT_GT(first_acc, 0.1);
  ref.specific_force = {0.0, 0.0, 0.0};
  ref.angular_velocity = {0.0, 0.0, -0.3};
  MpcCueing yaw(short_horizon(), platform_preset("generic-mid"), kDt);
  double rate = 0.0;
  for (int k = 0; k < 20; ++k) rate = yaw.step(ref)[Axis::kYaw].velocity;
  EXPECT_LT(rate, -0.05);
}

TEST(MpcCueing, CommandsStayInsideTheLimitsForRandomAndSpikyReferences) {
  // Hard constraints: the MPC's own command (before any final limiter) respects every limit.
  for (const std::string& preset : platform_preset_names()) {
    const PlatformLimits limits = platform_preset(preset);
    MpcCueing mpc(short_horizon(), limits, kDt);
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    CueingReference ref;
    for (int k = 0; k < 3000; ++k) {
      if (k % 37 == 0) {
        ref.specific_force = {4.0 * n(rng), 4.0 * n(rng), 2.0 * n(rng)};
        ref.angular_velocity = {0.3 * n(rng), 0.3 * n(rng), 0.8 * n(rng)};
      }
      CueingReference r = ref;
      if (uni(rng) < 0.02) r.specific_force.y() = 1e6;    // a spike
      if (uni(rng) < 0.01) r.angular_velocity.z() = NAN;  // garbage
      r.paused = uni(rng) < 0.005;
      const PlatformCommand cmd = mpc.step(r);
      ASSERT_TRUE(contains(limits, cmd, 1e-6)) << preset << " tick " << k;
    }
  }
}

TEST(MpcCueing, WithTheDefaultHorizonRandomAndSpikyReferencesStayNearTheLimits) {
  // The default 3 s of non-uniform stages bounds the states only at the stage ends, 0.01-0.4 s
  // apart, so a plan can reach a limit faster than it can brake inside it. Such a QP is solved
  // again at the limits, then with its bounds widened to what braking from the current state
  // reaches and back inside: the bare MPC (no final limiter, its state following its own
  // command) then stays within a few millimetres of its limits. (With the state bounds dropped
  // instead, as before, it ran away: 800 m and 900 rad past the limits by the end of this stream.)
  for (const std::string& preset : platform_preset_names()) {
    const PlatformLimits limits = platform_preset(preset);
    MpcCueing mpc(MpcParameters{}, limits, kDt);
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    CueingReference ref;
    double worst_linear = 0.0, worst_angular = 0.0;
    for (int k = 0; k < 3000; ++k) {
      if (k % 37 == 0) {
        ref.specific_force = {4.0 * n(rng), 4.0 * n(rng), 2.0 * n(rng)};
        ref.angular_velocity = {0.3 * n(rng), 0.3 * n(rng), 0.8 * n(rng)};
      }
      CueingReference r = ref;
      if (uni(rng) < 0.02) r.specific_force.y() = 1e6;
      if (uni(rng) < 0.01) r.angular_velocity.z() = NAN;
      r.paused = uni(rng) < 0.005;
      const PlatformCommand cmd = mpc.step(r);
      for (int a = 0; a < kAxes; ++a) {
        const AxisLimits& l = limits.axes[static_cast<std::size_t>(a)];
        const AxisState& c = cmd.axes[static_cast<std::size_t>(a)];
        ASSERT_TRUE(std::isfinite(c.position) && std::isfinite(c.velocity)) << k;
        ASSERT_LE(std::abs(c.acceleration), l.max_acceleration) << preset << " tick " << k;
        const double over = std::max(c.position - l.max_position, l.min_position - c.position);
        (a < 3 ? worst_linear : worst_angular) =
            std::max(a < 3 ? worst_linear : worst_angular, over);
      }
    }
    std::printf("%s: furthest past a limit %.2g m, %.2g rad; %llu relaxed QPs, %llu fallbacks\n",
                preset.c_str(), worst_linear, worst_angular,
                static_cast<unsigned long long>(mpc.counters().relaxed_solves),
                static_cast<unsigned long long>(mpc.counters().fallbacks));
    EXPECT_LT(worst_linear, 5e-3) << preset;
    EXPECT_LT(worst_angular, 1e-3) << preset;
    // A few QPs of the 12000 end in the solver's numerical error on the 1e6 m/s^2 spikes (the
    // chain's input validation never lets those through): on the shifted plan, counted. This
    // bare MPC's future is a guess (the held reference), planned with the guess weights: 11-18
    // such QPs per preset, as the build rounds (7-9 with the weights for a known future).
    EXPECT_LE(mpc.counters().fallbacks, 30u) << preset;
  }
}

TEST(MpcCueing, OnAHexapodRandomAndSpikyDrivesKeepTheLegsInside) {
  // Random vehicle motion with spikes and garbage through the whole chain (validation,
  // pre-processing, the MPC planning inside each hexapod's legs, the final limiter): the MPC's
  // own command has its legs (inverse kinematics, here) inside their strokes on all but a few
  // ticks (a QP relaxed to its braking bounds may leave them: the envelope holds those), and
  // no QP falls back.
  for (const std::string& preset : hexapod_preset_names()) {
    const PlatformLimits limits = platform_preset(preset);
    const HexapodGeometry legs = hexapod_preset(preset);
    const HexapodKinematics kinematics(legs);
    MotionCueingChain chain(InputLimits{}, PreprocessingParameters::side_slip(),
                            std::make_unique<MpcCueing>(MpcParameters{}, limits, kDt, &legs),
                            limits, kDt);
    const auto* mpc = chain.algorithm().solver_diagnostics();
    ASSERT_NE(mpc, nullptr);
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    VehicleSample v;
    v.velocity = {20.0, 0.0, 0.0};
    int outside = 0;
    constexpr int kTicks = 3000;
    for (int k = 0; k < kTicks; ++k) {
      v.t = k * kDt;
      if (k % 37 == 0) {
        v.specific_force = {6.0 * n(rng), 6.0 * n(rng), kGravity + 2.0 * n(rng)};
        v.angular_velocity = {0.3 * n(rng), 0.3 * n(rng), 0.8 * n(rng)};
      }
      VehicleSample s = v;
      if (uni(rng) < 0.02) s.specific_force.y() = 1e6;    // a spike
      if (uni(rng) < 0.01) s.angular_velocity.z() = NAN;  // garbage
      const ChainTick& t = chain.tick(s);
      ASSERT_TRUE(contains(limits, t.command, 1e-9)) << preset << " tick " << k;
      PoseVector pose;
      for (int a = 0; a < kAxes; ++a)
        pose[a] = t.desired.axes[static_cast<std::size_t>(a)].position;
      const LegVector L = kinematics.leg_lengths(pose);
      for (int i = 0; i < kLegs; ++i) {
        if (!(L[i] <= legs.actuators[i].max_length + 1e-6 &&
              L[i] >= legs.actuators[i].min_length - 1e-6)) {
          ++outside;
          break;
        }
      }
    }
    std::printf("%s: legs outside their strokes on %d of %d ticks, %llu relaxed QPs\n",
                preset.c_str(), outside, kTicks,
                static_cast<unsigned long long>(mpc->counters().relaxed_solves));
    EXPECT_LE(outside, kTicks / 100) << preset;
    EXPECT_EQ(mpc->counters().fallbacks, 0u) << preset;
  }
}

TEST(MpcCueing, UnsolvedQpsFallBackToTheShiftedPlanAndAreCounted) {
  MpcParameters p = short_horizon();
  MpcCueing good(p, platform_preset("generic-mid"), kDt);
  p.max_iterations = 1;           // interior point: cannot converge on a constrained problem
  p.max_working_set_changes = 1;  // dual active set: cannot reach the active set either
  MpcCueing capped(p, platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {3.0, -3.0, 0.0};
  for (int k = 0; k < 300; ++k) {
    (void)good.step(ref);
    const PlatformCommand cmd = capped.step(ref);
    ASSERT_TRUE(contains(platform_preset("generic-mid"), cmd, 1e-6)) << k;
  }
  EXPECT_EQ(good.counters().fallbacks, 0u);
  EXPECT_GT(capped.counters().fallbacks, 0u);
  EXPECT_GT(capped.counters().iteration_limit_hits, 0u);
}

TEST(MpcCueing, AQpWhoseStateBoundsCannotHoldInsideTheMarginIsSolvedWithoutIt) {
  // The platform already past the margin's bound, moving outward, with room to brake inside
  // the platform's own limit: no plan can keep the margin, but one keeps the limit. That QP is
  // solved again without the margin (counted), not left to the fallback plan.
  const PlatformLimits limits = platform_preset("generic-mid");
  for (const double margin : {0.02, 0.1}) {
    MpcParameters p = short_horizon();
    p.limit_margin = margin;
    p.block_time = 0.0;  // bounds at every period (blocked stages bound only their ends)
    MpcCueing mpc(p, limits, kDt);
    const CueingReference rest;
    (void)mpc.step(rest);
    const AxisLimits& surge = limits[Axis::kSurge];
    const double room = 0.5 * margin * surge.max_position;  // to the limit, past the margin
    // Outward at the speed that brakes to rest in half that room at full deceleration.
    const double speed = std::sqrt(room * surge.max_acceleration);
    PlatformCommand sent;
    sent[Axis::kSurge] = AxisState{surge.max_position - room - speed * kDt, speed, 0.0};
    mpc.track_actual(sent);
    const PlatformCommand cmd = mpc.step(rest);
    const std::size_t surge_pitch = 0;  // MpcSubsystemKind::kLongitudinalPitch
    EXPECT_EQ(mpc.last_tick().status[surge_pitch], solver::Status::kSolved) << margin;
    EXPECT_TRUE(mpc.last_tick().relaxed[surge_pitch]) << margin;
    EXPECT_EQ(mpc.counters().relaxed_solves, 1u) << margin;
    EXPECT_EQ(mpc.counters().fallbacks, 0u) << margin;
    // The QP it shows (--dump-qp) is the one it solved: bounds at the platform's own limits,
    // which its solution keeps.
    const MpcQpView qp = mpc.last_qp(MpcSubsystemKind::kLongitudinalPitch);
    EXPECT_EQ(qp.stage->ubx[1](0), surge.max_position) << margin;
    for (int k = 1; k <= qp.stages; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      for (int b = 0; b < qp.data->nbx(); ++b) {
        const double x = qp.solution->x[ku](qp.data->idxbx[static_cast<std::size_t>(b)]);
        EXPECT_LE(x, qp.stage->ubx[ku](b) + 1e-9) << margin << " stage " << k;
        EXPECT_GE(x, qp.stage->lbx[ku](b) - 1e-9) << margin << " stage " << k;
      }
    }
    EXPECT_LT(cmd[Axis::kSurge].acceleration, -0.25 * surge.max_acceleration) << margin;  // brakes
    EXPECT_TRUE(contains(limits, cmd, 1e-9)) << margin;
    for (int k = 0; k < 200; ++k) ASSERT_TRUE(contains(limits, mpc.step(rest), 1e-9)) << k;
    EXPECT_EQ(mpc.counters().fallbacks, 0u) << margin;
  }
}

TEST(MpcCueing, PausedWashesOutToNeutral) {
  MpcCueing mpc(short_horizon(), platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {2.0, 2.0, 0.0};
  ref.angular_velocity = {0.0, 0.0, 0.3};
  (void)run_constant(mpc, ref, 300);
  ref.paused = true;
  const PlatformCommand cmd = run_constant(mpc, ref, 3000);
  for (int i = 0; i < kAxes; ++i) EXPECT_LT(std::abs(cmd.axes[i].position), 5e-3) << kAxisNames[i];
}

TEST(MpcCueing, TickDoesNotAllocate) {
  MpcCueing mpc(short_horizon(), platform_preset("generic-mid"), kDt);
  CueingReference ref;
  ref.specific_force = {1.0, 2.0, 0.0};
  (void)mpc.step(ref);
  const long before = test_support::allocations();
  for (int k = 0; k < 200; ++k) {
    ref.specific_force.y() = 3.0 * std::sin(0.05 * k);
    (void)mpc.step(ref);
  }
  EXPECT_EQ(test_support::allocations(), before);
  std::vector<int> v(3);  // the counter counts
  EXPECT_GT(test_support::allocations(), before);
}

TEST(MpcCueing, TheAllocationCounterSeesEigensOwnAllocations) {
  // A copy of a run-time-sized Eigen vector (a Map bound to a const VectorXd&, say) allocates
  // with std::malloc, which operator new's count does not see.
  if (!test_support::counts_malloc()) GTEST_SKIP() << "AddressSanitizer keeps its own malloc";
  const Eigen::VectorXd source = Eigen::VectorXd::LinSpaced(64, 0.0, 1.0);
  const Eigen::Map<const Eigen::VectorXd> view(source.data(), source.size());
  const long before = test_support::allocations();
  const Eigen::VectorXd& copy = view;  // a temporary: allocates
  EXPECT_EQ(copy.size(), 64);
  EXPECT_GT(test_support::allocations(), before);
}

TEST(MpcCueing, TickInsideAHexapodsLegsDoesNotAllocate) {
  const HexapodGeometry legs = hexapod_preset("dim-hexapod");
  MpcCueing mpc(MpcParameters{}, platform_preset("dim-hexapod"), kDt, &legs);
  ASSERT_TRUE(mpc.plans_legs());
  CueingReference ref;
  ref.specific_force = {1.0, 2.0, 0.0};
  (void)mpc.step(ref);
  const long before = test_support::allocations();
  for (int k = 0; k < 200; ++k) {
    ref.specific_force.y() = 4.0 * std::sin(0.05 * k);
    ref.angular_velocity.z() = 0.4 * std::cos(0.05 * k);
    (void)mpc.step(ref);
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_GT(mpc.counters().leg_linearisation.samples, 0u);
  // Without legs, or with workspace = "box", the MPC plans in the Cartesian box.
  EXPECT_FALSE(MpcCueing(MpcParameters{}, platform_preset("dim-hexapod"), kDt).plans_legs());
  MpcParameters box;
  box.workspace = "box";
  EXPECT_FALSE(MpcCueing(box, platform_preset("dim-hexapod"), kDt, &legs).plans_legs());
  box.workspace = "cartesian";
  EXPECT_THROW(MpcCueing(box, platform_preset("dim-hexapod"), kDt, &legs), std::invalid_argument);
}

TEST(MpcCueing, MoveBlockingCuesLikeThePlanOfEveryPeriod) {
  // Inputs held over 5 periods in the plan (the default) against a plan of every period: on a
  // lateral step and a yaw pulse the commands agree to a few percent of their size, and the
  // QPs have horizon / block stages.
  MpcParameters fine = short_horizon();
  fine.block_time = 0.0;
  MpcParameters blocked = short_horizon();
  blocked.block_time = 5 * kDt;
  const PlatformLimits limits = platform_preset("generic-mid");
  MpcCueing a(fine, limits, kDt);
  MpcCueing b(blocked, limits, kDt);
  EXPECT_EQ(a.stages(), 40);
  EXPECT_EQ(b.stages(), 8);
  EXPECT_EQ(b.last_qp(MpcSubsystemKind::kLateralRoll).stages, 8);
  CueingReference ref;
  double diff = 0.0, size = 0.0;
  for (int k = 0; k < 600; ++k) {
    ref.specific_force = {0.0, k < 300 ? 1.5 : 0.0, 0.0};
    ref.angular_velocity = {0.0, 0.0, k > 100 && k < 150 ? 0.3 : 0.0};
    const PlatformCommand ca = a.step(ref), cb = b.step(ref);
    for (Axis axis : {Axis::kSway, Axis::kRoll, Axis::kYaw}) {
      const double range = limits[axis].max_position;  // each axis relative to its own travel
      diff = std::max(diff, std::abs(ca[axis].position - cb[axis].position) / range);
      size = std::max(size, std::abs(ca[axis].position) / range);
    }
  }
  EXPECT_GT(size, 0.1);
  EXPECT_LT(diff, 0.1 * size);
}

TEST(MpcCueing, AnOracleWithoutForesightIsTheDecayGuessAndWithTheHorizonTheOracle) {
  // oracle_foresight limits what the oracle knows of the future; beyond, the last known
  // reference decays with decay_time. So with 0 s it must plan exactly as `decay`, with the
  // whole horizon (3 s, the default list) exactly as the unlimited oracle, and with 0.5 s like
  // neither. The future is a lateral pulse and a yaw pulse that `decay` cannot see coming.
  const PlatformLimits limits = platform_preset("generic-mid");
  std::vector<CueingReference> refs(700);
  for (std::size_t k = 0; k < refs.size(); ++k) {
    refs[k].t = static_cast<double>(k) * kDt;
    refs[k].specific_force = {0.0, k > 200 && k < 400 ? 2.0 : 0.0, 0.0};
    refs[k].angular_velocity = {0.0, 0.0, k > 250 && k < 300 ? 0.2 : 0.0};
  }
  const auto run = [&](ReferencePrediction prediction, double foresight) {
    MpcParameters p;
    p.prediction = prediction;
    p.oracle_foresight = foresight;
    // One set of weights: `decay` plans a guess, with the guess weights.
    p.guess_longitudinal = p.longitudinal;
    p.guess_lateral = p.lateral;
    MpcCueing mpc(p, limits, kDt);
    std::vector<PlatformCommand> out;
    for (std::size_t k = 0; k + 1 < refs.size(); ++k) {
      mpc.preview(std::span<const CueingReference>(refs).subspan(k + 1), Foresight::kKnown);
      out.push_back(mpc.step(refs[k]));
    }
    return out;
  };
  const auto decay = run(ReferencePrediction::kDecay, 100.0);
  const auto oracle = run(ReferencePrediction::kOracle, 100.0);
  EXPECT_EQ(largest_difference(run(ReferencePrediction::kOracle, 0.0), decay), 0.0);
  EXPECT_EQ(largest_difference(run(ReferencePrediction::kOracle, 3.0), oracle), 0.0);
  const auto half_second = run(ReferencePrediction::kOracle, 0.5);
  EXPECT_GT(largest_difference(decay, oracle), 0.01);  // m or rad: the preview matters here
  EXPECT_GT(largest_difference(half_second, decay), 1e-3);
  EXPECT_GT(largest_difference(half_second, oracle), 1e-3);
  MpcParameters p;
  p.oracle_foresight = -0.1;
  EXPECT_THROW(MpcCueing(p, limits, kDt), std::invalid_argument);
}

TEST(MpcCueing, AGuessedFutureIsPlannedWithTheGuessWeights) {
  // The same future, told known and told guessed: guessed, the MPC must plan exactly as an MPC
  // whose own weights are the guess weights plans it known, and known as it did before. Both
  // tilt subsystems get guess weights of their own; a lateral pulse and a braking one.
  const PlatformLimits limits = platform_preset("generic-mid");
  std::vector<CueingReference> refs(700);
  for (std::size_t k = 0; k < refs.size(); ++k) {
    refs[k].t = static_cast<double>(k) * kDt;
    refs[k].specific_force = {k > 300 && k < 450 ? -4.0 : 0.0, k > 200 && k < 400 ? 2.0 : 0.0, 0.0};
  }
  MpcParameters mine;  // the track prediction, the default: its future comes in by preview()
  mine.guess_longitudinal.position = 10.0;
  mine.guess_longitudinal.velocity = 20.0;
  mine.guess_lateral.velocity = 10.0;
  mine.guess_lateral.perceived_rate = 5.0;
  MpcParameters theirs = mine;  // the guess weights as its own
  theirs.longitudinal = mine.guess_longitudinal;
  theirs.lateral = mine.guess_lateral;
  const auto run = [&](const MpcParameters& p, Foresight foresight, std::uint64_t* guessed) {
    MpcCueing mpc(p, limits, kDt);
    std::vector<PlatformCommand> out;
    for (std::size_t k = 0; k + 1 < refs.size(); ++k) {
      mpc.preview(std::span<const CueingReference>(refs).subspan(k + 1), foresight);
      out.push_back(mpc.step(refs[k]));
    }
    *guessed = mpc.counters().guessed_ticks;
    return out;
  };
  std::uint64_t guessed_ticks = 0, known_ticks = 0, theirs_ticks = 0;
  const auto guessed = run(mine, Foresight::kGuessed, &guessed_ticks);
  const auto known = run(mine, Foresight::kKnown, &known_ticks);
  const auto with_their_weights = run(theirs, Foresight::kKnown, &theirs_ticks);
  EXPECT_EQ(largest_difference(guessed, with_their_weights), 0.0);
  EXPECT_GT(largest_difference(guessed, known), 0.01);  // m or rad: the weights matter here
  EXPECT_EQ(guessed_ticks, refs.size() - 1);
  EXPECT_EQ(known_ticks, 0u);
  EXPECT_EQ(theirs_ticks, 0u);
  // The oracle's future is known, however the preview is told.
  MpcParameters oracle = mine;
  oracle.prediction = ReferencePrediction::kOracle;
  std::uint64_t oracle_ticks = 0;
  EXPECT_EQ(largest_difference(run(oracle, Foresight::kGuessed, &oracle_ticks), known), 0.0);
  EXPECT_EQ(oracle_ticks, 0u);
  // A guess weight out of range is refused, naming its section.
  MpcParameters bad = mine;
  bad.guess_lateral.position = -1.0;
  try {
    MpcCueing rejected(bad, limits, kDt);
    ADD_FAILURE() << "a negative guess weight was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[mpc.guess.lateral]"), std::string::npos) << e.what();
  }
}

TEST(MpcCueing, RejectsInvalidParameters) {
  MpcParameters p = uniform_defaults();
  p.horizon_time = 0.0;
  EXPECT_THROW(MpcCueing(p, platform_preset("generic-mid"), kDt), std::invalid_argument);
  p = uniform_defaults();
  p.block_time = 0.8;  // 1.25 stages of the 1 s horizon: one
  EXPECT_THROW(MpcCueing(p, platform_preset("generic-mid"), kDt), std::invalid_argument);
  p.block_time = -0.05;
  EXPECT_THROW(MpcCueing(p, platform_preset("generic-mid"), kDt), std::invalid_argument);
  p = uniform_defaults();
  p.lateral.position = -1.0;
  EXPECT_THROW(MpcCueing(p, platform_preset("generic-mid"), kDt), std::invalid_argument);
  EXPECT_THROW((void)reference_prediction_from_string("crystal-ball"), std::invalid_argument);
  p = uniform_defaults();
  p.solver = "simplex";
  EXPECT_THROW(MpcCueing(p, platform_preset("generic-mid"), kDt), std::invalid_argument);
}

// The settings the MPC solves with: what [mpc] asks, with the costates off (it reads only the
// plan), the complementarity tolerance a tenth of the residuals'.
TEST(MpcCueing, SolverSettingsAreTheParametersWithTheCostatesOff) {
  MpcParameters p;
  p.solver = "interior_point";
  p.tolerance = 1e-5;
  p.max_iterations = 17;
  p.time_budget_s = 0.002;
  const solver::Settings s = mpc_solver_settings(p);
  EXPECT_EQ(s.method, solver::Method::kInteriorPoint);
  EXPECT_EQ(s.tol_primal, 1e-5);
  EXPECT_EQ(s.tol_dual, 1e-5);
  EXPECT_DOUBLE_EQ(s.tol_comp, 1e-6);
  EXPECT_EQ(s.max_iterations, 17);
  EXPECT_EQ(s.time_limit_s, 0.002);
  EXPECT_FALSE(s.costates);
  p.solver = "auto";
  EXPECT_EQ(mpc_solver_settings(p).method, solver::Method::kAuto);
  p.solver = "dual_active_set";
  EXPECT_EQ(mpc_solver_settings(p).method, solver::Method::kDualActiveSet);
  p.solver = "simplex";
  EXPECT_THROW((void)mpc_solver_settings(p), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
