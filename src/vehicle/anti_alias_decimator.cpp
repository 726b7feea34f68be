#include "mpcue/vehicle/anti_alias_decimator.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace mpcue {
namespace {

constexpr int kAttitudeFirst = 12;  // channels 12..14 are angles

template <typename Sample>
auto& group(Sample& s, int channel) noexcept {
  switch (channel / 3) {
    case 0:
      return s.specific_force;
    case 1:
      return s.angular_velocity;
    case 2:
      return s.velocity;
    case 3:
      return s.angular_acceleration;
    default:
      return s.attitude;
  }
}

// The difference a - b, for angles the one nearest zero (across the +-pi wrap).
double difference(double a, double b, int channel) noexcept {
  const double d = a - b;
  if (channel < kAttitudeFirst) return d;
  return std::remainder(d, 2.0 * std::numbers::pi);
}

}  // namespace

void AntiAliasDecimator::add(const VehicleSample& raw) noexcept {
  const auto index = static_cast<double>(count_);
  for (int c = 0; c < kChannels; ++c) {
    const double x = group(raw, c)[c % 3];
    if (!std::isfinite(x)) continue;
    Channel& ch = channels_[static_cast<std::size_t>(c)];
    if (!ch.has_reference) {
      ch.reference = x;
      ch.has_reference = true;
    }
    const double d = difference(x, ch.reference, c);
    ch.sum += d;
    ch.index_weighted_sum += index * d;
    ch.finite += 1.0;
    ch.index_sum += index;
  }
  newest_ = raw;
  ++count_;
}

bool AntiAliasDecimator::take(VehicleSample& out) noexcept {
  if (count_ == 0) {
    reset();
    return false;
  }
  const auto n = static_cast<double>(count_);
  bool only_newest = count_ == 1;
  VehicleSample s = newest_;
  for (int c = 0; c < kChannels; ++c) {
    Channel& ch = channels_[static_cast<std::size_t>(c)];
    if (ch.tail_weight != 0.0) only_newest = false;
    // Falling half over this period (weight 1 - i/n), rising half over the previous one (i/n).
    const double reference = ch.has_reference ? ch.reference : ch.tail_reference;
    const double shift = difference(ch.tail_reference, reference, c);
    const double numerator =
        ch.sum - ch.index_weighted_sum / n + ch.tail_sum + shift * ch.tail_weight;
    const double weight = ch.finite - ch.index_sum / n + ch.tail_weight;
    group(s, c)[c % 3] =
        weight > 0.0 ? reference + numerator / weight : std::numeric_limits<double>::quiet_NaN();
    // This period's rising half, for the next period.
    ch.tail_reference = ch.reference;
    ch.tail_sum = ch.index_weighted_sum / n;
    ch.tail_weight = ch.index_sum / n;
    ch.has_reference = false;
    ch.reference = ch.sum = ch.index_weighted_sum = ch.finite = ch.index_sum = 0.0;
  }
  // One sample and nothing carried over: the sample itself, bit for bit (a source at the control
  // rate passes unchanged; a NaN stays a NaN for the input validation to count).
  out = only_newest ? newest_ : s;
  count_ = 0;
  return true;
}

void AntiAliasDecimator::reset() noexcept {
  channels_ = {};
  count_ = 0;
}

}  // namespace mpcue
