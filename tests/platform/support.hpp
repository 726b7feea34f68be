#pragma once
// Independent truths and desired-command streams for the platform tests.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "mpcue/platform/limits.hpp"
#include "mpcue/types.hpp"

namespace mpcue::test {

/// Brute force: simulate greedy braking (a = -sign(v) min(A, |v|/T), the discrete model
/// p+ = p + v T + a T^2/2, v+ = v + a T) until rest and report whether every sample stays in
/// [min - tol, max + tol]. Independent of the closed forms in braking_envelope.cpp.
inline bool brakes_inside(const AxisLimits& l, double T, double p, double v, double tol) {
  if (!std::isfinite(p) || !std::isfinite(v) || std::abs(v) > l.max_velocity) return false;
  for (int guard = 0; guard < 10'000'000; ++guard) {
    if (p < l.min_position - tol || p > l.max_position + tol) return false;
    if (v == 0.0) return true;
    const double mag = std::min(l.max_acceleration, std::abs(v) / T);
    const double a = v > 0.0 ? -mag : mag;
    p += v * T + 0.5 * a * T * T;
    v = (std::abs(v) <= l.max_acceleration * T) ? 0.0 : v + a * T;
  }
  return false;
}

/// Brute force braking distance from speed s >= 0 (sum of the greedy steps).
inline double brute_braking_distance(double A, double T, double s) {
  double d = 0.0;
  while (s > 0.0) {
    const double a = std::min(A, s / T);
    d += s * T - 0.5 * a * T * T;
    s = (s <= A * T) ? 0.0 : s - A * T;
  }
  return d;
}

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A smooth motion p = sum P_i (1 - cos(w_i t)) per axis, starting at rest at neutral, scaled so
/// that its acceleration stays below `accel_fraction` A and its worst case p + v^2 / (2A)
/// + A T^2 / 8 stays inside the box: viable at every sample by the continuous envelope.
struct SmoothMotion {
  struct Term {
    double amplitude, omega;
  };
  std::array<std::vector<Term>, kAxes> terms;

  static SmoothMotion random(const PlatformLimits& limits, double T, std::uint64_t seed,
                             double accel_fraction = 0.8, double room_factor = 1.0) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> omega(0.3, 6.0), weight(0.2, 1.0), sign(-1.0, 1.0);
    SmoothMotion m;
    for (int i = 0; i < kAxes; ++i) {
      const AxisLimits& l = limits.axes[i];
      std::vector<Term> t(3);
      for (auto& term : t) term = {sign(rng) < 0 ? -weight(rng) : weight(rng), omega(rng)};
      // Bounds of the sum: |p| <= 2 sum|P|, |v| <= sum|P| w, |a| <= sum|P| w^2.
      double sp = 0, sv = 0, sa = 0;
      for (const auto& term : t) {
        sp += 2 * std::abs(term.amplitude);
        sv += std::abs(term.amplitude) * term.omega;
        sa += std::abs(term.amplitude) * term.omega * term.omega;
      }
      const double room = room_factor * std::min(-l.min_position, l.max_position);
      double k = std::min({accel_fraction * l.max_acceleration / sa, 0.9 * l.max_velocity / sv});
      // Need k sp + (k sv)^2 / (2A) + A T^2 / 8 <= 0.95 room: shrink k until it holds.
      while (k * sp + k * k * sv * sv / (2 * l.max_acceleration) + l.max_acceleration * T * T / 8 >
             0.95 * room) {
        k *= 0.9;
      }
      for (auto& term : t) term.amplitude *= k;
      m.terms[i] = t;
    }
    return m;
  }

  [[nodiscard]] PlatformCommand at(double t) const {
    PlatformCommand c;
    for (int i = 0; i < kAxes; ++i) {
      for (const auto& term : terms[i]) {
        const double w = term.omega;
        c.axes[i].position += term.amplitude * (1.0 - std::cos(w * t));
        c.axes[i].velocity += term.amplitude * w * std::sin(w * t);
        c.axes[i].acceleration += term.amplitude * w * w * std::cos(w * t);
      }
    }
    return c;
  }
};

enum class Stream { kRandom, kSpiky, kNonFinite, kStep, kHold, kRamp, kOverdrive };
inline const char* stream_name(Stream s) {
  switch (s) {
    case Stream::kRandom:
      return "random";
    case Stream::kSpiky:
      return "spiky";
    case Stream::kNonFinite:
      return "nonfinite";
    case Stream::kStep:
      return "step";
    case Stream::kHold:
      return "hold";
    case Stream::kRamp:
      return "ramp";
    case Stream::kOverdrive:
      return "overdrive";
  }
  return "?";
}

// Readable test parameter values in gtest's output.
inline void PrintTo(Stream s, std::ostream* os) { *os << stream_name(s); }

/// `n` desired commands of the given kind, fixed seed.
inline std::vector<PlatformCommand> make_stream(Stream kind, const PlatformLimits& limits, double T,
                                                int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Smooth and consistent; for kOverdrive within the velocity and acceleration limits but
  // three times too large for the box (reachable samples that are not viable).
  const SmoothMotion smooth = kind == Stream::kOverdrive
                                  ? SmoothMotion::random(limits, T, seed ^ 0x5eed, 0.8, 3.0)
                                  : SmoothMotion::random(limits, T, seed ^ 0x5eed, 1.5);
  std::vector<PlatformCommand> out(n);
  PlatformCommand held{};
  for (int k = 0; k < n; ++k) {
    const double t = k * T;
    PlatformCommand c = smooth.at(t);
    switch (kind) {
      case Stream::kOverdrive:
        break;
      case Stream::kRandom:
        for (int i = 0; i < kAxes; ++i) {
          const AxisLimits& l = limits.axes[i];
          c.axes[i] = {1.5 * (l.min_position + u(rng) * (l.max_position - l.min_position)),
                       2.0 * l.max_velocity * (2 * u(rng) - 1),
                       2.0 * l.max_acceleration * (2 * u(rng) - 1)};
        }
        break;
      case Stream::kSpiky:
        for (int i = 0; i < kAxes; ++i) {
          double* f[3] = {&c.axes[i].position, &c.axes[i].velocity, &c.axes[i].acceleration};
          for (double* x : f) {
            if (u(rng) < 0.02) *x = (u(rng) < 0.5 ? -1 : 1) * std::pow(10.0, 3.0 + 6.0 * u(rng));
          }
        }
        break;
      case Stream::kNonFinite:
        for (int i = 0; i < kAxes; ++i) {
          double* f[3] = {&c.axes[i].position, &c.axes[i].velocity, &c.axes[i].acceleration};
          for (double* x : f) {
            const double r = u(rng);
            if (r < 0.01)
              *x = kNaN;
            else if (r < 0.015)
              *x = kInf;
            else if (r < 0.02)
              *x = -kInf;
          }
        }
        // A long burst too.
        if (k >= n / 3 && k < n / 3 + 100) c.axes[0].position = kNaN;
        break;
      case Stream::kStep:
        // Piecewise-constant positions anywhere in 1.2 x the box, changing every ~0.3 s.
        if (k == 0 || u(rng) < T / 0.3) {
          for (int i = 0; i < kAxes; ++i) {
            const AxisLimits& l = limits.axes[i];
            held.axes[i] = {1.2 * (l.min_position + u(rng) * (l.max_position - l.min_position)),
                            0.0, 0.0};
          }
        }
        c = held;
        break;
      case Stream::kHold:
        // Lost samples: the previous sample repeats for 1-30 ticks now and then.
        if (k > 0 && u(rng) < 0.02) {
          const int len = 1 + static_cast<int>(u(rng) * 30);
          for (int j = 0; j < len && k < n; ++j, ++k) out[k] = out[k - 1];
          if (k >= n) return out;
          c = smooth.at(k * T);
        }
        break;
      case Stream::kRamp:
        // Every axis ramps at 1.5 x its velocity limit far past its upper limit and back.
        for (int i = 0; i < kAxes; ++i) {
          const AxisLimits& l = limits.axes[i];
          const double period = 8.0 * l.max_position / l.max_velocity;
          const double phase = std::fmod(t, period) / period;  // triangle 0 -> 4 max -> 0
          const double tri = phase < 0.5 ? phase * 2 : 2 - phase * 2;
          c.axes[i] = {4.0 * l.max_position * tri - l.max_position,
                       (phase < 0.5 ? 1.5 : -1.5) * l.max_velocity, 0.0};
        }
        break;
    }
    out[k] = c;
  }
  return out;
}

}  // namespace mpcue::test
