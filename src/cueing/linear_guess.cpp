#include "mpcue/cueing/linear_guess.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mpcue {
namespace {

#include "linear_guess_coefficients.inc"

double finite_or_zero(double x) noexcept { return std::isfinite(x) ? x : 0.0; }

}  // namespace

LinearGuess::LinearGuess(double sample_time, double decay_time)
    : sample_time_(sample_time),
      decay_time_(decay_time),
      washout_(kWashoutTime / (kWashoutTime + sample_time)) {
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw std::invalid_argument("linear guess: the sample time must be > 0");
  if (!(decay_time > 0.0) || !std::isfinite(decay_time))
    throw std::invalid_argument("linear guess: the decay time must be > 0");
  for (std::size_t j = 0; j < kLags.size(); ++j)
    lag_samples_[j] = static_cast<int>(std::lround(kLags[j] / sample_time));
  history_.assign(static_cast<std::size_t>(lag_samples_.back()) + 1, Vector6::Zero());
}

const LinearGuess::Vector6& LinearGuess::ago(int samples) const noexcept {
  // Before the drive's first sample: its first (the history holds it from the start).
  const auto back = std::min(static_cast<std::size_t>(samples), observed_ - 1);
  return history_[(newest_ + history_.size() - back) % history_.size()];
}

void LinearGuess::observe(const CueingReference& reference, const VehicleSample& vehicle,
                          const PlausibleSideSlip& cued) noexcept {
  const Vector6 r = finite_channels(reference);
  const bool first = observed_ == 0;
  newest_ = first ? 0 : (newest_ + 1) % history_.size();
  history_[newest_] = r;
  if (observed_ < history_.size()) ++observed_;
  speed_ = finite_or_zero(vehicle.velocity.x());
  const double yaw_rate = finite_or_zero(vehicle.angular_velocity.z());
  const double v = speed_;
  const std::array<double, kContext> raw{v * yaw_rate,
                                         yaw_rate,
                                         finite_or_zero(cued.direct_lateral_acceleration),
                                         finite_or_zero(cued.side_slip_rate),
                                         v,
                                         v * v,
                                         std::abs(v * yaw_rate),
                                         std::abs(yaw_rate)};
  // y_k = a (y_{k-1} + x_k - x_{k-1}), from y = 0 at the first sample.
  for (std::size_t j = 0; j < raw.size(); ++j) {
    context_[j] = first ? 0.0 : washout_ * (context_[j] + raw[j] - last_raw_[j]);
    last_raw_[j] = raw[j];
  }
  plausible_ = std::clamp(finite_or_zero(cued.weight), 0.0, 1.0);
  paused_ = reference.paused;
  t_ = reference.t;
}

void LinearGuess::predict(std::span<CueingReference> future) const noexcept {
  if (observed_ == 0) {
    for (std::size_t k = 0; k < future.size(); ++k) future[k] = CueingReference{};
    return;
  }
  // The guess at each node, per channel (what the corpus fit says the reference will be); the
  // coefficients run along the nodes, so the inner loop is a contiguous multiply-add.
  std::array<std::array<double, kNodes>, 6> node{};
  const Vector6& now = ago(0);
  for (std::size_t c = 0; c < 6; ++c) {
    std::array<double, kFeatures> x{};
    for (std::size_t j = 0; j < kLags.size(); ++j) x[j] = ago(lag_samples_[j])(static_cast<int>(c));
    x[4] = speed_ * now(static_cast<int>(c));
    std::copy(context_.begin(), context_.end(), x.begin() + 5);
    std::array<double, kNodes>& out = node[c];
    for (std::size_t f = 0; f < x.size(); ++f) {
      const double* a = kLinearGuessCoefficients[c][f];
      for (std::size_t k = 0; k < out.size(); ++k) out[k] += a[k] * x[f];
    }
    // A fit extrapolates: never beyond the largest |reference| the guess has just seen.
    double bound = 0.0;
    for (std::size_t j = 0; j < kLags.size(); ++j) bound = std::max(bound, std::abs(x[j]));
    for (double& v : out) v = std::clamp(v, -bound, bound);
  }
  // Implausible side slip (PlausibleSideSlip::weight < 1): back towards the decay guess,
  // exp(-tau / decay_time) built up a factor per tick.
  const double decay_step = std::exp(-sample_time_ / decay_time_);
  double decayed = 1.0;
  for (std::size_t k = 0; k < future.size(); ++k) {
    const double tau = static_cast<double>(k + 1) * sample_time_;
    const double s = tau / kNodeStep;  // node k sits at s = k + 1
    Vector6 r;
    for (std::size_t c = 0; c < 6; ++c) {
      const std::array<double, kNodes>& n = node[c];
      const double now_c = now(static_cast<int>(c));
      if (s >= kNodes) {
        r(static_cast<int>(c)) = n.back();
      } else if (s < 1.0) {
        r(static_cast<int>(c)) = (1.0 - s) * now_c + s * n[0];
      } else {
        const auto i = static_cast<std::size_t>(s) - 1;
        const double f = s - static_cast<double>(i + 1);
        r(static_cast<int>(c)) = (1.0 - f) * n[i] + f * n[std::min(i + 1, n.size() - 1)];
      }
    }
    decayed *= decay_step;
    if (plausible_ < 1.0) r = plausible_ * r + (1.0 - plausible_) * decayed * now;
    CueingReference& out = future[k];
    out.t = t_ + tau;
    out.paused = paused_;
    out.specific_force = r.head<3>();
    out.angular_velocity = r.tail<3>();
  }
}

void LinearGuess::reset() noexcept {
  std::fill(history_.begin(), history_.end(), Vector6::Zero());
  newest_ = 0;
  observed_ = 0;
  speed_ = 0.0;
  last_raw_ = {};
  context_ = {};
  plausible_ = 1.0;
  paused_ = false;
  t_ = 0.0;
}

}  // namespace mpcue
