// Vestibular models against the published / derived values of docs/literature.md §3a, the analytic
// transfer functions written out by hand, and closed-form step responses.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "mpcue/perception/vestibular.hpp"
#include "signals/sine_fit.hpp"

namespace mpcue {
namespace {

using cd = std::complex<double>;

// Hand-written H(jw) of the two model forms (independent of the polynomial code).
cd canal_analytic(const SemicircularCanalParameters& c, double w) {
  const cd s(0.0, w);
  cd h = c.tau_l * c.tau_a * s * s / ((c.tau_l * s + 1.0) * (c.tau_a * s + 1.0));
  if (c.tau_s > 0.0) h /= (c.tau_s * s + 1.0);
  return h;
}
cd otolith_analytic(const OtolithParameters& o, double w) {
  const cd s(0.0, w);
  return o.gain * (o.tau_a * s + 1.0) / ((o.tau_l * s + 1.0) * (o.tau_s * s + 1.0));
}

std::vector<double> sorted_real_poles(const ContinuousStateSpace& ss) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(ss.A).eigenvalues();
  std::vector<double> poles;
  for (int i = 0; i < ev.size(); ++i) {
    EXPECT_NEAR(ev(i).imag(), 0.0, 1e-12);
    poles.push_back(ev(i).real());
  }
  std::sort(poles.begin(), poles.end());
  return poles;
}

TEST(VestibularParameters, NamedSetsAndLookup) {
  const VestibularParameters tc = VestibularParameters::from_name("telban-cardullo");
  EXPECT_EQ(tc.name, "telban-cardullo");
  EXPECT_DOUBLE_EQ(tc.canals[2].tau_l, 5.73);
  EXPECT_DOUBLE_EQ(tc.canals[2].tau_a, 80.0);
  EXPECT_DOUBLE_EQ(tc.otoliths[0].tau_s, 0.016);
  const VestibularParameters rn = VestibularParameters::for_set(VestibularModelSet::kReidNahon);
  EXPECT_EQ(rn.name, "reid-nahon");
  EXPECT_DOUBLE_EQ(rn.canals[0].tau_l, 6.1);
  EXPECT_DOUBLE_EQ(rn.canals[1].tau_l, 5.3);
  EXPECT_DOUBLE_EQ(rn.canals[2].tau_l, 10.2);
  EXPECT_DOUBLE_EQ(rn.otoliths[1].tau_a, 13.2);
  EXPECT_EQ(VestibularParameters::for_set(VestibularModelSet::kTelbanCardullo).name,
            "telban-cardullo");
  EXPECT_THROW(VestibularParameters::from_name("telban"), std::invalid_argument);
  EXPECT_NO_THROW(tc.validate());
  EXPECT_NO_THROW(rn.validate());
}

TEST(VestibularParameters, InvalidValuesAreRejected) {
  VestibularParameters p = VestibularParameters::telban_cardullo();
  p.otoliths[1].tau_s = 0.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_THROW(otolith(p, 1), std::invalid_argument);
  EXPECT_THROW(VestibularSystem(p, 0.01), std::invalid_argument);
  p = VestibularParameters::telban_cardullo();
  p.canals[0].tau_a = -1.0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = VestibularParameters::telban_cardullo();
  p.thresholds.angular_velocity(2) = NAN;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  const VestibularParameters ok = VestibularParameters::telban_cardullo();
  EXPECT_THROW(semicircular_canal(ok, 3), std::invalid_argument);
  EXPECT_THROW(otolith(ok, -1), std::invalid_argument);
  EXPECT_THROW(VestibularSystem(ok, 0.0), std::invalid_argument);
}

TEST(PerceptionThresholds, BensonValuesInSi) {
  const PerceptionThresholds t = PerceptionThresholds::benson();
  EXPECT_DOUBLE_EQ(t.specific_force.x(), 0.063);
  EXPECT_DOUBLE_EQ(t.specific_force.y(), 0.057);
  EXPECT_DOUBLE_EQ(t.specific_force.z(), 0.154);
  EXPECT_NEAR(t.angular_velocity.x(), 2.04 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(t.angular_velocity.y(), 2.07 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(t.angular_velocity.z(), 1.5 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(t.tilt_rate, 3.0 * std::numbers::pi / 180.0, 1e-15);
}

TEST(Vestibular, DcGains) {
  for (const auto& p :
       {VestibularParameters::telban_cardullo(), VestibularParameters::reid_nahon()}) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(otolith(p, axis).dc_gain(), 0.4, 1e-15) << p.name;
      EXPECT_EQ(semicircular_canal(p, axis).dc_gain(), 0.0) << p.name;
    }
  }
}

TEST(Vestibular, TelbanCardulloMatchesLiteratureMagnitudes) {
  // docs/literature.md §3a item 1, [D]: values printed to two or three digits.
  const VestibularParameters p = VestibularParameters::telban_cardullo();
  const TransferFunction scc = semicircular_canal(p, 2);
  EXPECT_NEAR(std::abs(scc.frequency_response(0.1)), 0.49, 0.005);
  EXPECT_NEAR(std::abs(scc.frequency_response(0.5)), 0.94, 0.005);
  EXPECT_NEAR(std::abs(scc.frequency_response(1.0)), 0.985, 0.0005);
  const TransferFunction oto = otolith(p, 0);
  EXPECT_NEAR(std::abs(oto.frequency_response(0.1)), 0.51, 0.005);
  for (const double w : {1.0, 2.0, 5.0, 10.0})
    EXPECT_NEAR(std::abs(oto.frequency_response(w)), 0.79, 0.01) << w;
}

TEST(Vestibular, TransferFunctionsMatchAnalyticFormulas) {
  for (VestibularParameters p :
       {VestibularParameters::telban_cardullo(), VestibularParameters::reid_nahon()}) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int axis = 0; axis < 3; ++axis) {
        for (const double w : {0.01, 0.1, 0.5, 1.0, 3.0, 10.0, 60.0}) {
          const cd scc = semicircular_canal(p, axis).frequency_response(w);
          const cd oto = otolith(p, axis).frequency_response(w);
          const auto k = static_cast<std::size_t>(axis);
          EXPECT_NEAR(std::abs(scc - canal_analytic(p.canals[k], w)), 0.0, 1e-12) << p.name << w;
          EXPECT_NEAR(std::abs(oto - otolith_analytic(p.otoliths[k], w)), 0.0, 1e-12)
              << p.name << w;
        }
      }
      // Second pass: Telban & Cardullo's fuller canal with the fast pole.
      for (auto& c : p.canals) c.tau_s = kTelbanCardulloCanalFastPole;
    }
  }
  // The canal passes angular velocity with unit gain and ~zero phase in the mid band.
  const cd mid =
      semicircular_canal(VestibularParameters::telban_cardullo(), 0).frequency_response(3.0);
  EXPECT_NEAR(std::abs(mid), 1.0, 0.01);
  EXPECT_NEAR(std::arg(mid), 0.0, 0.07);
}

TEST(Vestibular, StateSpaceMatchesLiteratureRealisationAndPoles) {
  const VestibularParameters p = VestibularParameters::telban_cardullo();
  // docs/literature.md §3a item 1 [D] (MATLAB tf2ss form).
  const ContinuousStateSpace scc = semicircular_canal_state_space(p, 0);
  ASSERT_EQ(scc.states(), 2);
  EXPECT_NEAR(scc.A(0, 0), -0.187020, 1e-6);
  EXPECT_NEAR(scc.A(0, 1), -0.0021815, 1e-7);
  EXPECT_NEAR(scc.C(0, 0), -0.187020, 1e-6);
  EXPECT_NEAR(scc.C(0, 1), -0.0021815, 1e-7);
  EXPECT_DOUBLE_EQ(scc.D(0, 0), 1.0);
  const std::vector<double> scc_poles = sorted_real_poles(scc);
  EXPECT_NEAR(scc_poles[0], -0.1745, 5e-5);
  EXPECT_NEAR(scc_poles[1], -0.0125, 1e-12);

  const ContinuousStateSpace oto = otolith_state_space(p, 2);
  ASSERT_EQ(oto.states(), 2);
  EXPECT_NEAR(oto.A(0, 0), -62.7, 1e-12);
  EXPECT_NEAR(oto.A(0, 1), -12.5, 1e-12);
  EXPECT_NEAR(oto.C(0, 0), 50.0, 1e-12);
  EXPECT_NEAR(oto.C(0, 1), 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(oto.D(0, 0), 0.0);
  const std::vector<double> oto_poles = sorted_real_poles(oto);
  EXPECT_NEAR(oto_poles[0], -62.5, 1e-10);
  EXPECT_NEAR(oto_poles[1], -0.2, 1e-12);

  // Reid & Nahon: third-order canals with poles -1/tau_l, -1/tau_a, -1/tau_s per axis.
  const VestibularParameters rn = VestibularParameters::reid_nahon();
  const double tau_l[] = {6.1, 5.3, 10.2};
  for (int axis = 0; axis < 3; ++axis) {
    const std::vector<double> poles = sorted_real_poles(semicircular_canal_state_space(rn, axis));
    ASSERT_EQ(poles.size(), 3u);
    EXPECT_NEAR(poles[0], -10.0, 1e-10);
    EXPECT_NEAR(poles[1], -1.0 / tau_l[axis], 1e-12);
    EXPECT_NEAR(poles[2], -1.0 / 30.0, 1e-12);
  }
  const std::vector<double> rn_oto = sorted_real_poles(otolith_state_space(rn, 0));
  EXPECT_NEAR(rn_oto[0], -1.0 / 0.66, 1e-12);
  EXPECT_NEAR(rn_oto[1], -1.0 / 5.33, 1e-12);
}

// Closed-form continuous step responses (partial fractions), compared with the discrete system at
// every sample instant: ZOH is exact for steps.
double otolith_step(const OtolithParameters& o, double t) {
  // K [1 + (ta - tl)/(tl - ts) e^{-t/tl} - (ta - ts)/(tl - ts) e^{-t/ts}].
  const double d = o.tau_l - o.tau_s;
  return o.gain * (1.0 + (o.tau_a - o.tau_l) / d * std::exp(-t / o.tau_l) -
                   (o.tau_a - o.tau_s) / d * std::exp(-t / o.tau_s));
}
double canal_step(const SemicircularCanalParameters& c, double t) {
  const double a = 1.0 / c.tau_l, b = 1.0 / c.tau_a;
  if (c.tau_s == 0.0) return (a * std::exp(-a * t) - b * std::exp(-b * t)) / (a - b);
  // (1/ts) s / ((s+a)(s+b)(s+c)) / s summed over the residues at -a, -b, -c.
  const double r[] = {a, b, 1.0 / c.tau_s};
  double y = 0.0;
  for (int i = 0; i < 3; ++i) {
    double den = 1.0;
    for (int j = 0; j < 3; ++j)
      if (j != i) den *= r[j] - r[i];
    y += -r[i] * std::exp(-r[i] * t) / den;
  }
  return y / c.tau_s;
}

TEST(Vestibular, DiscreteStepResponsesMatchClosedForms) {
  const double T = 0.01;
  VestibularParameters tc_full = VestibularParameters::telban_cardullo();
  for (auto& c : tc_full.canals) c.tau_s = kTelbanCardulloCanalFastPole;
  for (const VestibularParameters& p :
       {VestibularParameters::telban_cardullo(), VestibularParameters::reid_nahon(), tc_full}) {
    VestibularSystem v(p, T);
    double worst_f = 0.0, worst_w = 0.0;
    for (int k = 0; k <= 6000; ++k) {
      const double t = k * T;
      // Unit steps on all axes at once, each axis with its own parameters.
      const PerceivedMotion m = v.step(Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones());
      for (int i = 0; i < 3; ++i) {
        const auto a = static_cast<std::size_t>(i);
        worst_f = std::max(worst_f, std::abs(m.specific_force(i) - otolith_step(p.otoliths[a], t)));
        worst_w = std::max(worst_w, std::abs(m.angular_velocity(i) - canal_step(p.canals[a], t)));
      }
    }
    EXPECT_LT(worst_f, 1e-10) << p.name;
    EXPECT_LT(worst_w, 1e-10) << p.name;
  }
}

TEST(Vestibular, OtolithStepShowsTheDocumentedShape) {
  // Physical reading of the closed form: a sustained 1 m/s^2 is first felt at K ta/tl = 0.8
  // (after the fast 16 ms lag) and adapts to K = 0.4.
  VestibularSystem v(VestibularParameters::telban_cardullo(), 0.01);
  double early = 0.0, last = 0.0;
  for (int k = 0; k <= 6000; ++k) {
    last = v.step({1.0, 0.0, 0.0}, Eigen::Vector3d::Zero()).specific_force.x();
    if (k == 10) early = last;  // t = 0.1 s
  }
  EXPECT_NEAR(early, 0.8, 0.02);
  EXPECT_NEAR(last, 0.4, 1e-4);
}

TEST(Vestibular, DiscreteSineResponseMatchesAnalytic) {
  const double T = 0.001;
  const VestibularParameters p = VestibularParameters::telban_cardullo();
  for (const double w : {0.3, 1.0, 5.0}) {
    VestibularSystem v(p, T);
    const testing::SineFit f = testing::fit_sine_response(
        [&](double u) {
          return v.step({0.0, u, 0.0}, Eigen::Vector3d::Zero()).specific_force.y();
        },
        w, T, 40.0, 10.0);
    const cd ef = testing::zoh_expected(otolith_analytic(p.otoliths[1], w), 0.0, w, T);
    EXPECT_NEAR(f.gain / std::abs(ef), 1.0, 2e-3) << w;
    EXPECT_NEAR(testing::angle_difference(f.phase, std::arg(ef)), 0.0, 2e-3) << w;
  }
  for (const double w : {0.3, 1.0, 5.0}) {
    VestibularSystem v(p, T);
    // The canal's slow pole (tau_a = 80 s) needs a long settle.
    const testing::SineFit f = testing::fit_sine_response(
        [&](double u) {
          return v.step(Eigen::Vector3d::Zero(), {0.0, 0.0, u}).angular_velocity.z();
        },
        w, T, 600.0, 10.0);
    const cd ew = testing::zoh_expected(canal_analytic(p.canals[2], w), 1.0, w, T);
    EXPECT_NEAR(f.gain / std::abs(ew), 1.0, 2e-3) << w;
    EXPECT_NEAR(testing::angle_difference(f.phase, std::arg(ew)), 0.0, 2e-3) << w;
  }
}

TEST(VestibularSystem, AxesAreIndependentAndResetWorks) {
  VestibularSystem v(VestibularParameters::reid_nahon(), 0.01);
  PerceivedMotion m;
  for (int k = 0; k < 100; ++k) m = v.step({0.0, 2.0, 0.0}, {0.0, 0.0, 0.0});
  EXPECT_EQ(m.specific_force.x(), 0.0);
  EXPECT_GT(m.specific_force.y(), 0.0);
  EXPECT_EQ(m.specific_force.z(), 0.0);
  EXPECT_EQ(m.angular_velocity.norm(), 0.0);
  for (int k = 0; k < 100; ++k) m = v.step(Eigen::Vector3d::Zero(), {-0.5, 0.0, 0.0});
  EXPECT_LT(m.angular_velocity.x(), 0.0);
  EXPECT_EQ(m.angular_velocity.y(), 0.0);
  v.reset();
  m = v.step(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(m.specific_force.norm(), 0.0);
  EXPECT_EQ(m.angular_velocity.norm(), 0.0);
  // A default-constructed system reports no motion instead of touching empty storage.
  VestibularSystem empty;
  EXPECT_EQ(empty.step(Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()).specific_force.norm(),
            0.0);
}

TEST(VestibularSystem, SteadyStateResetStartsInASustainedManoeuvre) {
  // A car already in a steady left turn: f_y = 4 m/s^2, r = 0.3 rad/s. The otolith reports
  // K f_y = 1.6 from the first tick; the canal has adapted to the constant rate (0).
  VestibularSystem v(VestibularParameters::telban_cardullo(), 0.01);
  const Eigen::Vector3d f(0.0, 4.0, 0.0), w(0.0, 0.0, 0.3);
  v.reset_to_steady_state(f, w);
  for (int k = 0; k < 200; ++k) {
    const PerceivedMotion m = v.step(f, w);
    ASSERT_NEAR(m.specific_force.y(), 1.6, 1e-9);
    ASSERT_NEAR(m.angular_velocity.z(), 0.0, 1e-9);
  }
}

}  // namespace
}  // namespace mpcue
