// Track preview (lap memory): from the second lap on, the predicted reference is the true future
// of a drive that repeats its circuit. The truth is analytic: an oval driven at a known speed whose
// reference is a known smooth function of the distance along the lap, so the reference at any
// future time follows from where the vehicle will be then.
#include "mpcue/cueing/track_preview.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"

namespace mpcue {
namespace {

constexpr double kDt = 0.01;
constexpr double kPi = std::numbers::pi;

// An oval: two 200 m straights joined by half circles of 60 m, driven anticlockwise.
struct Oval {
  double straight = 200.0, radius = 60.0;
  double length() const { return 2.0 * straight + 2.0 * kPi * radius; }
  Eigen::Vector2d at(double s) const {
    s = std::fmod(s, length());
    if (s < 0.0) s += length();
    const double arc = kPi * radius;
    if (s < straight) return {s, 0.0};
    if (s < straight + arc) {
      const double a = (s - straight) / radius;
      return {straight + radius * std::sin(a), radius - radius * std::cos(a)};
    }
    if (s < 2.0 * straight + arc) return {straight - (s - straight - arc), 2.0 * radius};
    const double a = (s - 2.0 * straight - arc) / radius;
    return {-radius * std::sin(a), radius + radius * std::cos(a)};
  }
  // The reference at distance s along the lap: smooth, periodic, every channel different.
  CueingReference reference(double s, double t) const {
    const double w = 2.0 * kPi * s / length();
    CueingReference r;
    r.t = t;
    r.specific_force = {std::sin(w), 2.0 * std::cos(2.0 * w), 0.5 * std::sin(3.0 * w)};
    r.angular_velocity = {0.1 * std::cos(w), 0.1 * std::sin(2.0 * w), 0.3 * std::cos(w)};
    return r;
  }
};

// The memory alone on every channel: the tests that compare the prediction with the oval's true
// future. (By default the yaw rate is mixed with the live guess; its own test is below.)
TrackPreviewSettings memory_only() {
  TrackPreviewSettings s;
  s.yaw_memory_weight = 1.0;
  return s;
}

double max_error(const std::vector<CueingReference>& predicted, const Oval& oval, double s_now,
                 double speed) {
  double worst = 0.0;
  for (std::size_t k = 0; k < predicted.size(); ++k) {
    const double tau = static_cast<double>(k + 1) * kDt;
    const CueingReference truth = oval.reference(s_now + speed * tau, 0.0);
    worst =
        std::max(worst, (predicted[k].specific_force - truth.specific_force).cwiseAbs().maxCoeff());
    worst = std::max(
        worst, (predicted[k].angular_velocity - truth.angular_velocity).cwiseAbs().maxCoeff());
  }
  return worst;
}

// Drives on from distance s at time t at `speed` until s reaches `until`, observing every tick.
void drive(TrackPreview& preview, const Oval& oval, double& s, double& t, double until,
           double speed = 30.0) {
  while (s < until) {
    preview.observe(oval.at(s), oval.reference(s, t));
    s += speed * kDt;
    t += kDt;
  }
}

// A memory that drove `laps` of the oval from its start at 30 m/s.
TrackPreview driven_laps(const Oval& oval, const TrackPreviewSettings& settings, double laps) {
  TrackPreview preview(settings, kDt);
  double s = 0.0, t = 0.0;
  drive(preview, oval, s, t, laps * oval.length());
  return preview;
}

// Its lap as a lap memory file (of the side-slip reference).
std::string saved(const TrackPreview& preview) {
  std::ostringstream out;
  preview.save(out, "side-slip");
  return out.str();
}

// Drives `metres` of the same oval 5 km away (another track), at 30 m/s from distance s: never
// previewed there.
void drive_another_track(TrackPreview& preview, const Oval& oval, double& s, double& t,
                         double metres) {
  const Eigen::Vector2d away{5000.0, 0.0};
  for (double driven = 0.0; driven < metres; driven += 30.0 * kDt) {
    preview.observe(oval.at(s) + away, oval.reference(s, t));
    EXPECT_NE(preview.state(), TrackPreviewState::kPreviewing);
    s += 30.0 * kDt;
    t += kDt;
  }
}

// Previewing the oval's true future from `s` (within 2 cm/s² over the horizon), no memory
// dropped.
void expect_previews_the_true_future(const TrackPreview& preview, const Oval& oval, double s) {
  std::vector<CueingReference> future(100);
  EXPECT_EQ(preview.state(), TrackPreviewState::kPreviewing);
  preview.predict(future);
  EXPECT_LT(max_error(future, oval, s - 30.0 * kDt, 30.0), 0.02);
  EXPECT_EQ(preview.memories_dropped(), 0u);
}

// Driven on another track (the same oval 5 km away): nothing is matched there, so the memory is
// never applied, and it is dropped after drop_after.
void expect_dropped_on_another_track(TrackPreview& preview, const TrackPreviewSettings& settings,
                                     const Oval& oval, double& s, double& t) {
  drive_another_track(preview, oval, s, t, settings.drop_after + 30.0);
  EXPECT_EQ(preview.memories_dropped(), 1u);
  EXPECT_FALSE(preview.has_lap());
}

TEST(TrackPreview, FirstLapIsTheLiveGuessThenTheTrueFuture) {
  const Oval oval;
  const TrackPreviewSettings settings = memory_only();
  TrackPreview preview(settings, kDt);
  std::vector<CueingReference> future(100);  // 1 s
  const double speed = 30.0;
  const double lap_time = oval.length() / speed;
  double worst_lap1_memory_share = 0.0, worst_lap3 = 0.0;
  int lap3_checks = 0;
  for (int n = 0; n * kDt < 3.0 * lap_time; ++n) {
    const double t = n * kDt, s = speed * t;
    const CueingReference now = oval.reference(s, t);
    preview.observe(oval.at(s), now);
    preview.predict(future);
    if (t < lap_time - 1.0) {
      // The first lap: nothing remembered, the reference decays (the MPC's `decay`).
      EXPECT_EQ(preview.state(), TrackPreviewState::kRecording);
      worst_lap1_memory_share = std::max(worst_lap1_memory_share, preview.confidence());
      const double tau = 0.5;
      const Eigen::Vector3d decayed =
          now.specific_force * std::exp(-tau / settings.fallback_decay_time);
      ASSERT_LT((future[49].specific_force - decayed).norm(), 1e-12) << t;
    }
    if (t > 2.0 * lap_time + 1.0 && n % 25 == 0) {
      EXPECT_EQ(preview.state(), TrackPreviewState::kPreviewing) << t;
      worst_lap3 = std::max(worst_lap3, max_error(future, oval, s, speed));
      ++lap3_checks;
    }
  }
  EXPECT_EQ(worst_lap1_memory_share, 0.0);
  EXPECT_TRUE(preview.has_lap());
  EXPECT_NEAR(preview.lap_length(), oval.length(), 1.0);
  EXPECT_GT(lap3_checks, 50);
  // Unit-amplitude channels: the decay guess is wrong by ~1 over the second; the memory by
  // its interpolation between points 1 m apart.
  EXPECT_LT(worst_lap3, 0.02);
}

TEST(TrackPreview, TimeWarpsToTheCurrentSpeed) {
  // Lap 1 and 2 at 30 m/s, then 24 m/s: the reference ahead arrives later, at s + 24 tau.
  const Oval oval;
  TrackPreview preview(memory_only(), kDt);
  std::vector<CueingReference> future(150);
  double s = 0.0, t = 0.0, worst = 0.0;
  const double lap = oval.length();
  drive(preview, oval, s, t, 2.0 * lap);
  int checks = 0;
  while (s < 2.8 * lap) {
    preview.observe(oval.at(s), oval.reference(s, t));
    preview.predict(future);
    if (s > 2.0 * lap + 100.0) {
      worst = std::max(worst, max_error(future, oval, s, 24.0));
      ++checks;
    }
    s += 24.0 * kDt;
    t += kDt;
  }
  EXPECT_GT(checks, 100);
  EXPECT_LT(worst, 0.03);
}

TEST(TrackPreview, TheYawRateMixesTheMemoryWithTheLiveGuess) {
  // From lap 3 the memory is the oval's true future; the live guess is a constant, so each
  // channel's prediction says how much of each it took: the forces and the roll and pitch rates
  // the memory alone, the yaw rate w of the memory and 1 - w of the live guess.
  const Oval oval;
  std::vector<CueingReference> live(100);
  for (CueingReference& r : live) {
    r.specific_force = {5.0, -5.0, 5.0};
    r.angular_velocity = {2.0, -2.0, 2.0};
  }
  for (const double w : {0.0, 0.6, 1.0}) {
    TrackPreviewSettings settings;
    settings.yaw_memory_weight = w;
    TrackPreview preview(settings, kDt);
    std::vector<CueingReference> future(live.size());
    double s = 0.0, t = 0.0;
    drive(preview, oval, s, t, 2.0 * oval.length() + 100.0);
    preview.predict(future, live);
    ASSERT_EQ(preview.confidence(), 1.0);
    const double s_now = s - 30.0 * kDt;  // the last observed tick
    for (std::size_t k = 0; k < future.size(); ++k) {
      const CueingReference truth =
          oval.reference(s_now + 30.0 * static_cast<double>(k + 1) * kDt, 0.0);
      EXPECT_LT((future[k].specific_force - truth.specific_force).cwiseAbs().maxCoeff(), 0.02);
      EXPECT_LT((future[k].angular_velocity.head<2>() - truth.angular_velocity.head<2>())
                    .cwiseAbs()
                    .maxCoeff(),
                0.02);
      const double mixed = w * truth.angular_velocity.z() + (1.0 - w) * 2.0;
      EXPECT_NEAR(future[k].angular_velocity.z(), mixed, 0.02) << w << " " << k;
    }
    // Without a live guess (the decay fallback: live_guess = "decay", or another
    // pre-processing) the yaw rate is the memory's alone, whatever the weight.
    preview.predict(future);
    for (std::size_t k = 0; k < future.size(); ++k) {
      const CueingReference truth =
          oval.reference(s_now + 30.0 * static_cast<double>(k + 1) * kDt, 0.0);
      EXPECT_LT((future[k].angular_velocity - truth.angular_velocity).cwiseAbs().maxCoeff(), 0.02)
          << w << " " << k;
    }
  }
}

TEST(TrackPreview, TheRememberedLongitudinalForceHoldsOnlyNearItsSpeed) {
  // Laps 1 and 2 at 30 m/s, lap 3 at another speed; the live guess a constant f_x of 5. The
  // memory never braked, so it has no speed profile: off the remembered speed, either way, f_x
  // fades to the live guess (by the log of the ratio, from 1x to 1.3x: at 1.15x or 1/1.15x it is
  // halfway, 0.47). As far as f_x leaves the memory, f_y (the memory's, time-warped) scales with
  // the square of the speed ratio: the same corners driven faster or slower. Without the scale
  // (lateral_speed_exponent = 0) f_y is the memory's at every speed.
  const Oval oval;
  std::vector<CueingReference> live(100);
  for (CueingReference& r : live) r.specific_force = {5.0, 0.0, 5.0};
  for (const double ratio : {1.0, 1.15, 1.45, 1.0 / 1.15, 0.7}) {
    TrackPreviewSettings settings;
    const double from = std::log(settings.longitudinal_speed_ratio_start);
    const double to = std::log(settings.longitudinal_speed_ratio_end);
    const double f_x_share = std::clamp((to - std::abs(std::log(ratio))) / (to - from), 0.0, 1.0);
    for (const double exponent : {2.0, 0.0}) {
      settings.lateral_speed_exponent = exponent;
      TrackPreview preview(settings, kDt);
      std::vector<CueingReference> future(live.size());
      double s = 0.0, t = 0.0;
      drive(preview, oval, s, t, 2.0 * oval.length());
      const double speed = 30.0 * ratio;
      drive(preview, oval, s, t, 2.0 * oval.length() + 150.0, speed);
      preview.predict(future, live);
      const double s_now = s - speed * kDt;
      const double scale = std::pow(ratio, exponent * (1.0 - f_x_share));
      double least_share = 1.0, most_share = 0.0, worst_f_y = 0.0;
      for (std::size_t k = 0; k < future.size(); ++k) {
        const CueingReference truth =
            oval.reference(s_now + speed * static_cast<double>(k + 1) * kDt, 0.0);
        worst_f_y = std::max(
            worst_f_y, std::abs(future[k].specific_force.y() - scale * truth.specific_force.y()));
        // The memory's share of f_x: f_x = share truth + (1 - share) 5.
        const double share =
            (future[k].specific_force.x() - 5.0) / (truth.specific_force.x() - 5.0);
        least_share = std::min(least_share, share);
        most_share = std::max(most_share, share);
      }
      EXPECT_LT(worst_f_y, 0.03 * scale) << ratio << " " << exponent;
      if (exponent == 0.0) continue;  // the f_x share is the same
      EXPECT_NEAR(least_share, f_x_share, 0.02) << ratio;
      EXPECT_NEAR(most_share, f_x_share, 0.02) << ratio;
    }
  }
}

TEST(TrackPreview, TheRememberedForceIsItsMeanOverTheSmoothingWindow) {
  // A kerb on the oval: a Gaussian bump of sigma = 1 m in f_y and in the yaw rate at one place.
  // From lap 3 the predicted f_y there is the bump's mean over +- h = 30 m/s x
  // force_smoothing_time around it, analytically A sigma sqrt(pi / 2) erf(h / (sigma sqrt 2)) / h;
  // the yaw rate (not a force) keeps its full height, and so does f_y without the smoothing.
  const Oval oval;
  const double bump_at = 500.0, sigma = 1.0, f_y_bump = 4.0, yaw_bump = 0.3;
  const auto bump = [&](double s) {
    const double d = std::remainder(s - bump_at, oval.length());
    return std::exp(-d * d / (2.0 * sigma * sigma));
  };
  const auto bumpy = [&](double s, double t) {
    CueingReference r = oval.reference(s, t);
    r.specific_force.y() += f_y_bump * bump(s);
    r.angular_velocity.z() += yaw_bump * bump(s);
    return r;
  };
  for (const double smoothing : {0.06, 0.0}) {
    TrackPreviewSettings settings = memory_only();
    settings.force_smoothing_time = smoothing;
    TrackPreview preview(settings, kDt);
    std::vector<CueingReference> future(100);
    double s = 0.0, t = 0.0;
    while (s < 2.0 * oval.length() + bump_at - 20.0) {
      preview.observe(oval.at(s), bumpy(s, t));
      s += 30.0 * kDt;
      t += kDt;
    }
    preview.predict(future);
    const double s_now = s - 30.0 * kDt;
    double f_y_peak = 0.0, yaw_peak = 0.0;
    for (std::size_t k = 0; k < future.size(); ++k) {
      const CueingReference base =
          oval.reference(s_now + 30.0 * static_cast<double>(k + 1) * kDt, 0.0);
      f_y_peak = std::max(f_y_peak, future[k].specific_force.y() - base.specific_force.y());
      yaw_peak = std::max(yaw_peak, future[k].angular_velocity.z() - base.angular_velocity.z());
    }
    const double h = 30.0 * smoothing;
    const double mean = h > 0.0 ? f_y_bump * sigma * std::sqrt(kPi / 2.0) *
                                      std::erf(h / (sigma * std::sqrt(2.0))) / h
                                : f_y_bump;
    EXPECT_NEAR(f_y_peak, mean, 0.05 * f_y_bump) << smoothing;
    EXPECT_NEAR(yaw_peak, yaw_bump, 0.03 * yaw_bump) << smoothing;
  }
}

// A lap driven with a speed profile on an oval of 400 m straights: 20 m/s through the corners,
// accelerating out of them at `push` up to `top`, braking into them at `brake` (m/s^2). The
// reference's f_x is half the acceleration (Table 1's longitudinal gain), the other channels
// the oval's.
struct SpeedLap {
  Oval oval{.straight = 400.0};
  double top = 30.0, push = 4.0, brake = 8.0, corner = 20.0;
  double speed(double s) const {
    s = std::fmod(s, oval.length());
    const double arc = kPi * oval.radius;
    const double exit = s < oval.straight + arc ? 0.0 : oval.straight + arc;
    if (s >= exit + oval.straight) return corner;
    if (exit == 0.0 && s >= oval.straight) return corner;
    const double from_exit = s - exit, to_entry = exit + oval.straight - s;
    return std::min({top, std::sqrt(corner * corner + 2.0 * push * from_exit),
                     std::sqrt(corner * corner + 2.0 * brake * to_entry)});
  }
  CueingReference reference(double s, double t) const {
    CueingReference r = oval.reference(s, t);
    const double h = 0.05;  // m: v dv/ds by central differences of v^2 / 2
    const double v1 = speed(s + h), v0 = speed(std::max(0.0, s - h));
    r.specific_force.x() = 0.5 * (v1 * v1 - v0 * v0) / (4.0 * h);
    return r;
  }
  // Drives from s until `until`, observing every tick.
  void drive(TrackPreview& preview, double& s, double& t, double until) const {
    while (s < until) {
      preview.observe(oval.at(s), reference(s, t));
      s += speed(s) * kDt;
      t += kDt;
    }
  }
};

TEST(TrackPreview, AFasterLapBrakesWhereTheSpeedProfileSays) {
  // Lap 1 at 30 m/s on the straights, braking at 8 m/s^2 into the corners; lap 2 at 40 m/s. On
  // lap 2's first straight, 150 m before the corner, the memory's braking (from 30, 31 m before
  // the corner, 3 s ahead) would come too late. The speed profile holds 40 m/s and brakes at 0.9
  // of the memory's hardest braking, 7.2 m/s^2, down to the 20 m/s the memory braked to: its
  // f_x is 0.5 x -7.2 = -3.6 from (150 - (40^2 - 20^2) / (2 x 7.2)) / 40 = 1.67 s ahead, 0 before.
  // Without the profile (speed_profile_braking 0) f_x is the live guess, here 0.
  const SpeedLap slow;
  SpeedLap fast = slow;
  fast.top = 40.0;
  fast.push = 6.0;
  fast.brake = 10.0;
  for (const double share : {0.9, 0.0}) {
    TrackPreviewSettings settings;
    settings.speed_profile_braking = share;
    TrackPreview preview(settings, kDt);
    double s = 0.0, t = 0.0;
    slow.drive(preview, s, t, slow.oval.length() + 10.0);
    ASSERT_TRUE(preview.has_lap());
    fast.drive(preview, s, t, slow.oval.length() + 250.0);
    ASSERT_EQ(preview.state(), TrackPreviewState::kPreviewing);
    std::vector<CueingReference> live(300), future(300);  // 3 s; the live guess: 0
    preview.predict(future, live);
    for (std::size_t k = 0; k < future.size(); ++k) {
      const double tau = static_cast<double>(k + 1) * kDt;
      const double f_x = future[k].specific_force.x();
      if (share == 0.0) {
        EXPECT_NEAR(f_x, 0.0, 1e-9) << tau;
      } else if (tau < 1.6) {
        EXPECT_NEAR(f_x, 0.0, 0.3) << tau;
      } else if (tau > 1.85) {
        EXPECT_NEAR(f_x, -3.6, 0.4) << tau;
      }
    }
    // Departed 10 m to the side (beyond match_radius): while the memory blends out, the place
    // on it is stale, so f_x blends to the live guess, with no braking from the profile.
    for (int n = 0; n < 10; ++n) {
      preview.observe(slow.oval.at(s) + Eigen::Vector2d{0.0, -10.0}, fast.reference(s, t));
      s += fast.speed(s) * kDt;
      t += kDt;
    }
    ASSERT_EQ(preview.state(), TrackPreviewState::kDeparted);
    ASSERT_GT(preview.confidence(), 0.0);
    preview.predict(future, live);
    for (const CueingReference& r : future) EXPECT_NEAR(r.specific_force.x(), 0.0, 0.3);
  }
}

TEST(TrackPreview, ReverseDrivingIsNeverPreviewedAndDropsTheMemory) {
  const Oval oval;
  const TrackPreviewSettings settings;
  TrackPreview preview(settings, kDt);
  double s = 0.0, t = 0.0;
  drive(preview, oval, s, t, 1.3 * oval.length());
  ASSERT_TRUE(preview.has_lap());
  ASSERT_EQ(preview.state(), TrackPreviewState::kPreviewing);
  // Turn round: the same line the other way. The position matches, the heading does not.
  double driven = 0.0, max_confidence_late = 0.0;
  bool dropped = false;
  while (driven < settings.drop_after + 50.0) {
    s -= 30.0 * kDt;
    driven += 30.0 * kDt;
    t += kDt;
    preview.observe(oval.at(s), oval.reference(s, t));
    if (driven > 30.0 * settings.blend_time + 1.0)
      max_confidence_late = std::max(max_confidence_late, preview.confidence());
    if (driven < settings.drop_after) {
      EXPECT_NE(preview.state(), TrackPreviewState::kPreviewing);
    }
    dropped = dropped || preview.memories_dropped() > 0;
  }
  EXPECT_EQ(max_confidence_late, 0.0);
  EXPECT_TRUE(dropped);
  EXPECT_FALSE(preview.has_lap());  // a new memory is being recorded
}

TEST(TrackPreview, ANewTrackDropsTheMemoryAndARestartOnTheGridIsFoundAgain) {
  const Oval oval;
  const TrackPreviewSettings settings = memory_only();
  TrackPreview preview(settings, kDt);
  double s = 0.0, t = 0.0;
  drive(preview, oval, s, t, 1.5 * oval.length());
  ASSERT_EQ(preview.state(), TrackPreviewState::kPreviewing);
  // A restart from the grid: the vehicle jumps back to the start and drives on.
  s = 0.0;
  for (int n = 0; n < 300; ++n) {
    preview.observe(oval.at(s), oval.reference(s, t));
    s += 30.0 * kDt;
    t += kDt;
  }
  expect_previews_the_true_future(preview, oval, s);
  expect_dropped_on_another_track(preview, settings, oval, s, t);
}

// The lap memory kept between drives: a new drive that starts from a saved lap previews its
// first lap as the lap it was saved on, and a memory saved elsewhere is never applied.
TEST(TrackPreview, ASavedLapPreviewsTheNextDrivesFirstLap) {
  const Oval oval;
  const TrackPreviewSettings settings = memory_only();
  const TrackPreview first = driven_laps(oval, settings, 1.5);
  ASSERT_TRUE(first.has_lap());
  const std::string file = saved(first);
  // Without a lap there is nothing to save.
  TrackPreview empty(settings, kDt);
  std::ostringstream nothing;
  EXPECT_THROW(empty.save(nothing, "side-slip"), std::runtime_error);

  // The next drive: from the grid, its first tick on the line. Found by the whole-memory search
  // and previewed as the true future within a second.
  TrackPreview next(settings, kDt);
  std::istringstream in(file);
  next.load(in, "lap.txt", "side-slip");
  EXPECT_TRUE(next.has_lap());
  EXPECT_EQ(next.memory_points(), first.memory_points());
  EXPECT_NEAR(next.lap_length(), first.lap_length(), 1e-9);
  EXPECT_EQ(next.state(), TrackPreviewState::kDeparted);
  double s = 0.0, t = 0.0;
  drive(next, oval, s, t, 40.0);  // 1.3 s
  EXPECT_EQ(next.confidence(), 1.0);
  expect_previews_the_true_future(next, oval, s);

  // Saved on another track: never previewed, dropped after drop_after.
  TrackPreview elsewhere(settings, kDt);
  std::istringstream again(file);
  elsewhere.load(again, "lap.txt", "side-slip");
  s = 0.0;
  expect_dropped_on_another_track(elsewhere, settings, oval, s, t);
}

// A file that is not a lap memory for these settings is refused in one line naming the file
// and the line, and the memory stays as it was.
TEST(TrackPreview, ABadLapMemoryFileIsRefusedNamingItsLine) {
  const Oval oval;
  const TrackPreviewSettings settings = memory_only();
  const TrackPreview recorded = driven_laps(oval, settings, 1.2);
  const std::string good = saved(recorded);
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const std::string first_point = good.substr(good.find("points"));
  const std::string point_line = first_point.substr(
      first_point.find('\n') + 1,
      first_point.find('\n', first_point.find('\n') + 1) - first_point.find('\n') - 1);
  struct Bad {
    std::string text, says;
  };
  const std::vector<Bad> bad = {
      {"", "lap.txt:1: not a lap memory"},
      {replace("mpcue lap memory 1", "mpcue lap memory 2"), "lap.txt:1: not a lap memory"},
      {replace("reference side-slip", "reference vehicle"),
       "lap.txt:2: the lap memory holds the 'vehicle' reference, this run pre-processes "
       "'side-slip'"},
      {replace("spacing 0.5", "spacing 1"), "lap.txt:3: recorded at a spacing of 1 m"},
      {replace("spacing 0.5", "spacing x"), "lap.txt:3: spacing is not a number: 'x'"},
      {replace("points ", "points 2000000000 "), "lap.txt:4: expected 'points VALUE'"},
      {replace("points " + std::to_string(recorded.memory_points()), "points 99999999"),
       "lap.txt:4: 99999999 points are longer than [mpc.track_preview] max_lap_length"},
      {replace("points " + std::to_string(recorded.memory_points()), "points 2"),
       "lap.txt:4: points must be a whole number of at least 3"},
      {replace(point_line, "1 2 3"), "lap.txt:5: a point is 9 numbers"},
      {replace(point_line, point_line + " 7"), "lap.txt:5: a point is 9 numbers"},
      {replace(point_line, "1 2 -3 0 0 0 0 0 0"),
       "lap.txt:5: a position beyond 1e7 m or a negative speed"},
      {good.substr(0, good.rfind('\n', good.size() / 2) + 1), "lap.txt: ends at line"},
  };
  TrackPreview target(settings, kDt);
  for (const Bad& b : bad) {
    std::istringstream in(b.text);
    try {
      target.load(in, "lap.txt", "side-slip");
      ADD_FAILURE() << "accepted: " << b.says;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(b.says), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    }
    EXPECT_FALSE(target.has_lap()) << b.says;  // as it was: nothing
  }
  std::istringstream in(good);
  target.load(in, "lap.txt", "side-slip");
  EXPECT_TRUE(target.has_lap());
  // A bad file over a good memory leaves the good one.
  std::istringstream truncated(good.substr(0, good.size() / 2));
  EXPECT_THROW(target.load(truncated, "lap.txt", "side-slip"), std::runtime_error);
  EXPECT_TRUE(target.has_lap());
  EXPECT_EQ(target.memory_points(), recorded.memory_points());
}

TEST(TrackPreview, AnotherLineBlendsBackToTheLiveGuess) {
  // 20 m off the remembered line (beyond match_radius): departed, the confidence falls to 0
  // within blend_time, and the prediction is the decay guess again.
  const Oval oval;
  const TrackPreviewSettings settings;
  TrackPreview preview(settings, kDt);
  std::vector<CueingReference> future(100);
  double s = 0.0, t = 0.0;
  drive(preview, oval, s, t, 1.5 * oval.length());
  ASSERT_DOUBLE_EQ(preview.confidence(), 1.0);
  for (int n = 0; n * kDt < settings.blend_time + 0.05; ++n) {
    preview.observe(oval.at(s) + Eigen::Vector2d{0.0, 20.0}, oval.reference(s, t));
    s += 30.0 * kDt;
    t += kDt;
  }
  EXPECT_EQ(preview.state(), TrackPreviewState::kDeparted);
  EXPECT_EQ(preview.confidence(), 0.0);
  const CueingReference now = oval.reference(s - 30.0 * kDt, t - kDt);
  preview.predict(future);
  EXPECT_LT((future[0].specific_force -
             now.specific_force * std::exp(-kDt / settings.fallback_decay_time))
                .norm(),
            1e-12);
}

TEST(TrackPreview, HostilePositionsAndReferencesGiveFinitePredictions) {
  TrackPreview preview(TrackPreviewSettings{}, kDt);
  std::vector<CueingReference> future(300);
  const Oval oval;
  const double nan = std::nan("");
  for (int n = 0; n < 20000; ++n) {
    const double s = 30.0 * kDt * n;
    Eigen::Vector2d p = oval.at(s);
    if (n % 97 == 0) p = {nan, 0.0};
    if (n % 331 == 0) p = {1e300, -1e300};
    CueingReference r = oval.reference(s, n * kDt);
    if (n % 53 == 0) r.specific_force.x() = nan;
    r.paused = n % 1000 < 5;
    preview.observe(p, r);
    preview.predict(future);
    for (const CueingReference& f : future) {
      ASSERT_TRUE(f.specific_force.allFinite() && f.angular_velocity.allFinite()) << n;
    }
  }
  // With the speed profile: a memory that braked, its f_x wild, then a faster lap, jumps and
  // all, with a live guess.
  TrackPreview braked(TrackPreviewSettings{}, kDt);
  const SpeedLap slow;
  SpeedLap fast = slow;
  fast.top = 40.0;
  std::vector<CueingReference> live(300);
  double s = 0.0, t = 0.0;
  for (int n = 0; n < 30000; ++n) {
    const SpeedLap& lap = s < slow.oval.length() + 10.0 ? slow : fast;
    Eigen::Vector2d p = lap.oval.at(s);
    if (n % 997 == 0) p = {nan, 0.0};
    if (n > 6000 && n % 3331 == 0) p = {1e300, -1e300};  // after lap 1 closed (~45 s)
    CueingReference r = lap.reference(s, t);
    r.specific_force.x() *= n % 2 == 0 ? 1e12 : -1e12;
    if (n % 53 == 0) r.specific_force.x() = nan;
    braked.observe(p, r);
    braked.predict(future, live);
    for (const CueingReference& f : future) {
      ASSERT_TRUE(f.specific_force.allFinite() && f.angular_velocity.allFinite()) << n;
    }
    s += lap.speed(s) * kDt;
    t += kDt;
  }
  EXPECT_TRUE(braked.has_lap());
  EXPECT_EQ(braked.memories_dropped(), 0U);
  // A memory of forces near the largest double: the smoothing window's running sum must not
  // overflow.
  TrackPreview huge(TrackPreviewSettings{}, kDt);
  s = 0.0;
  for (int n = 0; s < 2.5 * oval.length(); ++n) {
    CueingReference r = oval.reference(s, n * kDt);
    r.specific_force = Eigen::Vector3d::Constant(n % 2 == 0 ? 1e308 : -1e308);
    huge.observe(oval.at(s), r);
    huge.predict(future);
    for (const CueingReference& f : future) ASSERT_TRUE(f.specific_force.allFinite()) << n;
    s += 30.0 * kDt;
  }
  EXPECT_EQ(huge.state(), TrackPreviewState::kPreviewing);
}

TEST(TrackPreview, ObserveAndPredictAllocateNothing) {
  const Oval oval;
  TrackPreview preview(TrackPreviewSettings{}, kDt);
  std::vector<CueingReference> future(100);
  const long before = test_support::allocations();
  for (int n = 0; n < 10000; ++n) {  // over a lap closing, previewing and departing
    const double s = 30.0 * kDt * n;
    preview.observe(oval.at(s) + Eigen::Vector2d{0.0, n > 8000 ? 30.0 : 0.0},
                    oval.reference(s, n * kDt));
    preview.predict(future);
  }
  EXPECT_EQ(test_support::allocations(), before);
  EXPECT_TRUE(preview.has_lap());
}

TEST(TrackPreview, InvalidSettingsNameTheirKey) {
  const auto message = [](TrackPreviewSettings s) {
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TrackPreviewSettings s;
  s.spacing = 0.0;
  EXPECT_NE(message(s).find("[mpc.track_preview] spacing"), std::string::npos);
  s = {};
  s.match_radius = std::nan("");
  EXPECT_NE(message(s).find("match_radius"), std::string::npos);
  s = {};
  s.max_speed_ratio = 0.5;
  EXPECT_NE(message(s).find("max_speed_ratio"), std::string::npos);
  s = {};
  s.longitudinal_speed_ratio_start = 1.5;  // not below the end (1.3)
  EXPECT_NE(message(s).find("longitudinal_speed_ratio_start"), std::string::npos);
  s = {};
  s.speed_profile_braking = -0.1;
  EXPECT_NE(message(s).find("speed_profile_braking"), std::string::npos);
  s = {};
  s.force_smoothing_time = -0.01;
  EXPECT_NE(message(s).find("force_smoothing_time"), std::string::npos);
  s.force_smoothing_time = std::nan("");
  EXPECT_NE(message(s).find("force_smoothing_time"), std::string::npos);
  s = {};
  s.lateral_speed_exponent = 5.0;
  EXPECT_NE(message(s).find("lateral_speed_exponent"), std::string::npos);
  s = {};
  s.yaw_memory_weight = 1.5;
  EXPECT_NE(message(s).find("yaw_memory_weight"), std::string::npos);
  s.yaw_memory_weight = std::nan("");
  EXPECT_NE(message(s).find("yaw_memory_weight"), std::string::npos);
  s = {};
  s.min_lap_length = 10.0;
  EXPECT_NE(message(s).find("min_lap_length"), std::string::npos);
  EXPECT_EQ(message(TrackPreviewSettings{}), "");
  s = {};
  s.spacing = 2.0;  // 500 points of 80 bytes
  EXPECT_DOUBLE_EQ(TrackPreview::memory_bytes_per_km(s), 40000.0);
}

}  // namespace
}  // namespace mpcue
