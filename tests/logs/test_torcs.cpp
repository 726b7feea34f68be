// TORCS telemetry: the conventions TORCS uses, checked on the recorded lap (data/) from the raw
// columns alone (kinematics, no mpcue code), then the conversion to mpcue's samples, checked
// against closed forms and physical sign tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "mpcue/logs/vehicle_log.hpp"
#include "mpcue/telemetry/torcs.hpp"

namespace mpcue {
namespace {

const std::string kLapPath = std::string(MPCUE_DATA_DIR) + "/torcs_forza_berniw_100hz.csv";

// The lap's raw columns, read with the standard library only (independent of the io stage).
struct RawLap {
  std::vector<std::vector<double>> columns;  // indexed like kTorcsColumns
  const std::vector<double>& operator[](std::string_view name) const {
    for (std::size_t i = 0; i < kTorcsColumns.size(); ++i) {
      if (kTorcsColumns[i] == name) return columns[i];
    }
    throw std::out_of_range(std::string(name));
  }
  std::size_t size() const { return columns[0].size(); }
};

const RawLap& raw_lap() {
  static const RawLap lap = [] {
    RawLap l;
    l.columns.resize(kTorcsColumns.size());
    std::ifstream in(kLapPath);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::stringstream ss(line);
      std::string field;
      for (auto& column : l.columns) {
        std::getline(ss, field, ',');
        column.push_back(std::stod(field));
      }
    }
    return l;
  }();
  return lap;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

// Central differences over the driving part of the lap (after the t = 0 settling block), and
// the matching sample indices, so that each check compares signals at the same instants.
struct Driving {
  std::vector<std::size_t> index;
  std::vector<double> derivative(const std::vector<double>& x, bool angle = false) const {
    const auto& t = raw_lap()["t"];
    std::vector<double> d;
    for (const std::size_t i : index) {
      double dx = x[i + 1] - x[i - 1];
      if (angle) dx = std::remainder(dx, 2 * std::numbers::pi);  // yaw wraps at +-pi
      d.push_back(dx / (t[i + 1] - t[i - 1]));
    }
    return d;
  }
  std::vector<double> at(const std::vector<double>& x) const {
    std::vector<double> v;
    for (const std::size_t i : index) v.push_back(x[i]);
    return v;
  }
};

const Driving& driving() {
  static const Driving d = [] {
    Driving out;
    const auto& t = raw_lap()["t"];
    for (std::size_t i = 1; i + 1 < t.size(); ++i) {
      if (t[i - 1] > 0.05) out.index.push_back(i);
    }
    return out;
  }();
  return d;
}

TEST(TorcsLap, IsRecognisedAndParsesCompletely) {
  const VehicleLog log = read_vehicle_log(kLapPath);
  EXPECT_EQ(log.format, VehicleLog::Format::kTorcs);
  EXPECT_EQ(log.samples.size(), 10107u);
  EXPECT_EQ(raw_lap().size(), 10107u);
  EXPECT_EQ(log.non_finite_values, 0u);
  EXPECT_TRUE(log.ignored_columns.empty());
}

// The reader's positions are the x, y, z columns (the raw file, read independently).
TEST(TorcsLap, PositionIsTheWorldXyzColumns) {
  const VehicleLog log = read_vehicle_log(kLapPath);
  const RawLap& raw = raw_lap();
  ASSERT_EQ(log.samples.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); i += 97) {
    const VehicleSample& s = log.samples[i];
    ASSERT_TRUE(s.has_position) << i;
    EXPECT_EQ(s.position, Eigen::Vector3d(raw["x"][i], raw["y"][i], raw["z"][i])) << i;
    EXPECT_FALSE(s.has_lap_distance);  // the recorder writes no distance from the start line
  }
}

// The positions are physically those of the car: over every half second the straight distance
// between the positions matches the speed integrated over the time stamps (the chord of a
// 40 m arc in the tightest corner is 0.7 % shorter; the file keeps 5 significant digits, 0.1 m),
// and the lap closes: after one lap the car passes within a few metres of its grid slot.
TEST(TorcsLap, PositionsMatchSpeedTimesTimeAndTheLapCloses) {
  const VehicleLog log = read_vehicle_log(kLapPath);
  const std::vector<VehicleSample>& s = log.samples;
  std::size_t first = 0;  // the rows stamped t = 0 while the car settles on the grid
  while (first < s.size() && s[first].t == 0.0) ++first;
  ASSERT_GT(first, 0u);
  ASSERT_LT(first + 1000, s.size());
  constexpr std::size_t kWindow = 50;  // 0.5 s at 100 Hz
  double worst = 0.0;
  std::size_t windows = 0;
  for (std::size_t i = first; i + kWindow < s.size(); i += 10) {
    double travelled = 0.0;  // trapezoid of |v| dt; the body velocity's norm is the speed
    for (std::size_t k = i; k < i + kWindow; ++k) {
      travelled += 0.5 * (s[k].velocity.norm() + s[k + 1].velocity.norm()) * (s[k + 1].t - s[k].t);
    }
    const double chord = (s[i + kWindow].position - s[i].position).norm();
    const double error = std::abs(chord - travelled) - (0.01 * travelled + 0.1);
    worst = std::max(worst, error);
    ++windows;
  }
  EXPECT_GT(windows, 900u);
  EXPECT_LE(worst, 0.0) << "a half second whose displacement misses speed x time by more than "
                           "1 % + 0.1 m";

  // The whole drive: the path length is the integral of the speed (to 0.5 %).
  double path = 0.0, integral = 0.0;
  for (std::size_t k = first; k + 1 < s.size(); ++k) {
    path += (s[k + 1].position - s[k].position).norm();
    integral += 0.5 * (s[k].velocity.norm() + s[k + 1].velocity.norm()) * (s[k + 1].t - s[k].t);
  }
  EXPECT_NEAR(path, integral, 0.005 * integral);

  // The lap closes: once more than 1 km away, the car comes back to within 5 m of where it
  // started, having driven a lap in between: TORCS's road/forza.xml gives 5.85 km of centre line
  // (its segments' lengths and arcs summed), which the robot's racing line cuts by a few %.
  const Eigen::Vector3d start = s.front().position;
  bool away = false;
  double closest = 1e9, driven = 0.0, driven_at_closest = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    driven += (s[k].position - s[k - 1].position).norm();
    const double d = (s[k].position - start).norm();
    away = away || d > 1000.0;
    if (away && d < closest) {
      closest = d;
      driven_at_closest = driven;
    }
  }
  EXPECT_LT(closest, 5.0);
  EXPECT_GT(driven_at_closest, 5500.0);
  EXPECT_LT(driven_at_closest, 6000.0);
}

// vz is the world vertical velocity: dz/dt = vz. If (vx, vy, vz) were body axes, dz/dt would be
// the third row of R = Rz Ry Rx times them, which is far off (the car climbs 4 % grades at
// 80 m/s). So vx, vy are horizontal: the heading frame, world axes turned by yaw only.
TEST(TorcsConventions, VelocityIsInTheHeadingFrameWithWorldVertical) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  const auto dz_dt = d.derivative(lap["z"]);
  const auto vx = d.at(lap["vx"]), vy = d.at(lap["vy"]), vz = d.at(lap["vz"]);
  const auto roll = d.at(lap["roll"]), pitch = d.at(lap["pitch"]);
  std::vector<double> body_hypothesis;
  for (std::size_t k = 0; k < vx.size(); ++k) {
    body_hypothesis.push_back(-std::sin(pitch[k]) * vx[k] +
                              std::cos(pitch[k]) * std::sin(roll[k]) * vy[k] +
                              std::cos(pitch[k]) * std::cos(roll[k]) * vz[k]);
  }
  EXPECT_LT(rms_difference(dz_dt, vz), 0.05);
  EXPECT_GT(rms_difference(dz_dt, body_hypothesis), 1.0);
}

// The body lies on the road: climbing at grade vz / vx the nose is up. ISO 8855 pitch (right
// hand about y left) is then negative: vz = -vx sin(pitch). The opposite convention fails.
TEST(TorcsConventions, PitchIsPositiveNoseDown) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  const auto vx = d.at(lap["vx"]), vz = d.at(lap["vz"]), pitch = d.at(lap["pitch"]);
  std::vector<double> climb_iso;
  for (std::size_t k = 0; k < vx.size(); ++k) climb_iso.push_back(-vx[k] * std::sin(pitch[k]));
  EXPECT_GT(correlation(vz, climb_iso), 0.95);
}

// Yaw is the heading from the world x axis, counter-clockwise (z up): the world direction of
// travel atan2(dy/dt, dx/dt) equals yaw + side-slip angle atan2(vy, vx).
TEST(TorcsConventions, YawIsTheHeadingCounterClockwiseFromWorldX) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  const auto dx = d.derivative(lap["x"]), dy = d.derivative(lap["y"]);
  const auto yaw = d.at(lap["yaw"]), vx = d.at(lap["vx"]), vy = d.at(lap["vy"]);
  double sum_iso = 0, sum_mirrored = 0;
  int n = 0;
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (std::hypot(dx[k], dy[k]) < 5.0) continue;  // direction undefined when crawling
    const double course = std::atan2(dy[k], dx[k]);
    const double slip = std::atan2(vy[k], vx[k]);
    sum_iso += std::pow(std::remainder(course - (yaw[k] + slip), 2 * std::numbers::pi), 2);
    sum_mirrored += std::pow(std::remainder(course - (-yaw[k] + slip), 2 * std::numbers::pi), 2);
    ++n;
  }
  EXPECT_GT(n, 9000);
  EXPECT_LT(std::sqrt(sum_iso / n), 0.03);  // rad; positions are printed to 5 digits
  EXPECT_GT(std::sqrt(sum_mirrored / n), 0.5);
}

// p, q, r are the time derivatives of roll, pitch, yaw (TORCS integrates them directly), not
// body rates: so the conversion must map them through the Euler kinematics.
TEST(TorcsConventions, PqrAreEulerAngleRates) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  EXPECT_GT(correlation(d.derivative(lap["roll"]), d.at(lap["p"])), 0.99);
  EXPECT_GT(correlation(d.derivative(lap["pitch"]), d.at(lap["q"])), 0.99);
  EXPECT_GT(correlation(d.derivative(lap["yaw"], true), d.at(lap["r"])), 0.999);
}

// ax, ay are the heading-frame kinematic acceleration (v' = a - r x v in a frame turning at r):
// ax = vx' - r vy, ay = vy' + r vx; az = vz' (world vertical, so az = 0 at rest).
TEST(TorcsConventions, AccelerationIsKinematicInTheHeadingFrame) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  const auto dvx = d.derivative(lap["vx"]), dvy = d.derivative(lap["vy"]);
  const auto vx = d.at(lap["vx"]), vy = d.at(lap["vy"]), r = d.at(lap["r"]);
  std::vector<double> ax_kin, ay_kin;
  for (std::size_t k = 0; k < vx.size(); ++k) {
    ax_kin.push_back(dvx[k] - r[k] * vy[k]);
    ay_kin.push_back(dvy[k] + r[k] * vx[k]);
  }
  EXPECT_GT(correlation(ax_kin, d.at(lap["ax"])), 0.97);
  EXPECT_GT(correlation(ay_kin, d.at(lap["ay"])), 0.99);
  EXPECT_GT(correlation(d.derivative(lap["vz"]), d.at(lap["az"])), 0.85);
}

// Roll cannot be checked kinematically on this lap (vy is too small for the cross slope to show
// in dz/dt). TORCS applies the same right-hand rule to roll as to pitch (a wheel's height is
// z - x sin(pitch) + y sin(roll)), and the data agree with it plausibly: read as ISO 8855, the
// slow part of roll says the corners are banked into the turn (left turn, ay > 0: left side
// low, roll < 0), as race tracks are; read the other way they would all lean out.
TEST(TorcsConventions, RollReadAsIsoMeansCornersBankedInwards) {
  const RawLap& lap = raw_lap();
  const Driving& d = driving();
  // One second moving averages: the banking, not the suspension's quick motions.
  const auto smooth = [](const std::vector<double>& x) {
    constexpr std::size_t kHalf = 50;
    std::vector<double> out;
    for (std::size_t i = kHalf; i + kHalf < x.size(); ++i) {
      out.push_back(std::accumulate(x.begin() + static_cast<std::ptrdiff_t>(i - kHalf),
                                    x.begin() + static_cast<std::ptrdiff_t>(i + kHalf + 1), 0.0) /
                    (2 * kHalf + 1));
    }
    return out;
  };
  EXPECT_LT(correlation(smooth(d.at(lap["roll"])), smooth(d.at(lap["ay"]))), -0.4);
}

TEST(TorcsLap, SettledOnTheGridFeelsOneGUpwards) {
  const VehicleLog log = read_vehicle_log(kLapPath);
  // The lap opens with ~1 s stamped t = 0 while the car drops onto the grid and settles; take
  // its last half second. TORCS's stationary-grip model chatters ax, ay by +-12 m/s^2 from one
  // 2 ms step to the next there, so the horizontal check is on the mean.
  std::size_t last_at_zero = 0;
  while (log.samples[last_at_zero + 1].t == 0.0) ++last_at_zero;
  ASSERT_GT(last_at_zero, 60u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int n = 0;
  for (std::size_t i = last_at_zero - 50; i <= last_at_zero; ++i, ++n) {
    const VehicleSample& s = log.samples[i];
    mean += s.specific_force;
    EXPECT_LT(s.velocity.norm(), 0.1);  // still bouncing by millimetres
    if (i + 20 >= last_at_zero) {
      EXPECT_NEAR(s.specific_force.z(), kGravity, 0.2) << i;
    }
  }
  mean /= n;
  EXPECT_NEAR(mean.x(), 0.0, 0.5);
  EXPECT_NEAR(mean.y(), 0.0, 0.5);
  EXPECT_NEAR(mean.z(), kGravity, 0.1);
}

// The README's check of the paper's eq. 12 on the converted samples: the lateral specific force
// is mostly centripetal.
TEST(TorcsLap, LateralSpecificForceFollowsCentripetalAcceleration) {
  const VehicleLog log = read_vehicle_log(kLapPath);
  std::vector<double> f_y, vx_r;
  for (const VehicleSample& s : log.samples) {
    if (s.t <= 0.0) continue;
    f_y.push_back(s.specific_force.y());
    vx_r.push_back(s.velocity.x() * s.angular_velocity.z());
  }
  EXPECT_GT(correlation(f_y, vx_r), 0.95);
}

// --- The conversion, against closed forms -------------------------------------------------

TorcsRecord at_rest(double roll, double pitch, double yaw) {
  TorcsRecord r;
  r.attitude = {roll, pitch, yaw};
  return r;
}

TEST(TorcsConversion, LevelAtRestIsOneGUp) {
  const VehicleSample s = to_vehicle_sample(at_rest(0, 0, 1.2));
  EXPECT_TRUE(s.specific_force.isApprox(Eigen::Vector3d(0, 0, kGravity)));
  EXPECT_TRUE(s.has_attitude);
  EXPECT_TRUE(s.has_angular_acceleration);
  EXPECT_DOUBLE_EQ(s.attitude.z(), 1.2);
}

// docs/design.md §2: nose up (pitch < 0) presses the driver into the seat back, f_x > 0; right side
// down (roll > 0) presses the driver to the right, f_y > 0.
TEST(TorcsConversion, TiltedAtRestFeelsGravityAlongTheBody) {
  const double a = 0.1;
  const VehicleSample nose_up = to_vehicle_sample(at_rest(0, -a, 0.3));
  EXPECT_NEAR(nose_up.specific_force.x(), kGravity * std::sin(a), 1e-12);
  EXPECT_NEAR(nose_up.specific_force.y(), 0.0, 1e-12);
  EXPECT_NEAR(nose_up.specific_force.z(), kGravity * std::cos(a), 1e-12);
  const VehicleSample right_down = to_vehicle_sample(at_rest(a, 0, -2.0));
  EXPECT_NEAR(right_down.specific_force.x(), 0.0, 1e-12);
  EXPECT_NEAR(right_down.specific_force.y(), kGravity * std::sin(a), 1e-12);
  EXPECT_NEAR(right_down.specific_force.z(), kGravity * std::cos(a), 1e-12);
}

// Driving straight up a grade at speed V, accelerating along the road at A: TORCS reports the
// heading-frame components; in the body the velocity is (V, 0, 0) and the specific force
// (A + g sin(grade), 0, g cos(grade)).
TEST(TorcsConversion, ClimbingAndAcceleratingAlongTheBody) {
  const double grade = 0.05, speed = 30.0, accel = 2.0;
  TorcsRecord r = at_rest(0, -grade, 0.7);
  r.velocity = {speed * std::cos(grade), 0, speed * std::sin(grade)};
  r.acceleration = {accel * std::cos(grade), 0, accel * std::sin(grade)};
  const VehicleSample s = to_vehicle_sample(r);
  EXPECT_TRUE(s.velocity.isApprox(Eigen::Vector3d(speed, 0, 0), 1e-12));
  EXPECT_NEAR(s.specific_force.x(), accel + kGravity * std::sin(grade), 1e-12);
  EXPECT_NEAR(s.specific_force.y(), 0.0, 1e-12);
  EXPECT_NEAR(s.specific_force.z(), kGravity * std::cos(grade), 1e-12);
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Body angular velocity and acceleration from the Euler rates, against the definition
// [omega]x = R^T dR/dt evaluated by finite differences of rotation matrices.
TEST(TorcsConversion, AngularVelocityAndAccelerationAreBodyRates) {
  const auto angles = [](double t) {
    return Eigen::Vector3d(0.3 * std::sin(1.1 * t), -0.2 * std::cos(0.7 * t),
                           2.0 * t + 0.5 * t * t);
  };
  const auto rates = [](double t) {
    return Eigen::Vector3d(0.33 * std::cos(1.1 * t), 0.14 * std::sin(0.7 * t), 2.0 + t);
  };
  const auto accelerations = [](double t) {
    return Eigen::Vector3d(-0.363 * std::sin(1.1 * t), 0.098 * std::cos(0.7 * t), 1.0);
  };
  const auto body_rate = [&](double t) {  // from rotation matrices only
    const double h = 1e-6;
    const Eigen::Matrix3d w = rotation(angles(t)).transpose() *
                              (rotation(angles(t + h)) - rotation(angles(t - h))) / (2 * h);
    return Eigen::Vector3d(w(2, 1), w(0, 2), w(1, 0));
  };
  for (const double t : {0.0, 0.4, 1.3, 2.9}) {
    TorcsRecord r = at_rest(angles(t).x(), angles(t).y(), angles(t).z());
    r.euler_rates = rates(t);
    r.euler_accelerations = accelerations(t);
    const VehicleSample s = to_vehicle_sample(r);
    EXPECT_TRUE(s.angular_velocity.isApprox(body_rate(t), 1e-7)) << t;
    const double h = 1e-4;
    const Eigen::Vector3d alpha = (body_rate(t + h) - body_rate(t - h)) / (2 * h);
    EXPECT_TRUE(s.angular_acceleration.isApprox(alpha, 1e-4)) << t << "\n"
                                                              << s.angular_acceleration << "\n"
                                                              << alpha;
  }
}

}  // namespace
}  // namespace mpcue
