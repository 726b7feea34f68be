#include "mpcue/config/platform_file.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "mpcue/config/configuration.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {
namespace {

constexpr const char* kFields[] = {"min_position", "max_position", "max_velocity",
                                   "max_acceleration"};
constexpr const char* kActuatorFields[] = {"min_length", "max_length", "max_velocity",
                                           "max_acceleration", "max_jerk"};
constexpr const char* kHexapodKeys[] = {"neutral_height",
                                        "neutral_leg_length",
                                        "motion_reference_point",
                                        "park",
                                        "base_joints",
                                        "platform_joints",
                                        "base_radius",
                                        "base_angles_deg",
                                        "platform_radius",
                                        "platform_angles_deg",
                                        "actuator"};

double* field(AxisLimits& a, int i) {
  double* f[] = {&a.min_position, &a.max_position, &a.max_velocity, &a.max_acceleration};
  return f[i];
}

double* field(ActuatorLimits& a, int i) {
  double* f[] = {&a.min_length, &a.max_length, &a.max_velocity, &a.max_acceleration, &a.max_jerk};
  return f[i];
}

template <typename List>
bool listed(const List& list, const std::string& k) {
  return std::find(std::begin(list), std::end(list), k) != std::end(list);
}

// Reads `n` finite numbers from an array node (integers accepted).
std::vector<double> numbers(const toml::node* node, std::size_t n, const std::string& where) {
  const toml::array* a = node ? node->as_array() : nullptr;
  if (!a || a->size() != n)
    throw ConfigError(fmt::format("{} must be an array of {} numbers", where, n));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    const auto v = e.value<double>();
    if (!v || !std::isfinite(*v))
      throw ConfigError(fmt::format("{} must be an array of {} finite numbers", where, n));
    out.push_back(*v);
  }
  return out;
}

double number(const toml::node* node, const std::string& where) {
  const auto v = node ? node->value<double>() : std::nullopt;
  if (!v || !std::isfinite(*v)) throw ConfigError(fmt::format("{} must be a finite number", where));
  return *v;
}

std::array<Eigen::Vector3d, kLegs> joints(const toml::table& h, const std::string& file,
                                          const std::string& which) {
  const std::string explicit_key = which + "_joints";
  const std::string radius_key = which + "_radius";
  const std::string angles_key = which + "_angles_deg";
  if (h.contains(explicit_key)) {
    if (h.contains(radius_key) || h.contains(angles_key))
      throw ConfigError(fmt::format("{}: give hexapod.{} or hexapod.{} with hexapod.{}, not both",
                                    file, explicit_key, radius_key, angles_key));
    const toml::array* a = h[explicit_key].as_array();
    if (!a || a->size() != kLegs)
      throw ConfigError(
          fmt::format("{}: hexapod.{} must be 6 [x, y, z] points (m)", file, explicit_key));
    std::array<Eigen::Vector3d, kLegs> out{};
    for (int i = 0; i < kLegs; ++i) {
      const auto p = numbers(a->get(static_cast<std::size_t>(i)), 3,
                             fmt::format("{}: hexapod.{}[{}]", file, explicit_key, i));
      out[i] = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    return out;
  }
  if (!h.contains(radius_key) || !h.contains(angles_key))
    throw ConfigError(fmt::format("{}: hexapod needs {} or both {} and {}", file, explicit_key,
                                  radius_key, angles_key));
  const double r = number(h.get(radius_key), fmt::format("{}: hexapod.{}", file, radius_key));
  const auto deg =
      numbers(h.get(angles_key), kLegs, fmt::format("{}: hexapod.{}", file, angles_key));
  std::array<double, kLegs> rad{};
  for (int i = 0; i < kLegs; ++i) rad[i] = deg_to_rad(deg[i]);
  return joints_on_circle(r, rad);
}

HexapodGeometry read_hexapod(const toml::table& h, const std::string& file,
                             const std::string& name) {
  for (const auto& [key, node] : h)
    if (!listed(kHexapodKeys, std::string(key.str())))
      throw ConfigError(fmt::format("{}: unknown key 'hexapod.{}'", file, key.str()));
  HexapodGeometry g;
  g.name = name;
  g.base_joints = joints(h, file, "base");
  g.platform_joints = joints(h, file, "platform");
  if (h.contains("motion_reference_point")) {
    const auto m = numbers(h.get("motion_reference_point"), 3,
                           fmt::format("{}: hexapod.motion_reference_point", file));
    g.motion_reference_point = Eigen::Vector3d(m[0], m[1], m[2]);
  }
  if (h.contains("park")) {
    const auto p = numbers(h.get("park"), 6, fmt::format("{}: hexapod.park", file));
    for (int k = 0; k < 6; ++k) g.park[k] = p[static_cast<std::size_t>(k)];
  }
  const toml::table* a = h["actuator"].as_table();
  if (!a) throw ConfigError(fmt::format("{}: missing table [hexapod.actuator]", file));
  for (const auto& [key, node] : *a)
    if (!listed(kActuatorFields, std::string(key.str())))
      throw ConfigError(fmt::format("{}: unknown key 'hexapod.actuator.{}'", file, key.str()));
  for (int f = 0; f < 5; ++f) {
    // One number for every leg, or six numbers, one per leg.
    const std::string where = fmt::format("{}: hexapod.actuator.{}", file, kActuatorFields[f]);
    const toml::node* node = a->get(kActuatorFields[f]);
    if (node && node->is_array()) {
      const auto v = numbers(node, kLegs, where);
      for (int i = 0; i < kLegs; ++i) *field(g.actuators[i], f) = v[static_cast<std::size_t>(i)];
    } else {
      const double v = number(node, where);
      for (int i = 0; i < kLegs; ++i) *field(g.actuators[i], f) = v;
    }
  }
  const bool height = h.contains("neutral_height"), leg = h.contains("neutral_leg_length");
  if (height == leg)
    throw ConfigError(
        fmt::format("{}: hexapod needs exactly one of neutral_height, neutral_leg_length", file));
  try {
    g.neutral_height =
        height ? number(h.get("neutral_height"), fmt::format("{}: hexapod.neutral_height", file))
               : neutral_height_for_leg_length(
                     g, 0,
                     number(h.get("neutral_leg_length"),
                            fmt::format("{}: hexapod.neutral_leg_length", file)));
    validate(g);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", file, e.what()));
  }
  return g;
}

}  // namespace

PlatformDescription resolve_platform_description(const std::string& preset_or_file) {
  const std::vector<std::string> presets = all_platform_preset_names();
  if (std::find(presets.begin(), presets.end(), preset_or_file) != presets.end()) {
    PlatformDescription d{platform_preset(preset_or_file), std::nullopt};
    const auto hexapods = hexapod_preset_names();
    if (std::find(hexapods.begin(), hexapods.end(), preset_or_file) != hexapods.end())
      d.hexapod = hexapod_preset(preset_or_file);
    return d;
  }
  if (!std::filesystem::is_regular_file(preset_or_file))
    throw ConfigError(fmt::format("platform '{}' is neither a preset ({}) nor a readable file",
                                  preset_or_file, fmt::join(presets, ", ")));
  toml::table doc;
  try {
    doc = toml::parse_file(preset_or_file);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", preset_or_file, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  PlatformDescription d;
  PlatformLimits& limits = d.limits;
  limits.name = doc["name"].value_or(std::filesystem::path(preset_or_file).stem().string());
  for (const auto& [key, node] : doc) {
    const std::string k(key.str());
    if (k == "name" || k == "hexapod") continue;
    if (std::find(kAxisNames.begin(), kAxisNames.end(), k) == kAxisNames.end())
      throw ConfigError(
          fmt::format("{}: unknown key '{}' (expected name, x, y, z, roll, pitch, yaw, hexapod)",
                      preset_or_file, k));
  }
  if (const toml::table* h = doc["hexapod"].as_table())
    d.hexapod = read_hexapod(*h, preset_or_file, limits.name);
  else if (doc.contains("hexapod"))
    throw ConfigError(fmt::format("{}: 'hexapod' must be a table", preset_or_file));
  bool any_axis = false;
  for (const char* axis_name : kAxisNames) any_axis = any_axis || doc.contains(axis_name);
  if (!any_axis && d.hexapod) {
    try {
      d.limits = derived_cartesian_limits(*d.hexapod);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(fmt::format("{}: {}", preset_or_file, e.what()));
    }
    return d;
  }
  for (int axis = 0; axis < kAxes; ++axis) {
    const char* axis_name = kAxisNames[static_cast<std::size_t>(axis)];
    const toml::table* t = doc[axis_name].as_table();
    if (!t) throw ConfigError(fmt::format("{}: missing table [{}]", preset_or_file, axis_name));
    for (const auto& [key, node] : *t) {
      const std::string k(key.str());
      if (std::find(std::begin(kFields), std::end(kFields), k) == std::end(kFields))
        throw ConfigError(fmt::format("{}: unknown key '{}.{}'", preset_or_file, axis_name, k));
    }
    for (int i = 0; i < 4; ++i) {
      const auto v = (*t)[kFields[i]].value<double>();
      if (!v || !std::isfinite(*v))
        throw ConfigError(fmt::format("{}: '{}.{}' must be a finite number", preset_or_file,
                                      axis_name, kFields[i]));
      *field(limits.axes[static_cast<std::size_t>(axis)], i) = *v;
    }
  }
  try {
    validate(limits);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", preset_or_file, e.what()));
  }
  return d;
}

PlatformLimits resolve_platform(const std::string& preset_or_file) {
  return resolve_platform_description(preset_or_file).limits;
}

std::string platform_to_toml(const PlatformLimits& limits) {
  return platform_to_toml(PlatformDescription{limits, std::nullopt});
}

std::string platform_to_toml(const PlatformDescription& platform) {
  const PlatformLimits& limits = platform.limits;
  std::string out = fmt::format(
      "# Platform limits, SI: m, m/s, m/s^2 for x, y, z; rad, rad/s, rad/s^2 for roll, pitch, "
      "yaw.\n"
      "name = \"{}\"\n",
      limits.name);
  for (int axis = 0; axis < kAxes; ++axis) {
    AxisLimits a = limits.axes[static_cast<std::size_t>(axis)];
    out += fmt::format("\n[{}]\n", kAxisNames[static_cast<std::size_t>(axis)]);
    for (int i = 0; i < 4; ++i) out += fmt::format("{} = {:.17g}\n", kFields[i], *field(a, i));
  }
  if (!platform.hexapod) return out;
  const HexapodGeometry& g = *platform.hexapod;
  const auto point = [](const Eigen::Vector3d& p) {
    return fmt::format("[{}, {}, {}]", p.x(), p.y(), p.z());
  };
  out +=
      "\n# Hexapod (docs/platform.md): base frame at the base joints' centre, platform frame at "
      "the\n# platform joints' centre (x forward, y left, z up), m; leg i joins base_joints[i] to "
      "platform_joints[i].\n[hexapod]\n";
  out += fmt::format("neutral_height = {}\n", g.neutral_height);
  out += fmt::format("motion_reference_point = {}  # the driver's head, platform frame\n",
                     point(g.motion_reference_point));
  out += fmt::format("park = [{}]  # x y z (m) roll pitch yaw (rad), from neutral\n",
                     fmt::join(g.park.data(), g.park.data() + 6, ", "));
  std::vector<std::string> b, p;
  for (int i = 0; i < kLegs; ++i) {
    b.push_back(point(g.base_joints[i]));
    p.push_back(point(g.platform_joints[i]));
  }
  out += fmt::format("base_joints = [\n  {},\n]\n", fmt::join(b, ",\n  "));
  out += fmt::format("platform_joints = [\n  {},\n]\n", fmt::join(p, ",\n  "));
  out += "\n[hexapod.actuator]  # one number for all legs, or six\n";
  for (int f = 0; f < 5; ++f) {
    std::vector<double> v;
    for (int i = 0; i < kLegs; ++i) {
      ActuatorLimits a = g.actuators[i];
      v.push_back(*field(a, f));
    }
    const bool same = std::all_of(v.begin(), v.end(), [&](double x) { return x == v[0]; });
    out += same ? fmt::format("{} = {}\n", kActuatorFields[f], v[0])
                : fmt::format("{} = [{}]\n", kActuatorFields[f], fmt::join(v, ", "));
  }
  return out;
}

}  // namespace mpcue
