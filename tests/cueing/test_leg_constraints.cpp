// LegConstraints (docs/mpc.md, "Leg constraints"): the per-axis boxes the MPC's stages take on a
// hexapod. Checked against leg lengths written independently from eq. (H1)
// (support/hexapod_truth.hpp) and their Jacobian by central differences, at every one of the
// 64 corners of each box, over random predicted poses of both hexapod presets.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "mpcue/cueing/leg_constraints.hpp"
#include "mpcue/platform/presets.hpp"
#include "support/hexapod_truth.hpp"

namespace mpcue {
namespace {

using test::leg_lengths_of;
using test::leg_rates_of;

HexapodJacobian central_difference_jacobian(const HexapodGeometry& g, const PoseVector& q) {
  HexapodJacobian J;
  constexpr double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    PoseVector up = q, down = q;
    up[j] += h;
    down[j] -= h;
    J.col(j) = (leg_lengths_of(g, up) - leg_lengths_of(g, down)) / (2.0 * h);
  }
  return J;
}

// The shrunk strokes, from the definition (a share of neutral-to-end kept), and the shrunk
// acceleration and jerk limits the legs' braking is judged with.
struct Strokes {
  LegVector min, max, velocity, acceleration, jerk;
};
Strokes strokes(const HexapodGeometry& g, double margin) {
  Strokes s;
  const LegVector neutral = leg_lengths_of(g, PoseVector::Zero());
  for (int i = 0; i < kLegs; ++i) {
    s.min[i] = neutral[i] - (1.0 - margin) * (neutral[i] - g.actuators[i].min_length);
    s.max[i] = neutral[i] + (1.0 - margin) * (g.actuators[i].max_length - neutral[i]);
    s.velocity[i] = (1.0 - margin) * g.actuators[i].max_velocity;
    s.acceleration[i] = (1.0 - margin) * g.actuators[i].max_acceleration;
    s.jerk[i] = (1.0 - margin) * g.actuators[i].max_jerk;
  }
  return s;
}

// The distance a leg moving at v covers while braking: the deceleration ramped up at the jerk
// limit J, then held at A (the ramp's distance to first order, as docs/mpc.md states it).
double braking_distance(double v, double A, double J) {
  return v * v / (2.0 * A) + v * A / (2.0 * J);
}

PoseVector corner(const PoseBox& box, int bits) {
  PoseVector q;
  for (int j = 0; j < 6; ++j) q[j] = (bits >> j) & 1 ? box.upper[j] : box.lower[j];
  return q;
}

// The Cartesian room of the preset's platform limits.
PoseBox room_of(const std::string& preset) {
  const PlatformLimits limits = platform_preset(preset);
  PoseBox room;
  for (int j = 0; j < 6; ++j) {
    room.lower[j] = limits.axes[static_cast<std::size_t>(j)].min_position;
    room.upper[j] = limits.axes[static_cast<std::size_t>(j)].max_position;
  }
  return room;
}

// One hexapod preset's legs (margin 2 %), their shrunk strokes and the Cartesian room.
class LegBoxes : public ::testing::TestWithParam<std::string> {
 protected:
  static constexpr double kMargin = 0.02;
  const HexapodGeometry g = hexapod_preset(GetParam());
  const LegConstraints legs{g, kMargin};
  const Strokes s = strokes(g, kMargin);
  const PoseBox room = room_of(GetParam());
};

TEST_P(LegBoxes, EveryCornerKeepsTheLinearisedLegsInsideTheShrunkStrokes) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> share(-1.0, 1.0);
  int inside_centres = 0, shrunk = 0;
  for (int trial = 0; trial < 400; ++trial) {
    // Predicted poses anywhere in the room, some of them outside a stroke.
    PoseVector predicted;
    // (every other one nearer neutral, where most centres are inside every stroke).
    const double reach = trial % 2 == 0 ? 1.0 : 0.4;
    for (int j = 0; j < 6; ++j)
      predicted[j] = reach * share(rng) * (share(rng) > 0 ? room.upper[j] : -room.lower[j]);
    LegConstraints::Linearisation at;
    legs.linearise(predicted, room, at);
    ASSERT_TRUE(at.centre.isApprox(predicted.cwiseMax(room.lower).cwiseMin(room.upper)));
    // The linearisation is the true legs and their Jacobian at the centre.
    const LegVector L = leg_lengths_of(g, at.centre);
    const HexapodJacobian J = central_difference_jacobian(g, at.centre);
    ASSERT_LT((at.lengths - L).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_LT((at.jacobian - J).cwiseAbs().maxCoeff(), 1e-7);
    const PoseBox box = legs.pose_box(at, room);
    // Inside the room, and about the centre (the last plan stays feasible).
    for (int j = 0; j < 6; ++j) {
      ASSERT_GE(box.lower[j], room.lower[j] - 1e-15);
      ASSERT_LE(box.upper[j], room.upper[j] + 1e-15);
      ASSERT_LE(box.lower[j], at.centre[j]);
      ASSERT_GE(box.upper[j], at.centre[j]);
    }
    const bool inside = (L - s.max).maxCoeff() <= 0.0 && (s.min - L).maxCoeff() <= 0.0;
    inside_centres += inside;
    bool any_shrunk = false;
    for (int j = 0; j < 6; ++j)
      any_shrunk |= box.lower[j] > room.lower[j] || box.upper[j] < room.upper[j];
    shrunk += any_shrunk;
    for (int bits = 0; bits < 64; ++bits) {
      const PoseVector q = corner(box, bits);
      const LegVector linear = L + J * (q - at.centre);
      for (int i = 0; i < kLegs; ++i) {
        if (inside) {
          EXPECT_LE(linear[i], s.max[i] + 1e-9) << "trial " << trial << " leg " << i;
          EXPECT_GE(linear[i], s.min[i] - 1e-9) << "trial " << trial << " leg " << i;
        } else {
          // A leg already outside may not go further out; one inside stays inside.
          EXPECT_LE(linear[i], std::max(s.max[i], L[i]) + 1e-9) << "trial " << trial;
          EXPECT_GE(linear[i], std::min(s.min[i], L[i]) - 1e-9) << "trial " << trial;
        }
      }
    }
  }
  // Both kinds of centre, and boxes the legs cut (the room's corners are beyond the strokes).
  EXPECT_GT(inside_centres, 40);
  EXPECT_LT(inside_centres, 390);
  EXPECT_GT(shrunk, 300);
}

TEST_P(LegBoxes, NearTheCentreTheTrueLegsAgreeWithTheLinearisedToSecondOrder) {
  // What the MPC's plan moves by from one tick's linearisation: millimetres and milliradians.
  // The error of (L1) at the corners of a box of half-width h is below 1 mm at h = 1 cm (and
  // 10 mrad) on all six axes at once, and a quarter of that at h / 2 (second order).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> share(-1.0, 1.0);
  const auto worst_error = [&](const LegConstraints::Linearisation& at, double h) {
    PoseBox box{at.centre, at.centre};
    box.lower.array() -= h;
    box.upper.array() += h;
    double worst = 0.0;
    for (int bits = 0; bits < 64; ++bits) {
      const PoseVector q = corner(box, bits);
      worst = std::max(
          worst, (legs.predicted_lengths(at, q) - leg_lengths_of(g, q)).cwiseAbs().maxCoeff());
    }
    return worst;
  };
  for (int trial = 0; trial < 100; ++trial) {
    PoseVector predicted;
    for (int j = 0; j < 6; ++j) predicted[j] = 0.5 * share(rng) * room.upper[j];
    LegConstraints::Linearisation at;
    legs.linearise(predicted, room, at);
    const double full = worst_error(at, 0.01), half = worst_error(at, 0.005);
    EXPECT_LT(full, 1e-3) << "trial " << trial;
    EXPECT_GT(half, 0.2 * full) << "trial " << trial;
    EXPECT_LT(half, 0.3 * full) << "trial " << trial;
  }
}

TEST_P(LegBoxes, EveryRateCornerKeepsTheLegRatesWithinTheShrunkLimit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> share(-1.0, 1.0);
  int cut = 0, slow = 0;
  for (int trial = 0; trial < 200; ++trial) {
    PoseVector predicted, rate;
    for (int j = 0; j < 6; ++j) predicted[j] = 0.5 * share(rng) * room.upper[j];
    // Rates up to three times the legs' limit, so that combinations exceed it.
    PoseBox rates;
    for (int j = 0; j < 6; ++j) {
      const double v = (j < 3 ? 1.0 : 2.0) * (1.0 + share(rng));
      rates.lower[j] = -v;
      rates.upper[j] = v;
      rate[j] = (trial % 2 == 0 ? 0.3 : 0.05) * share(rng) * v;
    }
    LegConstraints::Linearisation at;
    legs.linearise(predicted, room, at);
    const PoseBox box = legs.rate_box(at, rate, rates);
    bool shrunk = false;
    for (int j = 0; j < 6; ++j)
      shrunk |= box.lower[j] > rates.lower[j] || box.upper[j] < rates.upper[j];
    cut += shrunk;
    const LegVector centre_rates = leg_rates_of(g, at.centre, rate);
    // Each leg's limit towards each stroke: its velocity limit, and the speed it can brake
    // from inside the (unshrunk) stroke, found here by bisection on the braking distance.
    const LegVector L = leg_lengths_of(g, at.centre);
    LegVector towards_max, towards_min;
    for (int i = 0; i < kLegs; ++i) {
      const auto arrival = [&](double room_left) {
        double lo = 0.0, hi = 10.0;
        for (int n = 0; n < 200; ++n) {
          const double v = 0.5 * (lo + hi);
          (braking_distance(v, s.acceleration[i], s.jerk[i]) <= room_left ? lo : hi) = v;
        }
        return lo;
      };
      towards_max[i] = std::min(s.velocity[i], arrival(g.actuators[i].max_length - L[i]));
      towards_min[i] = std::min(s.velocity[i], arrival(L[i] - g.actuators[i].min_length));
      EXPECT_NEAR(legs.lengthening_limit(at)[i], towards_max[i], 1e-9) << "trial " << trial;
      EXPECT_NEAR(legs.shortening_limit(at)[i], towards_min[i], 1e-9) << "trial " << trial;
    }
    bool inside = true, fast = false;
    for (int i = 0; i < kLegs; ++i) {
      inside &= centre_rates[i] <= towards_max[i] && -centre_rates[i] <= towards_min[i];
      fast |= centre_rates[i] > LegConstraints::kRateBoxFrom * towards_max[i] + 1e-9 ||
              -centre_rates[i] > LegConstraints::kRateBoxFrom * towards_min[i] + 1e-9;
    }
    // Legs moving at under half their limit: no cut (the rates cannot get there in a tick).
    if (!fast) {
      ++slow;
      EXPECT_EQ(box.lower, rates.lower) << "trial " << trial;
      EXPECT_EQ(box.upper, rates.upper) << "trial " << trial;
      continue;
    }
    for (int bits = 0; bits < 64; ++bits) {
      const LegVector r = leg_rates_of(g, at.centre, corner(box, bits));
      for (int i = 0; i < kLegs; ++i) {
        if (inside) {
          EXPECT_LE(r[i], towards_max[i] + 1e-7) << "trial " << trial;
          EXPECT_GE(r[i], -towards_min[i] - 1e-7) << "trial " << trial;
        }
      }
    }
  }
  EXPECT_GT(cut, 50);
  EXPECT_GT(slow, 20);
}

TEST_P(LegBoxes, NearAStrokeALegMayArriveOnlyAsFastAsItCanBrake) {
  // At the stroke a leg may not move towards it at all; far from it, at its velocity limit; in
  // between, at the speed whose braking distance is what is left (checked against the distance
  // itself, and against the envelope's own braking in docs/mpc.md's figures).
  for (int i = 0; i < kLegs; ++i) {
    EXPECT_EQ(legs.arrival_speed(i, 0.0), 0.0);
    EXPECT_EQ(legs.arrival_speed(i, -0.01), 0.0);
    for (double room_left : {1e-4, 1e-3, 4e-3, 0.02, 0.1}) {
      const double v = legs.arrival_speed(i, room_left);
      EXPECT_NEAR(braking_distance(v, s.acceleration[i], s.jerk[i]), room_left, 1e-12)
          << "leg " << i << " room " << room_left;
      EXPECT_GT(v, 0.0);
    }
    EXPECT_LT(legs.arrival_speed(i, 4e-3), 0.5 * s.velocity[i]);  // binds within the margin
    EXPECT_GT(legs.arrival_speed(i, 0.1), s.velocity[i]);         // and not far from a stroke
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, LegBoxes, ::testing::Values("generic-hexapod", "dim-hexapod"));

TEST(LegRows, ShrinkingDoesNotDependOnTheLegsOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    HexapodJacobian J;
    LegVector up, down;
    PoseVector lo, hi;
    for (int i = 0; i < kLegs; ++i) {
      for (int j = 0; j < 6; ++j) J(i, j) = u(rng);
      up[i] = 0.5 + 0.5 * u(rng);
      down[i] = 0.5 + 0.5 * u(rng);
    }
    for (int j = 0; j < 6; ++j) {
      lo[j] = -1.0 - u(rng);
      hi[j] = 1.0 + u(rng);
    }
    PoseVector lo1 = lo, hi1 = hi, lo2 = lo, hi2 = hi;
    shrink_into_leg_rows(J, up, down, lo1, hi1);
    std::array<int, kLegs> order{5, 3, 1, 0, 2, 4};
    HexapodJacobian Jp;
    LegVector upp, downp;
    for (int i = 0; i < kLegs; ++i) {
      Jp.row(i) = J.row(order[static_cast<std::size_t>(i)]);
      upp[i] = up[order[static_cast<std::size_t>(i)]];
      downp[i] = down[order[static_cast<std::size_t>(i)]];
    }
    shrink_into_leg_rows(Jp, upp, downp, lo2, hi2);
    EXPECT_EQ(lo1, lo2);
    EXPECT_EQ(hi1, hi2);
    // And each row holds at its extreme corners.
    for (int i = 0; i < kLegs; ++i) {
      double lengthen = 0.0, shorten = 0.0;
      for (int j = 0; j < 6; ++j) {
        lengthen += std::max(J(i, j) * hi1[j], J(i, j) * lo1[j]);
        shorten -= std::min(J(i, j) * hi1[j], J(i, j) * lo1[j]);
      }
      EXPECT_LE(lengthen, up[i] + 1e-12);
      EXPECT_LE(shorten, down[i] + 1e-12);
    }
  }
}

TEST(LegRows, AmpleSlackLeavesTheBoxAlone) {
  const HexapodJacobian J = HexapodJacobian::Identity();
  PoseVector lo = PoseVector::Constant(-0.1), hi = PoseVector::Constant(0.2);
  shrink_into_leg_rows(J, LegVector::Constant(0.3), LegVector::Constant(0.3), lo, hi);
  EXPECT_EQ(lo, PoseVector::Constant(-0.1));
  EXPECT_EQ(hi, PoseVector::Constant(0.2));
  // A leg with no slack left: its lengthening side closes, the other stays.
  LegVector up = LegVector::Constant(0.3);
  up[2] = 0.0;
  shrink_into_leg_rows(J, up, LegVector::Constant(0.3), lo, hi);
  EXPECT_EQ(hi[2], 0.0);
  EXPECT_EQ(lo[2], -0.1);
}

TEST(LegConstraintsSetUp, RefusesAMarginOutsideItsRange) {
  EXPECT_THROW(LegConstraints(hexapod_preset("dim-hexapod"), 0.5), std::invalid_argument);
  EXPECT_THROW(LegConstraints(hexapod_preset("dim-hexapod"), -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace mpcue
