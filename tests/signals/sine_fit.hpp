#pragma once
// Test helper: measures the gain and phase of a discrete system by driving it with a sampled
// sinusoid and fitting y ~ a sin(wt) + b cos(wt) by least squares after the transient. Shared by
// the signals and perception tests (header-only, test code only).

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

namespace mpcue::testing {

/// Measured response: y = gain * sin(w t + phase).
struct SineFit {
  double gain = 0.0;
  double phase = 0.0;  ///< rad, in (-pi, pi]
  [[nodiscard]] std::complex<double> as_complex() const { return std::polar(gain, phase); }
};

/// Drives `step` (one call per sample, returns the output) with u = sin(w k Ts) for
/// `settle_s` seconds, then fits over an integer number of periods spanning at least `fit_s`.
inline SineFit fit_sine_response(const std::function<double(double)>& step, double omega,
                                 double sample_time, double settle_s, double fit_s) {
  const double period = 2.0 * std::numbers::pi / omega;
  const long settle = std::lround(settle_s / sample_time);
  const double periods = std::ceil(fit_s / period);
  const long fit = std::lround(periods * period / sample_time);
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (long k = 0; k < settle + fit; ++k) {
    const double t = static_cast<double>(k) * sample_time;
    const double s = std::sin(omega * t);
    const double c = std::cos(omega * t);
    const double y = step(s);
    if (k < settle) continue;
    ss += s * s;
    sc += s * c;
    cc += c * c;
    ys += y * s;
    yc += y * c;
  }
  // Normal equations of min ||y - a s - b c||^2.
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det;
  const double b = (yc * ss - ys * sc) / det;
  // a sin + b cos = g sin(wt + phi) with g cos(phi) = a, g sin(phi) = b.
  return {std::hypot(a, b), std::atan2(b, a)};
}

/// What a ZOH-discretised system y[k] = C x[k] + D u[k], fed with samples of sin(wt), shows at
/// the sample instants, to first order in w Ts: the states integrate the held (staircase) input,
/// which lags the sine by half a sample and is scaled by sinc(w Ts / 2); the direct feedthrough D
/// sees the current sample undelayed. So H_d ~ D + (H(jw) - D) sinc(w Ts/2) e^{-j w Ts/2}, with
/// D = H(j inf) (the ratio of the leading coefficients when num and den have the same degree).
inline std::complex<double> zoh_expected(std::complex<double> h, double feedthrough, double omega,
                                         double sample_time) {
  const double x = omega * sample_time / 2.0;
  const double sinc = x == 0.0 ? 1.0 : std::sin(x) / x;
  return feedthrough + (h - feedthrough) * sinc * std::polar(1.0, -x);
}

/// Wrapped difference of two angles, in (-pi, pi].
inline double angle_difference(double a, double b) {
  return std::remainder(a - b, 2.0 * std::numbers::pi);
}

}  // namespace mpcue::testing
