#include "mpcue/platform/presets.hpp"

#include <numbers>
#include <stdexcept>

#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/workspace.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {

namespace {

constexpr double deg(double d) { return deg_to_rad(d); }

// Velocities and accelerations shared by both presets (docs/literature.md §7, generic Stewart
// hexapod, indicative): linear velocity 0.5-1 m/s, angular velocity 30-40 deg/s, linear
// acceleration 0.6-1 g, angular acceleration 200-300 deg/s^2.
constexpr double kLinearVelocity = 0.7;              // m/s (x, y)
constexpr double kHeaveVelocity = 0.6;               // m/s (z)
constexpr double kAngularVelocity = deg(30.0);       // rad/s
constexpr double kLinearAcceleration = 6.0;          // m/s^2, about 0.61 g
constexpr double kAngularAcceleration = deg(300.0);  // rad/s^2

PlatformLimits make(const char* name, const std::array<double, kAxes>& min,
                    const std::array<double, kAxes>& max) {
  PlatformLimits limits;
  limits.name = name;
  for (int i = 0; i < kAxes; ++i) {
    const bool linear = i < 3;
    limits.axes[i].min_position = min[i];
    limits.axes[i].max_position = max[i];
    limits.axes[i].max_velocity =
        linear ? (i == 2 ? kHeaveVelocity : kLinearVelocity) : kAngularVelocity;
    limits.axes[i].max_acceleration = linear ? kLinearAcceleration : kAngularAcceleration;
  }
  validate(limits);
  return limits;
}

}  // namespace

PlatformLimits generic_mid_limits() {
  // Translations and yaw at the low end of the indicative hexapod ranges, the size of the DiM
  // hexapod stage. Roll and pitch at +-15 deg, below the indicative +-20-30 deg and the DiM's
  // single-axis +-17.6 deg: a Cartesian box must stay reachable with the other axes displaced,
  // which single-axis excursions are not.
  return make("generic-mid", {-0.25, -0.25, -0.20, -deg(15.0), -deg(15.0), -deg(20.0)},
              {0.25, 0.25, 0.20, deg(15.0), deg(15.0), deg(20.0)});
}

PlatformLimits dim_hexapod_limits() {
  // MATMPC examples/DiM.m single-axis excursions (docs/literature.md §7, [C/D]); heave and
  // pitch signs as in that code's frames.
  return make("dim-hexapod", {-0.260, -0.232, -0.236, -deg(17.6), -deg(20.1), -deg(19.1)},
              {0.257, 0.232, 0.211, deg(17.6), deg(17.8), deg(19.1)});
}

namespace {

// Actuator rates shared by both hexapods: a leg must move somewhat faster than the platform
// (combined surge at 0.7 m/s and yaw at 30 deg/s move a leg at up to about 0.75 m/s in these
// geometries) and accelerate at least as hard. The braking jerk lets a leg reach full braking in
// 25 ms.
ActuatorLimits actuator(double min_length, double max_length) {
  return {min_length, max_length, 0.8, 10.0, 400.0};
}

HexapodGeometry make_hexapod(const char* name, double base_radius,
                             const std::array<double, kLegs>& base_deg, double platform_radius,
                             const std::array<double, kLegs>& platform_deg, double head_height,
                             double min_length, double max_length, double neutral_length,
                             double park_heave) {
  HexapodGeometry g;
  g.name = name;
  std::array<double, kLegs> b{}, p{};
  for (int i = 0; i < kLegs; ++i) {
    b[i] = deg(base_deg[i]);
    p[i] = deg(platform_deg[i]);
  }
  g.base_joints = joints_on_circle(base_radius, b);
  g.platform_joints = joints_on_circle(platform_radius, p);
  g.motion_reference_point = Eigen::Vector3d(0.0, 0.0, head_height);
  g.actuators.fill(actuator(min_length, max_length));
  g.neutral_height = neutral_height_for_leg_length(g, 0, neutral_length);
  g.park = PoseVector::Zero();
  g.park[2] = park_heave;
  validate(g);
  return g;
}

}  // namespace

HexapodGeometry generic_hexapod_geometry() {
  // Chosen, not published: a conventional 6-6 hexapod about the size of a mid-size driving
  // simulator. Legs 1.1-1.5 m (+-0.2 m stroke about 1.3 m); park 0.22 m below neutral, 2 cm
  // above the bottom of the heave range.
  return make_hexapod("generic-hexapod", 1.0, {-10, 10, 110, 130, 230, 250}, 0.6,
                      {-50, 50, 70, 170, 190, 290}, 0.6, 1.1, 1.5, 1.3, -0.22);
}

HexapodGeometry dim_hexapod_geometry() {
  // MATMPC examples/DiM.m legs; the joint circles, angles and head height fitted (least squares
  // on relative errors) to the single-axis excursions of docs/literature.md §7. The fit lands
  // on crossed legs: the base joint at -7.2 deg goes to the platform joint at +17.7 deg.
  return make_hexapod("dim-hexapod", 1.444, {-7.2, 7.2, 112.8, 127.2, 232.8, 247.2}, 0.775,
                      {17.7, -17.7, 137.7, 102.3, 257.7, 222.3}, 0.547, 1.045, 1.375, 1.21, -0.22);
}

std::vector<std::string> hexapod_preset_names() { return {"generic-hexapod", "dim-hexapod"}; }

HexapodGeometry hexapod_preset(std::string_view name) {
  if (name == "generic-hexapod") return generic_hexapod_geometry();
  if (name == "dim-hexapod") return dim_hexapod_geometry();
  std::string known;
  for (const auto& n : hexapod_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown hexapod preset '" + std::string(name) +
                              "'; known hexapod presets: " + known);
}

PlatformLimits derived_cartesian_limits(const HexapodGeometry& geometry) {
  // Each face of the box reachable with the other axes at neutral, with a 10 % margin. Combined
  // corners can still need a leg beyond its stroke; the actuator envelope
  // (actuator_envelope.hpp) protects those.
  const WorkspaceRanges r = single_axis_ranges(HexapodKinematics(geometry));
  std::array<double, kAxes> min{}, max{};
  for (int i = 0; i < kAxes; ++i) {
    min[i] = 0.9 * r[i].min;
    max[i] = 0.9 * r[i].max;
  }
  return make(geometry.name.c_str(), min, max);
}

PlatformLimits generic_hexapod_limits() {
  return derived_cartesian_limits(generic_hexapod_geometry());
}

std::vector<std::string> platform_preset_names() { return {"generic-mid", "dim-hexapod"}; }

std::vector<std::string> all_platform_preset_names() {
  return {"generic-mid", "dim-hexapod", "generic-hexapod"};
}

PlatformLimits platform_preset(std::string_view name) {
  if (name == "generic-mid") return generic_mid_limits();
  if (name == "dim-hexapod") return dim_hexapod_limits();
  if (name == "generic-hexapod") return generic_hexapod_limits();
  std::string known;
  for (const auto& n : all_platform_preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown platform preset '" + std::string(name) +
                              "'; known presets: " + known);
}

}  // namespace mpcue
