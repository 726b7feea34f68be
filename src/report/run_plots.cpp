// Plots in the style of the paper's Figs. 5-7: vehicle and platform lateral and yaw signals,
// platform lateral and yaw displacement; one line per run when several runs are compared.
#include <fmt/format.h>

#include "mpcue/report/plot.hpp"
#include "mpcue/report/run_report.hpp"
#include "mpcue/signals/units.hpp"

namespace mpcue {
namespace {

constexpr double kRadToDeg = rad_to_deg(1.0);

const Rgb kRunColours[] = {{214, 39, 40},   {31, 119, 180}, {44, 160, 44},
                           {148, 103, 189}, {255, 127, 14}, {23, 190, 207}};
const Rgb kGrey{110, 110, 110};
const Rgb kBlack{20, 20, 20};

std::string run_label(const RunResult& r) {
  return fmt::format("{} {}", r.settings.algorithm,
                     to_string(r.settings.config.preprocessing.mode));
}

PlotSeries line(const RunResult& run, std::string label, Rgb colour, bool dashed, auto&& get) {
  PlotSeries s;
  s.label = std::move(label);
  s.colour = colour;
  s.dashed = dashed;
  s.x.reserve(run.ticks.size());
  s.y.reserve(run.ticks.size());
  for (const TickRecord& t : run.ticks) {
    s.x.push_back(t.input.t);
    s.y.push_back(get(t));
  }
  return s;
}

}  // namespace

void write_comparison_plots(const std::vector<const RunResult*>& runs,
                            const std::filesystem::path& dir, const std::string& prefix) {
  if (runs.empty()) return;
  const RunResult& first = *runs.front();
  const std::string drive = first.drive_name;

  // Fig. 5: lateral dynamics.
  Figure lateral;
  lateral.title = fmt::format("Lateral dynamics: {}", drive);
  PlotPanel vehicle_lat{
      "(a) Vehicle lateral dynamics (eq. 12: a_y = v_y' + v_x r)", "t [s]", "[m/s^2]", {}};
  vehicle_lat.series.push_back(line(first, "a_y", kBlack, false, [](const TickRecord& t) {
    return t.chain.vehicle.specific_force.y();
  }));
  vehicle_lat.series.push_back(
      line(first, "v_x r (centrifugal)", kGrey, true,
           [](const TickRecord& t) { return t.side_slip.centrifugal_acceleration; }));
  vehicle_lat.series.push_back(
      line(first, "v_y' (direct lateral)", kRunColours[0], false,
           [](const TickRecord& t) { return t.side_slip.direct_lateral_acceleration; }));
  lateral.panels.push_back(std::move(vehicle_lat));
  PlotPanel platform_lat{
      "(b) Platform lateral specific force at the head", "t [s]", "f_y [m/s^2]", {}};
  platform_lat.series.push_back(line(first, "vehicle v_y'", kGrey, true, [](const TickRecord& t) {
    return t.side_slip.direct_lateral_acceleration;
  }));
  for (std::size_t i = 0; i < runs.size(); ++i)
    platform_lat.series.push_back(
        line(*runs[i], "platform f_y, " + run_label(*runs[i]), kRunColours[(i + 1) % 6], false,
             [](const TickRecord& t) { return t.platform_at_head.specific_force.y(); }));
  lateral.panels.push_back(std::move(platform_lat));
  PlotPanel perceived_lat{"(c) Perceived f_y: platform vs pre-processed reference",
                          "t [s]",
                          "perceived f_y [m/s^2]",
                          {}};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    perceived_lat.series.push_back(
        line(*runs[i], "reference, " + run_label(*runs[i]), kRunColours[(i + 1) % 6], true,
             [](const TickRecord& t) { return t.perceived_reference.specific_force.y(); }));
    perceived_lat.series.push_back(
        line(*runs[i], "platform, " + run_label(*runs[i]), kRunColours[(i + 1) % 6], false,
             [](const TickRecord& t) { return t.perceived_platform.specific_force.y(); }));
  }
  lateral.panels.push_back(std::move(perceived_lat));
  write_png(lateral, dir / (prefix + "lateral.png"));

  // Fig. 6: yaw dynamics.
  Figure yaw;
  yaw.title = fmt::format("Yaw dynamics: {}", drive);
  PlotPanel vehicle_yaw{
      "(a) Vehicle yaw dynamics (eq. 13: r = nu' - beta')", "t [s]", "[deg/s]", {}};
  vehicle_yaw.series.push_back(line(first, "yaw rate r", kBlack, false, [](const TickRecord& t) {
    return kRadToDeg * t.chain.vehicle.angular_velocity.z();
  }));
  vehicle_yaw.series.push_back(line(first, "course rate nu'", kGrey, true, [](const TickRecord& t) {
    return kRadToDeg * t.side_slip.course_rate;
  }));
  vehicle_yaw.series.push_back(
      line(first, "side-slip rate beta'", kRunColours[0], false,
           [](const TickRecord& t) { return kRadToDeg * t.side_slip.side_slip_rate; }));
  yaw.panels.push_back(std::move(vehicle_yaw));
  PlotPanel platform_yaw{"(b) Platform yaw rate", "t [s]", "omega_z [deg/s]", {}};
  for (std::size_t i = 0; i < runs.size(); ++i)
    platform_yaw.series.push_back(line(
        *runs[i], "platform, " + run_label(*runs[i]), kRunColours[(i + 1) % 6], false,
        [](const TickRecord& t) { return kRadToDeg * t.platform_at_head.angular_velocity.z(); }));
  yaw.panels.push_back(std::move(platform_yaw));
  PlotPanel beta{"(c) Vehicle side-slip angle", "t [s]", "beta [deg]", {}};
  beta.series.push_back(line(first, "beta", kRunColours[0], false, [](const TickRecord& t) {
    return kRadToDeg * t.side_slip.side_slip_angle;
  }));
  yaw.panels.push_back(std::move(beta));
  write_png(yaw, dir / (prefix + "yaw.png"));

  // Fig. 7: platform displacement.
  Figure displacement;
  displacement.title =
      fmt::format("Platform displacement: {} (limits: {})", drive, first.settings.platform.name);
  PlotPanel sway{"(a) Platform lateral displacement", "t [s]", "y [m]", {}};
  PlotPanel yaw_angle{"(b) Platform yaw displacement", "t [s]", "yaw [deg]", {}};
  PlotPanel roll{"(c) Platform roll (tilt coordination)", "t [s]", "roll [deg]", {}};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Rgb c = kRunColours[(i + 1) % 6];
    sway.series.push_back(line(*runs[i], run_label(*runs[i]), c, false, [](const TickRecord& t) {
      return t.platform[Axis::kSway].position;
    }));
    yaw_angle.series.push_back(
        line(*runs[i], run_label(*runs[i]), c, false,
             [](const TickRecord& t) { return kRadToDeg * t.platform[Axis::kYaw].position; }));
    roll.series.push_back(line(*runs[i], run_label(*runs[i]), c, false, [](const TickRecord& t) {
      return kRadToDeg * t.platform[Axis::kRoll].position;
    }));
  }
  displacement.panels = {std::move(sway), std::move(yaw_angle), std::move(roll)};
  write_png(displacement, dir / (prefix + "displacement.png"));
}

void write_leg_plot(const RunResult& run, const std::filesystem::path& path) {
  if (!run.settings.hexapod) return;
  const HexapodGeometry& g = *run.settings.hexapod;
  Figure f;
  f.title = fmt::format("Actuators: {} on {}, {}", run.drive_name, g.name, run_label(run));
  PlotPanel lengths{
      "Leg lengths after the actuator envelope (dashed: stroke)", "t [s]", "length [m]", {}};
  for (int i = 0; i < kLegs; ++i)
    lengths.series.push_back(line(run, fmt::format("leg {}", i + 1), kPalette[i], false,
                                  [i](const TickRecord& t) { return t.legs[i].length; }));
  for (double stroke : {g.actuators[0].min_length, g.actuators[0].max_length})
    lengths.series.push_back(
        line(run, "", kGrey, true, [stroke](const TickRecord&) { return stroke; }));
  PlotPanel limited{"Envelope interventions (1: some leg altered)", "t [s]", "limited", {}};
  limited.series.push_back(
      line(run, "actuator_limited", kRunColours[0], false,
           [](const TickRecord& t) { return t.actuator_limited ? 1.0 : 0.0; }));
  f.panels = {std::move(lengths), std::move(limited)};
  write_png(f, path);
}

}  // namespace mpcue
