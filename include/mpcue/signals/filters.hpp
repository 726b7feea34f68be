#pragma once
// Filter building blocks for pre-processing and classical washout: Butterworth-style high- and
// low-pass prototypes of order 1..3, integrators, rate and magnitude limiters.

#include "mpcue/signals/lti.hpp"
#include "mpcue/signals/units.hpp"  // hz_to_rad_s

namespace mpcue {

/// High-pass of order 1..3 with corner `omega` rad/s:
///   1: s/(s+w)
///   2: s^2/(s^2 + 2 zeta w s + w^2)
///   3: s^2/(s^2 + 2 zeta w s + w^2) * s/(s + w_b)   (w_b = `omega_b`, the classical washout form)
TransferFunction high_pass(int order, double omega, double zeta = 1.0, double omega_b = 0.0);
/// Low-pass of order 1..3, unity DC gain:
///   1: w/(s+w); 2: w^2/(s^2 + 2 zeta w s + w^2); 3: the 2nd order times w_b/(s+w_b).
TransferFunction low_pass(int order, double omega, double zeta = 1.0, double omega_b = 0.0);
/// 1/s^n.
TransferFunction integrator(int n);

/// SISO filter: a DiscreteLti with a one-line API. No allocation in step().
class LinearFilter {
 public:
  LinearFilter() = default;
  LinearFilter(const TransferFunction& tf, double sample_time);
  double step(double u) { return lti_.step(u); }
  void reset() { lti_.reset(); }
  [[nodiscard]] const DiscreteLti& system() const { return lti_; }

 private:
  DiscreteLti lti_;
};

/// Limits the rate of change of a signal to +-max_rate (units per second).
class RateLimiter {
 public:
  RateLimiter() = default;
  RateLimiter(double max_rate, double sample_time, double initial = 0.0);
  double step(double u);
  void reset(double value = 0.0) { y_ = value; }
  [[nodiscard]] double value() const { return y_; }

 private:
  double max_step_ = 0.0;
  double y_ = 0.0;
};

/// Clamps to [lo, hi]; non-finite input maps to `fallback` (inside the range).
class MagnitudeLimiter {
 public:
  MagnitudeLimiter() = default;
  MagnitudeLimiter(double lo, double hi, double fallback = 0.0);
  [[nodiscard]] double operator()(double u) const;

 private:
  double lo_ = -1.0e300;
  double hi_ = 1.0e300;
  double fallback_ = 0.0;
};

}  // namespace mpcue
