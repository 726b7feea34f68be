#include "mpcue/report/bound_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "bound_json.hpp"
#include "mpcue/report/run_report.hpp"

namespace mpcue {
namespace detail {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// One part of the drive (a lap, or from the second lap on): its time span and, per target and
// channel, the RMSEs and the gap closed over it.
nlohmann::ordered_json part_object(const PartGaps& part, double sample_time) {
  nlohmann::ordered_json j;
  const Lap& s = part.span;
  j["start_s"] = static_cast<double>(s.first) * sample_time;
  j["end_s"] = static_cast<double>(s.end) * sample_time;
  j["samples"] = s.end - s.first;
  j["length_m"] = s.length;
  for (int t = 0; t < kBoundTargets; ++t) {
    nlohmann::ordered_json target;
    for (int c = 0; c < kBoundChannels; ++c) {
      const ChannelGap& g = part.gaps[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)];
      target[kChannelNames[static_cast<std::size_t>(c)]] = {
          {"bound_rmse", number(g.bound_rmse)},
          {"nothing_rmse", number(g.nothing_rmse)},
          {"run_rmse", number(g.run_rmse)},
          {"gap_closed", number(g.gap_closed)}};
    }
    j[std::string(to_string(static_cast<BoundTarget>(t)))] = target;
  }
  return j;
}

// A trade-off point's RMSE as the share of the channel's gap (nothing to its own bound) closed.
double trade_off_gap(const RunBound& b, int target, int channel, double rmse) {
  const ChannelBound& c =
      b.bound.channels[static_cast<std::size_t>(target)][static_cast<std::size_t>(channel)];
  const double gap = c.nothing_rmse - c.bound_rmse;
  return gap > 0.0 ? (c.nothing_rmse - rmse) / gap : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

nlohmann::ordered_json bound_object(const RunBound& b, bool with_run) {
  const BoundSettings& s = b.bound.settings;
  nlohmann::ordered_json j;
  j["what"] =
      "per channel, the least RMSE of the perceived platform signal against the target that any "
      "algorithm could reach inside the MPC's limits knowing the whole drive (docs/bound.md)";
  j["measured_in"] =
      "the MPC's linear perception model (small-angle tilt, one subsystem per channel); "
      "run_rmse is the run's platform motion measured in the same model";
  j["limit_margin"] = s.mpc.limit_margin;
  j["max_tilt_rate_rad_s"] = s.mpc.max_tilt_rate;
  j["vestibular_model"] = s.vestibular.name;
  j["regularisation"] = s.regularisation;
  j["tolerance"] = b.bound.tolerance_met();
  j["solve_time_s"] = b.bound.solve_seconds;
  j["jointly_reachable"] = false;
  j["not_jointly_reachable"] =
      "each channel's bound is its own optimum: omega_x and omega_y need other tilts than the "
      "f_y and f_x optima of the same subsystems, the linear model ignores that yaw turns world "
      "x into body y (and large tilts), and all optima together may exceed a hexapod's legs; "
      "joint_rmse is the force optima with the yaw optimum as one motion, measured through the "
      "evaluation's full kinematics";
  for (int t = 0; t < kBoundTargets; ++t) {
    nlohmann::ordered_json target;
    for (int c = 0; c < kBoundChannels; ++c) {
      const ChannelGap& g = b.gaps[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)];
      nlohmann::ordered_json ch;
      ch["bound_rmse"] = number(g.bound_rmse);
      ch["nothing_rmse"] = number(g.nothing_rmse);
      if (with_run) {
        ch["run_rmse"] = number(g.run_rmse);
        ch["gap_closed"] = number(g.gap_closed);
      }
      ch["joint_rmse"] = number(g.joint_rmse);
      target[kChannelNames[static_cast<std::size_t>(c)]] = ch;
    }
    j[std::string(to_string(static_cast<BoundTarget>(t)))] = target;
  }
  if (with_run && !b.laps.empty()) {
    nlohmann::ordered_json laps = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < b.laps.size(); ++i) {
      nlohmann::ordered_json lap;
      lap["lap"] = i + 1;
      lap["closed"] = b.laps[i].span.closed;
      lap.update(part_object(b.laps[i], s.sample_time));
      laps.push_back(lap);
    }
    j["laps"] = laps;
    if (b.from_second_lap) j["from_second_lap"] = part_object(*b.from_second_lap, s.sample_time);
  }
  if (!b.bound.tilt_trade_off[0].empty()) {
    nlohmann::ordered_json fronts;
    for (int force = 0; force < 2; ++force) {
      const int rate = tilt_rate_channel(force);
      nlohmann::ordered_json front = nlohmann::ordered_json::array();
      for (const TiltTradeOffPoint& p : b.bound.tilt_trade_off[static_cast<std::size_t>(force)]) {
        const double force_gap = trade_off_gap(b, 0, force, p.force_rmse);
        const double rate_gap = trade_off_gap(b, 1, rate, p.rate_rmse);
        front.push_back({{"weight", p.weight},
                         {"tracking_rmse", number(p.force_rmse)},
                         {"tracking_gap_closed", number(force_gap)},
                         {"fidelity_rmse", number(p.rate_rmse)},
                         {"fidelity_gap_closed", number(rate_gap)}});
      }
      fronts[std::string(kChannelNames[static_cast<std::size_t>(force)]) + "_" +
             kChannelNames[static_cast<std::size_t>(rate)]] = front;
    }
    j["tilt_trade_off"] = fronts;
  }
  if (b.bound.joint_ticks_outside_legs[0])
    j["joint_ticks_outside_legs"] = {{"tracking", *b.bound.joint_ticks_outside_legs[0]},
                                     {"fidelity", *b.bound.joint_ticks_outside_legs[1]}};
  return j;
}

}  // namespace detail

std::string bound_json(const RunBound& bound) {
  return detail::bound_object(bound, false).dump(2) + "\n";
}

void print_bound_table(std::ostream& os, const RunBound& b, bool with_run) {
  for (int t = 0; t < kBoundTargets; ++t) {
    os << fmt::format("  {:<9} {:>10} {:>10} {:>10}", to_string(static_cast<BoundTarget>(t)),
                      "nothing", "bound", "joint");
    if (with_run) os << fmt::format(" {:>10} {:>11}", "run", "gap closed");
    os << "\n";
    for (int c = 0; c < kBoundChannels; ++c) {
      const ChannelGap& g = b.gaps[static_cast<std::size_t>(t)][static_cast<std::size_t>(c)];
      os << fmt::format("  {:<9} {:>10.4f} {:>10.4f} {:>10.4f}",
                        kChannelNames[static_cast<std::size_t>(c)], g.nothing_rmse, g.bound_rmse,
                        g.joint_rmse);
      if (with_run)
        os << fmt::format(
            " {:>10.4f} {:>11}", g.run_rmse,
            std::isfinite(g.gap_closed) ? fmt::format("{:.3f}", g.gap_closed) : std::string("-"));
      os << "\n";
    }
  }
  for (int force = 0; force < 2 && !b.bound.tilt_trade_off[0].empty(); ++force) {
    const int rate = tilt_rate_channel(force);
    os << fmt::format("  tilt trade-off, {} tracking against {} fidelity (gap closed):",
                      kChannelNames[static_cast<std::size_t>(force)],
                      kChannelNames[static_cast<std::size_t>(rate)]);
    for (const TiltTradeOffPoint& p : b.bound.tilt_trade_off[static_cast<std::size_t>(force)])
      os << fmt::format(" {:g}: {:.2f}/{:.2f}", p.weight,
                        detail::trade_off_gap(b, 0, force, p.force_rmse),
                        detail::trade_off_gap(b, 1, rate, p.rate_rmse));
    os << "\n";
  }
  if (with_run && b.from_second_lap) {
    const PartGaps& p = *b.from_second_lap;
    os << fmt::format("  {} laps; gap closed from lap 2 ({:.1f} s on), tracking:", b.laps.size(),
                      static_cast<double>(p.span.first) * b.bound.settings.sample_time);
    for (int c = 0; c < kBoundChannels; ++c) {
      const double g = p.gaps[0][static_cast<std::size_t>(c)].gap_closed;
      os << fmt::format(" {} {}", kChannelNames[static_cast<std::size_t>(c)],
                        std::isfinite(g) ? fmt::format("{:.3f}", g) : std::string("-"));
    }
    os << "\n";
  }
}

}  // namespace mpcue
