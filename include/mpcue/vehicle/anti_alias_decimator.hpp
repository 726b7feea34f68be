#pragma once
// Vehicle samples that arrive faster than the control rate (a 1 kHz log, a 1 kHz telemetry
// stream) -> one sample per control period, without aliasing (issue 9, item 5). Picking one raw
// sample per period folds every vibration above the control Nyquist frequency into the band the
// cueing works in: a 110 Hz, 3 m/s^2 vibration sampled at 1 kHz and picked every 10 ms is a
// 10 Hz, 3 m/s^2 buzz. The same filter serves the offline resampler (make_drive) and the live
// server (MotionServer), so that a log and its live replay are cued alike.
//
// The filter: a triangular FIR over the raw samples of the last two control periods, the
// cascade of two box averages one control period long (2n - 1 taps for n raw samples per
// period). Its response is sinc^2(f T) (T the control period), with zeros at every multiple of
// the control rate, which is exactly where the components that would alias near 0 Hz sit:
//   - 110 Hz -> 0.0083 (3 m/s^2 -> an aliased 10 Hz ripple of 0.018 m/s^2 rms);
//   - sidelobes at most 0.047 (-26.5 dB) above the control Nyquist frequency;
//   - in band: -0.03 % at 1 Hz, -0.82 % at 5 Hz (cueing unchanged to within 1 %);
//   - linear phase: a pure delay of (n - 1) raw samples, T - dt (9 ms for 1 kHz into 100 Hz,
//     0 for one sample per period).
// With one sample per period the filter is the identity (the sample is returned as it is), so
// a source at the control rate is cued exactly as before.
//
// Where each raw sample sits in its period is taken from its order of arrival (sample i of n at
// i/n of the period), not from its time stamp: a live sender's clock is not the server's. A
// non-finite value is left out of its channel's average (the others keep the sample); a channel
// with no finite value in the window comes out NaN, for the chain's input validation to replace.
// Angles (attitude) are averaged across the +-pi wrap. Time stamp and flags (paused, has_*)
// are the newest sample's.
//
// Real-time: fixed-size state, no allocation, no exceptions.

#include <array>
#include <cstddef>

#include "mpcue/types.hpp"

namespace mpcue {

class AntiAliasDecimator {
 public:
  /// One raw sample of the current control period, in order of arrival.
  void add(const VehicleSample& raw) noexcept;

  /// Raw samples added since the last take().
  [[nodiscard]] std::size_t pending() const noexcept { return count_; }

  /// Closes the control period. With at least one sample added: `out` = the control-rate sample
  /// and true. With none: false, `out` untouched, and the next period starts afresh (the filter
  /// does not reach back across an empty period).
  bool take(VehicleSample& out) noexcept;

  /// Forgets everything (both periods).
  void reset() noexcept;

 private:
  static constexpr int kChannels = 15;  // f, omega, v, alpha, attitude (x, y, z each)

  struct Channel {
    // This period: values relative to `reference` (the first finite value), their sum, their
    // sum weighted by arrival index, and the count and index sum of the finite values.
    double reference = 0.0;
    bool has_reference = false;
    double sum = 0.0;
    double index_weighted_sum = 0.0;
    double finite = 0.0;
    double index_sum = 0.0;
    // The previous period's rising half of the triangle: weighted sum (relative to
    // tail_reference) and its weight.
    double tail_reference = 0.0;
    double tail_sum = 0.0;
    double tail_weight = 0.0;
  };

  std::array<Channel, kChannels> channels_{};
  VehicleSample newest_;
  std::size_t count_ = 0;
};

}  // namespace mpcue
