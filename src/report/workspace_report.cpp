#include "mpcue/report/workspace_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "mpcue/logs/csv_table.hpp"
#include "mpcue/logs/file_io.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/platform/workspace.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {
namespace {

constexpr double kRadToDeg = rad_to_deg(1.0);

double shown(int axis, double v) { return axis < 3 ? v : v * kRadToDeg; }
const char* unit(int axis) { return axis < 3 ? "m" : "deg"; }

std::array<bool, kAxes> selection(std::initializer_list<Axis> axes) {
  std::array<bool, kAxes> s{};
  for (Axis a : axes) s[static_cast<int>(a)] = true;
  return s;
}

WorkspaceRanges box_of(const PlatformLimits& l) {
  WorkspaceRanges r{};
  for (int k = 0; k < kAxes; ++k) r[k] = {l.axes[k].min_position, l.axes[k].max_position};
  return r;
}

// The reachable region of (across, along) as its two boundary curves, in SI units (m, rad):
// columns ACROSS, ALONG_min, ALONG_max (drawn by mpcue.report with the Cartesian box).
void write_pair(const HexapodKinematics& h, Axis along, Axis across,
                const std::filesystem::path& path) {
  const PairBoundary p = pair_boundary(h, along, across, 201);
  const char* a = kAxisNames[static_cast<std::size_t>(along)];
  const char* b = kAxisNames[static_cast<std::size_t>(across)];
  CsvTable table({b, fmt::format("{}_min", a), fmt::format("{}_max", a)});
  for (std::size_t i = 0; i < p.across_values.size(); ++i)
    table.add_row({p.across_values[i], p.along_min[i], p.along_max[i]});
  write_csv(table, path);
}

}  // namespace

std::string write_workspace_report(const PlatformDescription& platform,
                                   const std::filesystem::path& dir,
                                   const std::vector<std::string>& combination) {
  if (!platform.hexapod)
    throw std::invalid_argument(
        fmt::format("platform '{}' has no hexapod geometry (hexapod presets: {})",
                    platform.limits.name, fmt::join(hexapod_preset_names(), ", ")));
  std::array<bool, kAxes> chosen{};
  for (const std::string& name : combination) {
    const auto it = std::find(kAxisNames.begin(), kAxisNames.end(), name);
    if (it == kAxisNames.end())
      throw std::invalid_argument(
          fmt::format("unknown axis '{}' (axes: {})", name, fmt::join(kAxisNames, ", ")));
    chosen[static_cast<std::size_t>(it - kAxisNames.begin())] = true;
  }
  const HexapodKinematics h(*platform.hexapod);
  const HexapodGeometry& g = h.geometry();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", dir.string(), ec.message()));

  const WorkspaceRanges single = single_axis_ranges(h);
  const double surge_pitch = box_scale(h, single, selection({Axis::kSurge, Axis::kPitch}), 21);
  const double sway_roll = box_scale(h, single, selection({Axis::kSway, Axis::kRoll}), 21);
  std::array<bool, kAxes> all{};
  all.fill(true);
  const double six = box_scale(h, single, all, 5);
  const double cartesian = box_scale(h, box_of(platform.limits), all, 5);

  std::string out = fmt::format(
      "workspace of '{}': legs {:.3f}-{:.3f} m, neutral {:.4f} m, park heave {:+.3f} m\n"
      "\nsingle-axis reachable ranges (the other axes at neutral):\n",
      g.name, g.actuators[0].min_length, g.actuators[0].max_length, h.neutral_lengths()[0],
      g.park[2]);
  nlohmann::ordered_json j;
  j["platform"] = g.name;
  for (int k = 0; k < kAxes; ++k) {
    out += fmt::format(
        "  {:<6}{:>+10.4f} {:<3} to {:>+9.4f} {:<3}   (Cartesian limits {:+.4f} to "
        "{:+.4f})\n",
        kAxisNames[k], shown(k, single[k].min), unit(k), shown(k, single[k].max), unit(k),
        shown(k, platform.limits.axes[k].min_position),
        shown(k, platform.limits.axes[k].max_position));
    j["single_axis"][kAxisNames[k]] = {single[k].min, single[k].max};
  }
  out += fmt::format(
      "\nlargest box reachable in combination, as a fraction of the single-axis ranges (all\n"
      "grid points and corners of the box reachable):\n"
      "  surge + pitch  {:.3f}\n  sway + roll    {:.3f}\n  all six axes   {:.3f}\n"
      "the Cartesian limits' box with all six axes at once: {:.3f} of it reachable\n",
      surge_pitch, sway_roll, six, cartesian);
  j["box_scale"] = {{"surge_pitch", surge_pitch},
                    {"sway_roll", sway_roll},
                    {"all", six},
                    {"cartesian_limits_all", cartesian}};
  if (!combination.empty()) {
    const int selected = static_cast<int>(std::count(chosen.begin(), chosen.end(), true));
    // The grid grows as points^axes: finer for few axes, 5 per axis beyond three.
    const double s = box_scale(h, single, chosen, selected <= 2 ? 21 : (selected == 3 ? 9 : 5));
    out += fmt::format("requested combination {}: {:.3f}\n",
                       fmt::format("{}", fmt::join(combination, " + ")), s);
    j["box_scale"]["combination"] = {{"axes", combination}, {"scale", s}};
    for (int k = 0; k < kAxes; ++k)
      if (chosen[k])
        out +=
            fmt::format("      {:<6}{:>+10.4f} {:<3} to {:>+9.4f} {}\n", kAxisNames[k],
                        shown(k, s * single[k].min), unit(k), shown(k, s * single[k].max), unit(k));
  }
  for (int k = 0; k < kAxes; ++k)
    j["cartesian_limits"][kAxisNames[k]] = {platform.limits.axes[k].min_position,
                                            platform.limits.axes[k].max_position};
  const std::filesystem::path sp = dir / "workspace_surge_pitch.csv";
  const std::filesystem::path sr = dir / "workspace_sway_roll.csv";
  write_pair(h, Axis::kSurge, Axis::kPitch, sp);
  write_pair(h, Axis::kSway, Axis::kRoll, sr);
  detail::write_file(dir / "workspace.json", j.dump(2) + "\n");
  out += fmt::format("\nwrote {}, {}, {}\n", (dir / "workspace.json").string(), sp.string(),
                     sr.string());
  return out;
}

}  // namespace mpcue
