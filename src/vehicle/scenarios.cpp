#include "mpcue/vehicle/scenarios.hpp"
#include "mpcue/signals/units.hpp"

#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace mpcue {

namespace {
constexpr double kDeg = deg_to_rad(1.0);
constexpr double kApexSpeed = 14.6;
constexpr double kExitSpeed = 16.0;

struct ScenarioSetup {
  Path path;
  SpeedProfile speed;
  double initial_speed = 0.0;
  std::function<double(double)> open_loop_steering;  // empty: follow the path
};

struct Scenario {
  ScenarioInfo info;
  std::function<ScenarioSetup(const SingleTrackModel&)> setup;
};

// Smooth 0 -> 1 ramp over [t0, t0 + duration].
double ramp(double t, double t0, double duration) {
  if (t <= t0) return 0.0;
  if (t >= t0 + duration) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / duration);
}

// Steady-state road-wheel angle for lateral acceleration ay at speed v (linear car).
double steer_for(const SingleTrackModel& m, double v, double ay) {
  return (m.parameters().wheelbase() + m.understeer_gradient() * v * v) * ay / (v * v);
}

// Lateral shift of `offset` m (left positive) over `length` m: two opposite arcs.
void add_lane_shift(std::vector<PathSegment>& segs, double length, double offset) {
  const double half_angle = 2.0 * std::atan2(std::abs(offset), length);  // each arc's angle
  const double radius = length / (2.0 * std::sin(half_angle));
  const double sign = offset >= 0.0 ? 1.0 : -1.0;
  segs.push_back(PathSegment::arc(radius, sign * half_angle));
  segs.push_back(PathSegment::arc(radius, -sign * half_angle));
}

ScenarioSetup double_s(const SingleTrackModel&) {
  // Entry straight, four 20 m arcs left/right/left/right, exit straight. The driver brakes
  // late into the first arc (lift-off, trail-braking rotation), carries the limit speed
  // through the direction changes (pendulum) and goes to full throttle on the exit of the
  // last arc (power oversteer with rear drive).
  const double r = 20.0;
  const double angle = 75.0 * kDeg;
  const double straight = 40.0;
  const double arc = r * angle;
  Path path({PathSegment::straight(straight), PathSegment::arc(r, angle),
             PathSegment::arc(r, -angle), PathSegment::arc(r, angle), PathSegment::arc(r, -angle),
             PathSegment::straight(80.0)});
  const double s0 = straight;
  // Trail-brake into arc 1; in each arc lift to the apex speed, then throttle out of it so
  // that the rear is loaded with drive force at the direction change; full power after arc 4.
  std::vector<std::pair<double, double>> v{{0.0, 24.0}, {s0 - 18.0, 24.0}};
  for (int i = 0; i < 4; ++i) {
    const double start = s0 + i * arc;
    v.push_back({start + 0.35 * arc, kApexSpeed});
    if (i < 3) v.push_back({start + arc, kExitSpeed});
  }
  v.push_back({s0 + 4.0 * arc + 60.0, 26.0});
  SpeedProfile speed(std::move(v));
  return {std::move(path), std::move(speed), 24.0, {}};
}

ScenarioSetup step_steer(const SingleTrackModel& m) {
  // ISO 7401 step: 80 km/h, road-wheel angle for 4 m/s^2 applied in 0.15 s at t = 1 s.
  const double v = 80.0 / 3.6;
  const double delta = steer_for(m, v, 4.0);
  return {Path({PathSegment::straight(400.0)}), SpeedProfile::constant(v), v,
          [delta](double t) { return delta * ramp(t, 1.0, 0.15); }};
}

ScenarioSetup sine_steer(const SingleTrackModel& m) {
  // Sinusoidal steering sweep at 80 km/h, 0.2 -> 2 Hz over 12 s, amplitude for 4 m/s^2 at low
  // frequency: the frequency response of the car's lateral and yaw motion in one run.
  const double v = 80.0 / 3.6;
  const double delta = steer_for(m, v, 4.0);
  return {Path({PathSegment::straight(400.0)}), SpeedProfile::constant(v), v, [delta](double t) {
            const double t0 = 1.0;
            const double t_sweep = 12.0;
            if (t <= t0 || t >= t0 + t_sweep) return 0.0;
            const double tau = t - t0;
            const double f0 = 0.2;
            const double f1 = 2.0;
            // Linear chirp: phase = 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)).
            const double phase =
                2.0 * std::numbers::pi * (f0 * tau + (f1 - f0) * tau * tau / (2.0 * t_sweep));
            const double fade = ramp(t, t0, 0.5) * (1.0 - ramp(t, t0 + t_sweep - 0.5, 0.5));
            return delta * fade * std::sin(phase);
          }};
}

ScenarioSetup braking(const SingleTrackModel&) {
  // Straight line at 30 m/s, full brake at s = 30 m (t = 1 s) to rest, then held.
  Path path({PathSegment::straight(300.0)});
  SpeedProfile speed({{0.0, 30.0}, {30.0, 30.0}, {31.0, 0.0}});
  return {std::move(path), std::move(speed), 30.0, {}};
}

ScenarioSetup slalom(const SingleTrackModel&) {
  // Cones every 18 m on a straight line; the path weaves 1 m either side of them. Each cone gap
  // is one arc from heading +phi to -phi (chord 18 m, sagitta 1 m).
  const double pitch = 18.0;
  const double sagitta = 1.0;
  const double half = 2.0 * std::atan2(sagitta, 0.5 * pitch);  // heading amplitude phi
  const double radius = 0.5 * pitch / std::sin(half);
  std::vector<PathSegment> segs{PathSegment::straight(17.0), PathSegment::arc(radius, half)};
  double sign = -1.0;
  for (int i = 0; i < 8; ++i, sign = -sign)
    segs.push_back(PathSegment::arc(radius, 2.0 * sign * half));
  segs.push_back(PathSegment::arc(radius, sign * half));
  segs.push_back(PathSegment::straight(100.0));
  const double v = 17.0;
  return {Path(std::move(segs)), SpeedProfile::constant(v), v, {}};
}

ScenarioSetup lane_change(const SingleTrackModel&) {
  // ISO 3888-1 double lane change layout: 15 m entry lane, 30 m shift of 3.5 m to the left,
  // 25 m side lane, 25 m shift back, exit lane; at 72 km/h.
  std::vector<PathSegment> segs{PathSegment::straight(35.0)};
  add_lane_shift(segs, 30.0, 3.5);
  segs.push_back(PathSegment::straight(25.0));
  add_lane_shift(segs, 25.0, -3.5);
  segs.push_back(PathSegment::straight(200.0));
  const double v = 20.0;
  return {Path(std::move(segs)), SpeedProfile::constant(v), v, {}};
}

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all{
      {{"double-s", "paper's manoeuvre: GT car at the limit through a double S of 20 m radius",
        10.0},
       double_s},
      {{"step-steer", "ISO 7401 step steer at 80 km/h to 4 m/s^2, 0.15 s ramp at t = 1 s", 8.0},
       step_steer},
      {{"sine-steer", "steering sweep 0.2 -> 2 Hz at 80 km/h, 4 m/s^2 amplitude, t = 1..13 s",
        15.0},
       sine_steer},
      {{"braking", "full braking in a straight line from 30 m/s to rest at t = 1 s", 8.0}, braking},
      {{"slalom", "slalom through cones every 18 m at 17 m/s, 1 m either side", 12.0}, slalom},
      {{"lane-change", "ISO 3888-1 double lane change (3.5 m) at 72 km/h", 8.0}, lane_change},
  };
  return all;
}

const Scenario& find(std::string_view name) {
  for (const Scenario& s : scenarios()) {
    if (s.info.name == name) return s;
  }
  std::string known;
  for (const Scenario& s : scenarios()) known += (known.empty() ? "" : ", ") + s.info.name;
  throw std::invalid_argument("unknown scenario '" + std::string(name) + "'; known: " + known);
}
}  // namespace

const std::vector<ScenarioInfo>& scenario_catalogue() {
  static const std::vector<ScenarioInfo> infos = [] {
    std::vector<ScenarioInfo> v;
    for (const Scenario& s : scenarios()) v.push_back(s.info);
    return v;
  }();
  return infos;
}

SimulationRecord simulate_scenario(std::string_view name, double sample_time_s) {
  const Scenario& scenario = find(name);
  if (!(sample_time_s > 0.0) || sample_time_s > scenario.info.duration_s) {
    throw std::invalid_argument("simulate_scenario: sample time must be in (0, duration]");
  }
  const SingleTrackModel model(gt_car());
  ScenarioSetup setup = scenario.setup(model);
  PathFollowingDriver driver(model, std::move(setup.path), std::move(setup.speed));
  if (setup.open_loop_steering) driver.set_open_loop_steering(setup.open_loop_steering);
  VehicleState initial;
  initial.vx = setup.initial_speed;
  return simulate(model, driver, initial, scenario.info.duration_s, sample_time_s);
}

std::vector<VehicleSample> run_scenario(std::string_view name, double sample_time_s) {
  return simulate_scenario(name, sample_time_s).samples;
}

}  // namespace mpcue
