// TransferFunction, state-space realisation, exact ZOH discretisation and DiscreteLti, against
// hand-computed values and closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "mpcue/signals/filters.hpp"
#include "mpcue/signals/lti.hpp"

namespace mpcue {
namespace {

using cd = std::complex<double>;

TEST(TransferFunction, FrequencyResponseMatchesHandComputedValues) {
  // H(s) = (2s + 3) / (s^2 + 4s + 5): at w = 1, (3 + 2j) / (4 + 4j) = (20 - 4j) / 32.
  const TransferFunction h{{2.0, 3.0}, {1.0, 4.0, 5.0}};
  const cd h1 = h.frequency_response(1.0);
  EXPECT_NEAR(h1.real(), 20.0 / 32.0, 1e-15);
  EXPECT_NEAR(h1.imag(), -4.0 / 32.0, 1e-15);
  // At w = 2: (3 + 4j) / (1 + 8j) = (3 + 4j)(1 - 8j) / 65 = (35 - 20j) / 65.
  const cd h2 = h.frequency_response(2.0);
  EXPECT_NEAR(h2.real(), 35.0 / 65.0, 1e-15);
  EXPECT_NEAR(h2.imag(), -20.0 / 65.0, 1e-15);
  EXPECT_NEAR(std::abs(h.frequency_response(0.0) - cd(0.6, 0.0)), 0.0, 1e-15);
}

TEST(TransferFunction, FirstOrderCornerIsMinus3dBAndMinus45Degrees) {
  const double w = 3.0;
  const cd lp = low_pass(1, w).frequency_response(w);
  EXPECT_NEAR(std::abs(lp), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(std::arg(lp), -std::numbers::pi / 4.0, 1e-14);
  const cd hp = high_pass(1, w).frequency_response(w);
  EXPECT_NEAR(std::abs(hp), 1.0 / std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(std::arg(hp), std::numbers::pi / 4.0, 1e-14);
  // Double integrator: 1/(jw)^2 = -1/w^2.
  const cd ii = integrator(2).frequency_response(2.0);
  EXPECT_NEAR(ii.real(), -0.25, 1e-15);
  EXPECT_NEAR(ii.imag(), 0.0, 1e-15);
}

TEST(TransferFunction, SecondOrderLowPassAtCornerIsOneOverTwoZetaAndMinus90Degrees) {
  for (const double zeta : {0.3, 0.7, 1.0}) {
    const cd h = low_pass(2, 2.0, zeta).frequency_response(2.0);
    EXPECT_NEAR(std::abs(h), 1.0 / (2.0 * zeta), 1e-14) << zeta;
    EXPECT_NEAR(std::arg(h), -std::numbers::pi / 2.0, 1e-14) << zeta;
  }
}

TEST(TransferFunction, DcGainAndSeriesConnection) {
  EXPECT_DOUBLE_EQ(low_pass(2, 5.0).dc_gain(), 1.0);
  EXPECT_DOUBLE_EQ(high_pass(3, 2.0, 1.0, 0.5).dc_gain(), 0.0);
  EXPECT_TRUE(std::isinf(integrator(1).dc_gain()));
  // (s+1)/(s+2) * 3/(s+4) = (3s+3)/(s^2+6s+8).
  const TransferFunction p =
      TransferFunction{{1.0, 1.0}, {1.0, 2.0}} * TransferFunction{{3.0}, {1.0, 4.0}};
  ASSERT_EQ(p.num.size(), 2u);
  ASSERT_EQ(p.den.size(), 3u);
  EXPECT_DOUBLE_EQ(p.num[0], 3.0);
  EXPECT_DOUBLE_EQ(p.num[1], 3.0);
  EXPECT_DOUBLE_EQ(p.den[0], 1.0);
  EXPECT_DOUBLE_EQ(p.den[1], 6.0);
  EXPECT_DOUBLE_EQ(p.den[2], 8.0);
  EXPECT_EQ(p.order(), 2);
}

TEST(StateSpace, RealisationReproducesTheTransferFunction) {
  // C (jwI - A)^-1 B + D must equal num/den at every frequency, also for a non-monic den and a
  // biproper numerator.
  const TransferFunction h{{2.0, 1.0, 3.0}, {4.0, 2.0, 8.0, 1.0}};
  const TransferFunction g{{3.0, 0.0, 1.0}, {2.0, 1.0, 5.0}};
  for (const TransferFunction& tf : {h, g}) {
    const ContinuousStateSpace ss = ContinuousStateSpace::from_transfer_function(tf);
    for (const double w : {0.0, 0.1, 1.0, 7.0}) {
      const Eigen::MatrixXcd jwI =
          cd(0.0, w) * Eigen::MatrixXcd::Identity(ss.states(), ss.states());
      const Eigen::MatrixXcd resp =
          ss.C.cast<cd>() * (jwI - ss.A.cast<cd>()).inverse() * ss.B.cast<cd>() + ss.D.cast<cd>();
      EXPECT_NEAR(std::abs(resp(0, 0) - tf.frequency_response(w)), 0.0, 1e-12) << w;
    }
  }
}

TEST(StateSpace, ImproperTransferFunctionIsRejected) {
  EXPECT_THROW(ContinuousStateSpace::from_transfer_function({{1.0, 0.0, 0.0}, {1.0, 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(ContinuousStateSpace::from_transfer_function({{1.0}, {0.0}}), std::invalid_argument);
}

TEST(Zoh, FirstOrderMatchesClosedForm) {
  // x' = -a x + u: Ad = e^{-a T}, Bd = (1 - e^{-a T}) / a.
  const double a = 3.0, T = 0.05;
  const DiscreteStateSpace d =
      discretize_zoh(ContinuousStateSpace::from_transfer_function({{1.0}, {1.0, a}}), T);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(-a * T), 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), (1.0 - std::exp(-a * T)) / a, 1e-15);
  EXPECT_EQ(d.sample_time, T);
}

TEST(Zoh, DoubleIntegratorMatchesClosedForm) {
  // 1/s^2 in controllable canonical form: x1' = u, x2' = x1. Ad = [1 0; T 1], Bd = [T; T^2/2].
  const double T = 0.1;
  const DiscreteStateSpace d =
      discretize_zoh(ContinuousStateSpace::from_transfer_function(integrator(2)), T);
  EXPECT_NEAR(d.Ad(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(d.Ad(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(d.Ad(1, 0), T, 1e-15);
  EXPECT_NEAR(d.Ad(1, 1), 1.0, 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), T, 1e-15);
  EXPECT_NEAR(d.Bd(1, 0), T * T / 2.0, 1e-15);
}

TEST(Zoh, BadSampleTimeIsRejected) {
  const ContinuousStateSpace ss = ContinuousStateSpace::from_transfer_function(low_pass(1, 1.0));
  EXPECT_THROW(discretize_zoh(ss, 0.0), std::invalid_argument);
  EXPECT_THROW(discretize_zoh(ss, -0.01), std::invalid_argument);
  EXPECT_THROW(discretize_zoh(ss, NAN), std::invalid_argument);
  EXPECT_THROW(DiscreteLti(ss, 0.0), std::invalid_argument);
}

TEST(DiscreteLti, CapacityIsEnforced) {
  // 11 states > kMaxStates.
  EXPECT_THROW(DiscreteLti(ContinuousStateSpace::from_transfer_function(integrator(11)), 0.01),
               std::invalid_argument);
  EXPECT_NO_THROW(DiscreteLti(ContinuousStateSpace::from_transfer_function(integrator(10)), 0.01));
  ContinuousStateSpace wide;
  wide.A = Eigen::MatrixXd::Zero(1, 1);
  wide.B = Eigen::MatrixXd::Zero(1, DiscreteLti::kMaxInputs + 1);
  wide.C = Eigen::MatrixXd::Zero(1, 1);
  wide.D = Eigen::MatrixXd::Zero(1, DiscreteLti::kMaxInputs + 1);
  EXPECT_THROW(DiscreteLti(wide, 0.01), std::invalid_argument);
  ContinuousStateSpace tall;
  tall.A = Eigen::MatrixXd::Zero(1, 1);
  tall.B = Eigen::MatrixXd::Zero(1, 1);
  tall.C = Eigen::MatrixXd::Zero(DiscreteLti::kMaxOutputs + 1, 1);
  tall.D = Eigen::MatrixXd::Zero(DiscreteLti::kMaxOutputs + 1, 1);
  EXPECT_THROW(DiscreteLti(tall, 0.01), std::invalid_argument);
}

TEST(DiscreteLti, MultiInputMultiOutputStep) {
  // Two decoupled integrators x1' = u1, x2' = 2 u2; y = [x1; x2; x1 + x2] + [u1; 0; 0].
  ContinuousStateSpace ss;
  ss.A = Eigen::MatrixXd::Zero(2, 2);
  ss.B = Eigen::MatrixXd::Zero(2, 2);
  ss.B(0, 0) = 1.0;
  ss.B(1, 1) = 2.0;
  ss.C = Eigen::MatrixXd::Zero(3, 2);
  ss.C(0, 0) = 1.0;
  ss.C(1, 1) = 1.0;
  ss.C(2, 0) = 1.0;
  ss.C(2, 1) = 1.0;
  ss.D = Eigen::MatrixXd::Zero(3, 2);
  ss.D(0, 0) = 1.0;
  const double T = 0.1;
  DiscreteLti lti(ss, T);
  DiscreteLti::Input u(2);
  u << 1.0, 3.0;
  for (int k = 0; k < 10; ++k) {
    const double t = k * T;
    const DiscreteLti::Output& y = lti.step(u);
    ASSERT_EQ(y.size(), 3);
    EXPECT_NEAR(y(0), t + 1.0, 1e-12);
    EXPECT_NEAR(y(1), 6.0 * t, 1e-12);
    EXPECT_NEAR(y(2), 7.0 * t, 1e-12);
  }
  lti.reset();
  EXPECT_NEAR(lti.state().norm(), 0.0, 0.0);
}

TEST(DiscreteLti, SteadyStateResetHoldsTheOutputForAConstantInput) {
  // A 2nd-order low-pass reset to u = 3 outputs 3 from the first sample on.
  DiscreteLti lp(ContinuousStateSpace::from_transfer_function(low_pass(2, 2.0, 0.7)), 0.01);
  lp.reset_to_steady_state(3.0);
  for (int k = 0; k < 500; ++k) ASSERT_NEAR(lp.step(3.0), 3.0, 1e-12) << k;
  // A high-pass reset to u = 3 outputs 0 (its steady state).
  DiscreteLti hp(ContinuousStateSpace::from_transfer_function(high_pass(3, 2.0, 1.0, 0.5)), 0.01);
  hp.reset_to_steady_state(3.0);
  for (int k = 0; k < 500; ++k) ASSERT_NEAR(hp.step(3.0), 0.0, 1e-12) << k;
  // An integrator has no equilibrium: documented fallback is the zero state.
  DiscreteLti in(ContinuousStateSpace::from_transfer_function(integrator(1)), 0.01);
  in.step(1.0);
  in.reset_to_steady_state(2.0);
  EXPECT_EQ(in.state().norm(), 0.0);
}

}  // namespace
}  // namespace mpcue
