#include "mpcue/config/configuration.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <toml++/toml.h>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>
#include <vector>

namespace mpcue {
namespace {

// std::vector<double>*: a list of times (an empty one is written commented out: not set).
using Target = std::variant<double*, std::string*, Eigen::Vector3d*, PreprocessingMode*, int*,
                            ReferencePrediction*, std::vector<double>*>;

struct Binding {
  std::string section;  // dotted table path
  std::string key;
  Target target;
  std::string comment;
  SettingRange range{};  // default: any finite value
};

using R = SettingRange;
constexpr double kInf = SettingRange::kInf;

// The ranges shared by many keys. Valid ranges refuse what cannot be meant (a negative limit, a
// cut-off above the Nyquist frequency 1/(2T)); plausible ranges warn about what runs but is
// almost certainly a mistake (weights of 1e12: ill-conditioned QPs, solver fallbacks).
const R kGain{.min = 0.0,
              .max = 10.0,
              .warn_max = 2.0,
              .warn_why = "more than doubles the vehicle's motion",
              .unit = ""};
const R kHighPassHz{.min = 0.0,
                    .min_open = true,
                    .zero_is_off = true,
                    .nyquist = 0.5,
                    .warn_max = 5.0,
                    .warn_why = "a high-pass this high removes nearly all of the motion",
                    .unit = "Hz"};
const R kLowPassHz{.min = 0.0,
                   .min_open = true,
                   .zero_is_off = true,
                   .nyquist = 0.5,
                   .warn_min = 0.2,
                   .warn_why = "a low-pass this low lags the cue by over 0.8 s",
                   .unit = "Hz"};
const R kCornerRadS{.min = 0.0,
                    .min_open = true,
                    .nyquist = std::numbers::pi,
                    .warn_min = 0.01,
                    .warn_max = 30.0,
                    .warn_why = "far from any washout corner in use",
                    .unit = "rad/s"};
const R kDamping{.min = 0.0,
                 .max = 10.0,
                 .min_open = true,
                 .warn_min = 0.1,
                 .warn_max = 3.0,
                 .warn_why = "barely damped or heavily over-damped",
                 .unit = ""};
const R kWeight{.min = 0.0,
                .max = 1e12,
                .warn_max = 1e4,
                .warn_why = "ill-conditioned QPs: expect solver fallbacks",
                .unit = ""};
const R kTiltRate{.min = 0.0,
                  .max = 1.0,
                  .min_open = true,
                  .warn_max = 0.1,
                  .warn_why =
                      "above the tilt-rate perception threshold (about 3 deg/s = "
                      "0.052 rad/s): the tilt is felt as rotation",
                  .unit = "rad/s"};

void bind_channel(std::vector<Binding>& b, const std::string& section, ChannelShaping& c,
                  const std::string& what) {
  b.push_back({section, "gain", &c.gain, "gain on " + what, kGain});
  b.push_back({section, "high_pass_hz", &c.high_pass_hz,
               "first-order high-pass cut-off, Hz (0 = off)", kHighPassHz});
  b.push_back({section, "low_pass_hz", &c.low_pass_hz, "first-order low-pass cut-off, Hz (0 = off)",
               kLowPassHz});
}

void bind_translation(std::vector<Binding>& b, const std::string& section,
                      WashoutParameters::Translation& t) {
  b.push_back({section, "gain", &t.gain, "gain on the reference specific force", kGain});
  b.push_back(
      {section, "omega_n", &t.omega_n, "second-order high-pass corner, rad/s", kCornerRadS});
  b.push_back({section, "zeta", &t.zeta, "second-order high-pass damping", kDamping});
  b.push_back({section, "omega_b", &t.omega_b,
               "first-order high-pass corner (third order in all), rad/s", kCornerRadS});
}

void bind_rotation(std::vector<Binding>& b, const std::string& section,
                   WashoutParameters::Rotation& r) {
  b.push_back({section, "gain", &r.gain, "gain on the reference angular rate", kGain});
  b.push_back(
      {section, "omega_n", &r.omega_n, "second-order high-pass corner, rad/s", kCornerRadS});
  b.push_back({section, "zeta", &r.zeta, "second-order high-pass damping", kDamping});
  b.push_back({section, "smoothing_time", &r.smoothing_time, "first-order smoothing of the rate, s",
               R{.min = 0.0,
                 .max = 10.0,
                 .min_open = true,
                 .warn_max = 0.5,
                 .warn_why = "smoothing this slow delays every rotation cue",
                 .unit = "s"}});
}

// The one table of every parameter: its TOML place, its storage, its meaning.
std::vector<Binding> bindings(RunConfiguration& c) {
  std::vector<Binding> b;
  b.push_back({"run", "sample_time", &c.sample_time, "control period, s",
               R{.min = 1e-4,
                 .max = 0.1,
                 .warn_min = 5e-4,
                 .warn_max = 0.05,
                 .warn_why = "control rates outside 20-2000 Hz: an offline run at 10 kHz takes "
                             "100x the ticks of 100 Hz, and below 20 Hz the cue is coarse",
                 .unit = "s"}});
  b.push_back({"input", "max_gap", &c.input.max_gap,
               "longest step between two time stamps of a log, s (a longer one is refused)",
               R{.min = 0.0,
                 .max = 60.0,
                 .min_open = true,
                 .warn_max = 10.0,
                 .warn_why = "a gap this long is interpolated into a drive that did not happen",
                 .unit = "s"}});

  InputLimits& in = c.input_limits;
  // A clamp must be > 0 (0 or less would swap its bounds); one below what cars do clips the
  // drive itself.
  const auto clamp_range = [](double max, double warn_min, std::string_view unit) {
    return R{.min = 0.0,
             .max = max,
             .min_open = true,
             .warn_min = warn_min,
             .warn_why = "clips ordinary driving",
             .unit = unit};
  };
  const auto slew_range = [](double max, double warn_min, std::string_view unit) {
    return R{.min = 0.0,
             .max = max,
             .min_open = true,
             .zero_is_off = true,
             .warn_min = warn_min,
             .warn_why = "slows real transients",
             .unit = unit};
  };
  b.push_back({"input_limits", "max_specific_force_xy", &in.max_specific_force_xy,
               "|f_x|, |f_y| clamp, m/s^2", clamp_range(1000.0, 10.0, "m/s^2")});
  b.push_back({"input_limits", "max_specific_force_z", &in.max_specific_force_z,
               "|f_z - g| clamp, m/s^2", clamp_range(1000.0, 5.0, "m/s^2")});
  b.push_back({"input_limits", "max_angular_velocity", &in.max_angular_velocity, "per axis, rad/s",
               clamp_range(100.0, 0.5, "rad/s")});
  b.push_back({"input_limits", "max_speed", &in.max_speed, "per axis of body velocity, m/s",
               clamp_range(1000.0, 20.0, "m/s")});
  b.push_back({"input_limits", "max_angular_acceleration", &in.max_angular_acceleration,
               "per axis, rad/s^2", clamp_range(1e4, 5.0, "rad/s^2")});
  b.push_back({"input_limits", "max_jerk", &in.max_jerk,
               "slew limit on specific force, m/s^3 (0 = off)", slew_range(1e6, 50.0, "m/s^3")});
  b.push_back({"input_limits", "max_angular_acceleration_rate", &in.max_angular_acceleration_rate,
               "slew limit on angular velocity, rad/s^2 (0 = off)",
               slew_range(1e5, 5.0, "rad/s^2")});

  PreprocessingParameters& p = c.preprocessing;
  b.push_back({"preprocessing", "mode", &p.mode,
               "\"baseline\" or \"side-slip\" (Table 1), or \"vehicle\" (unscaled; "
               "--preprocess overrides)"});
  const R fade_speed{.min = 0.0, .max = 100.0, .unit = "m/s"};
  b.push_back({"preprocessing", "fade_speed_low", &p.fade_speed_low,
               "below this planar speed the side-slip path is off (classical path), m/s",
               fade_speed});
  b.push_back({"preprocessing", "fade_speed_high", &p.fade_speed_high,
               "above it fully on (above fade_speed_low), m/s", fade_speed});
  b.push_back({"preprocessing", "direct_lateral_gain", &p.k_direct_lateral,
               "k_vy (Table 1: 0.5), side-slip only", kGain});
  b.push_back({"preprocessing", "side_slip_rate_gain", &p.k_side_slip_rate,
               "k_beta (Table 1: 1), side-slip only", kGain});
  b.push_back({"preprocessing", "side_slip_washout_time", &p.side_slip_washout_time,
               "washout of v_y' and beta': a sustained one decays with this, s",
               R{.min = PreprocessingParameters::kSideSlipWashoutTimeMin,
                 .max = PreprocessingParameters::kSideSlipWashoutTimeMax,
                 .unit = "s"}});
  b.push_back({"preprocessing", "max_direct_lateral_acceleration",
               &p.max_direct_lateral_acceleration, "bound of the cued v_y', m/s^2",
               R{.min = 0.0,
                 .max = PreprocessingParameters::kMaxDirectLateralAccelerationLimit,
                 .min_open = true,
                 .unit = "m/s^2"}});
  b.push_back({"preprocessing", "max_side_slip_rate", &p.max_side_slip_rate,
               "bound of the cued beta', rad/s",
               R{.min = 0.0,
                 .max = PreprocessingParameters::kMaxSideSlipRateLimit,
                 .min_open = true,
                 .unit = "rad/s"}});
  b.push_back({"preprocessing", "side_slip_fade_angle_low", &p.side_slip_fade_angle_low,
               "implied side-slip angle where the side-slip terms start to fade, rad",
               R{.min = 0.0,
                 .max = PreprocessingParameters::kSideSlipFadeAngleLimit,
                 .min_open = true,
                 .unit = "rad"}});
  b.push_back({"preprocessing", "side_slip_fade_angle_high", &p.side_slip_fade_angle_high,
               "implied side-slip angle beyond which they are off, rad (above the low angle)",
               R{.min = 0.0,
                 .max = PreprocessingParameters::kSideSlipFadeAngleLimit,
                 .min_open = true,
                 .unit = "rad"}});
  bind_channel(b, "preprocessing.lateral", p.lateral, "a_y (baseline; Table 1: 0.5, HP 0.5 Hz)");
  bind_channel(b, "preprocessing.yaw_rate", p.yaw_rate,
               "yaw rate (baseline; Table 1: 1, HP 0.5 Hz)");
  bind_channel(b, "preprocessing.centrifugal", p.centrifugal,
               "v_x r (side-slip; Table 1: 0.5, HP 0.5 Hz)");
  bind_channel(b, "preprocessing.course_rate", p.course_rate,
               "course rate (side-slip; Table 1: 1, HP 0.5 Hz)");
  bind_channel(b, "preprocessing.longitudinal", p.longitudinal, "f_x");
  bind_channel(b, "preprocessing.vertical", p.vertical, "f_z - g");
  bind_channel(b, "preprocessing.roll_rate", p.roll_rate, "roll rate");
  bind_channel(b, "preprocessing.pitch_rate", p.pitch_rate, "pitch rate");

  WashoutParameters& w = c.washout;
  bind_translation(b, "washout.surge", w.surge);
  bind_translation(b, "washout.sway", w.sway);
  bind_translation(b, "washout.heave", w.heave);
  bind_rotation(b, "washout.roll", w.roll);
  bind_rotation(b, "washout.pitch", w.pitch);
  bind_rotation(b, "washout.yaw", w.yaw);
  b.push_back({"washout.tilt", "longitudinal_gain", &w.tilt.longitudinal_gain,
               "gain on the sustained f_x (pitch)", kGain});
  b.push_back({"washout.tilt", "lateral_gain", &w.tilt.lateral_gain,
               "gain on the sustained f_y (roll)", kGain});
  b.push_back({"washout.tilt", "omega_n", &w.tilt.omega_n, "second-order low-pass corner, rad/s",
               kCornerRadS});
  b.push_back({"washout.tilt", "zeta", &w.tilt.zeta, "second-order low-pass damping", kDamping});
  b.push_back({"washout.tilt", "max_angle", &w.tilt.max_angle, "rad",
               R{.min = 0.0,
                 .max = 1.5,
                 .min_open = true,
                 .max_open = true,
                 .warn_max = 0.35,
                 .warn_why = "beyond 20 deg the tilt no longer passes for acceleration",
                 .unit = "rad"}});
  b.push_back({"washout.tilt", "max_rate", &w.tilt.max_rate,
               "roll and pitch rate limit, tilt plus rotational channel, rad/s (3 deg/s, as "
               "mpc.max_tilt_rate)",
               kTiltRate});
  b.push_back({"washout.tilt", "max_acceleration", &w.tilt.max_acceleration,
               "roll and pitch angular acceleration limit, rad/s^2",
               R{.min = 0.0, .max = 100.0, .min_open = true, .unit = "rad/s^2"}});

  MpcParameters& m = c.mpc;
  b.push_back({"mpc", "horizon_time", &m.horizon_time,
               "prediction horizon with uniform stages, s (the same at any control rate; a file "
               "that sets it without block_times gets uniform stages)",
               R{.min = 0.0,
                 .max = 10.0,
                 .min_open = true,
                 .warn_min = 0.3,
                 .warn_max = 3.0,
                 .warn_why = "the washout's 1 s works; shorter is timid near the limits, longer "
                             "costs per tick",
                 .unit = "s"}});
  b.push_back({"mpc", "block_time", &m.block_time,
               "move blocking: inputs held this long per QP stage, s (rounded to whole control "
               "periods; 0 = none)",
               R{.min = 0.0,
                 .max = 5.0,
                 .warn_max = 0.2,
                 .warn_why = "coarse stages track fast cues poorly",
                 .unit = "s"}});
  b.push_back({"mpc", "block_times", &m.block_times,
               "non-uniform move blocking: each QP stage's length, s, short first (rounded to "
               "whole control periods; replaces horizon_time and block_time, the horizon is the "
               "sum; a file that sets either of those and not this gets uniform stages)",
               R{.min = 0.0,
                 .max = 10.0,
                 .min_open = true,
                 .warn_max = 1.0,
                 .warn_why = "a stage this long hides the motion inside it",
                 .unit = "s"}});
  b.push_back({"mpc", "prediction", &m.prediction,
               "reference over the horizon: \"hold\", \"decay\", \"vehicle\", \"track\" (lap "
               "memory), \"linear\" (the linear guess, no memory) or \"oracle\" (offline upper "
               "bound)"});
  b.push_back({"mpc", "live_guess", &m.live_guess,
               "\"track\" prediction's guess where the lap memory has nothing: \"linear\" (fitted "
               "on the corpus) or \"decay\""});
  b.push_back({"mpc", "decay_time", &m.decay_time, "time constant of the \"decay\" prediction, s",
               R{.min = 0.0, .max = 100.0, .min_open = true, .warn_min = 0.02, .unit = "s"}});
  b.push_back({"mpc", "oracle_foresight", &m.oracle_foresight,
               "\"oracle\" prediction: seconds ahead it knows the true future, beyond which "
               "that decays with decay_time (0 = \"decay\"; at least the horizon = the whole "
               "true future)",
               R{.min = 0.0, .max = 100.0, .unit = "s"}});
  b.push_back({"mpc", "transient_time", &m.transient_time,
               "\"vehicle\" prediction: decay time of the side-slip transients v_y', beta', s",
               R{.min = 0.0, .max = 100.0, .unit = "s"}});
  b.push_back(
      {"mpc", "vestibular_model", &m.vestibular_model, "\"telban-cardullo\" or \"reid-nahon\""});
  b.push_back({"mpc", "terminal_scale", &m.terminal_scale,
               "terminal cost = this x the infinite-horizon cost-to-go",
               R{.min = 0.0, .max = 1e4, .warn_max = 100.0, .unit = ""}});
  b.push_back({"mpc", "max_tilt_rate", &m.max_tilt_rate,
               "roll and pitch rate limit, rad/s (3 deg/s)", kTiltRate});
  b.push_back({"mpc", "limit_margin", &m.limit_margin,
               "constraints use the platform limits shrunk by this share",
               R{.min = 0.0,
                 .max = 0.5,
                 .max_open = true,
                 .warn_max = 0.2,
                 .warn_why = "gives away much of the workspace",
                 .unit = ""}});
  b.push_back({"mpc", "workspace", &m.workspace,
               "on a hexapod: \"legs\" (the plan keeps each leg inside its stroke and velocity "
               "limit, linearised every tick) or \"box\" (the Cartesian limits only)"});
  b.push_back({"mpc", "solver", &m.solver,
               "QP method: \"auto\" (the dual active set unless its Gram matrix is too large), "
               "\"dual_active_set\" or \"interior_point\""});
  b.push_back({"mpc", "max_working_set_changes", &m.max_working_set_changes,
               "dual active set: working-set changes per QP before it counts as unsolved (0 = "
               "10 x the QP's inputs + 100)",
               R{.min = 0.0, .max = 1e6, .unit = ""}});
  b.push_back({"mpc", "max_iterations", &m.max_iterations, "interior point: Newton steps per QP",
               R{.min = 1.0,
                 .max = 1000.0,
                 .warn_min = 5.0,
                 .warn_why = "too few to solve the QPs: expect fallbacks",
                 .unit = ""}});
  b.push_back({"mpc", "tolerance", &m.tolerance, "QP primal/dual residual tolerance",
               R{.min = 0.0,
                 .max = 0.1,
                 .min_open = true,
                 .warn_min = 1e-10,
                 .warn_max = 1e-3,
                 .unit = ""}});
  b.push_back({"mpc", "time_budget_s", &m.time_budget_s, "wall-clock budget per QP, s (0 = none)",
               R{.min = 0.0, .max = 1.0, .unit = "s"}});
  b.push_back({"mpc", "correctors", &m.correctors,
               "Gondzio centrality correctors per QP iteration (0 = plain Mehrotra)",
               R{.min = 0.0, .max = 10.0, .unit = ""}});
  b.push_back({"mpc", "warm_restart_iterations", &m.warm_restart_iterations,
               "a warm-started QP unsolved after this many iterations restarts cold (0 = never)",
               R{.min = 0.0, .max = 1000.0, .unit = ""}});
  TrackPreviewSettings& tp = m.track_preview;
  const R kMetres{.min = 0.0, .max = 1e5, .min_open = true, .unit = "m"};
  const R kSeconds{.min = 0.0, .max = 100.0, .min_open = true, .unit = "s"};
  b.push_back({"mpc.track_preview", "spacing", &tp.spacing,
               "\"track\" prediction: metres between remembered points", kMetres});
  b.push_back({"mpc.track_preview", "max_lap_length", &tp.max_lap_length,
               "longest lap remembered, m (the memory: 80 kB per km at 1 m spacing)", kMetres});
  b.push_back({"mpc.track_preview", "match_radius", &tp.match_radius,
               "farther from the remembered line than this, m, the drive has departed", kMetres});
  b.push_back({"mpc.track_preview", "max_heading_error", &tp.max_heading_error,
               "course against the remembered line above this, rad, the drive has departed",
               R{.min = 0.0, .max = 3.0, .min_open = true, .unit = "rad"}});
  b.push_back({"mpc.track_preview", "close_radius", &tp.close_radius,
               "the first lap closes when the vehicle passes within this of its start, m",
               kMetres});
  b.push_back({"mpc.track_preview", "min_lap_length", &tp.min_lap_length,
               "metres driven before the first lap can close", kMetres});
  b.push_back({"mpc.track_preview", "min_speed", &tp.min_speed,
               "slower than this, m/s, nothing is matched (pits, a spin)",
               R{.min = 0.0, .max = 100.0, .min_open = true, .unit = "m/s"}});
  b.push_back({"mpc.track_preview", "drop_after", &tp.drop_after,
               "metres driven off the memory before it is dropped and a new lap recorded",
               kMetres});
  b.push_back({"mpc.track_preview", "max_speed_ratio", &tp.max_speed_ratio,
               "the time warp (current / remembered speed) is kept within 1/this .. this",
               R{.min = 1.0, .max = 10.0, .unit = ""}});
  b.push_back({"mpc.track_preview", "blend_time", &tp.blend_time,
               "seconds to blend between the memory and the live guess", kSeconds});
  b.push_back({"mpc.track_preview", "settle_time", &tp.settle_time,
               "seconds over which the current reference's offset from the memory fades",
               kSeconds});
  b.push_back({"mpc.track_preview", "longitudinal_speed_ratio_start",
               &tp.longitudinal_speed_ratio_start,
               "current against remembered speed (either way) from which the remembered f_x "
               "fades (faster: to the speed profile; slower: to the live guess)",
               R{.min = 1.0, .max = 10.0, .unit = ""}});
  b.push_back({"mpc.track_preview", "longitudinal_speed_ratio_end",
               &tp.longitudinal_speed_ratio_end,
               "current against remembered speed (either way) at which f_x is the speed "
               "profile's or the live guess's alone",
               R{.min = 1.0, .max = 10.0, .min_open = true, .unit = ""}});
  b.push_back({"mpc.track_preview", "speed_profile_braking", &tp.speed_profile_braking,
               "share of the memory's hardest braking that the speed profile of a lap faster "
               "than the memory brakes with (0 = no profile: the live guess)",
               R{.min = 0.0, .max = 1.5, .unit = ""}});
  b.push_back({"mpc.track_preview", "force_smoothing_time", &tp.force_smoothing_time,
               "the remembered specific force is averaged over +- this, s at the current pace, "
               "around each predicted point (a kerb recurs at the same place, not to the 10 ms; "
               "0 = off)",
               R{.min = 0.0, .max = 1.0, .unit = "s"}});
  b.push_back({"mpc.track_preview", "lateral_speed_exponent", &tp.lateral_speed_exponent,
               "off the remembered speed (as far as f_x leaves the memory) the remembered f_y "
               "scales with (current / remembered speed)^this: the same corner at another speed "
               "(0 = off)",
               R{.min = 0.0, .max = 4.0, .unit = ""}});
  b.push_back({"mpc.track_preview", "yaw_memory_weight", &tp.yaw_memory_weight,
               "share of the memory in the predicted yaw rate, the rest the live guess (the "
               "memory replays the last lap's side-slip transients)",
               R{.min = 0.0, .max = 1.0, .unit = ""}});
  // The weights for a known future, then those for a guessed one (MpcParameters::
  // guess_longitudinal: every prediction but "oracle", and "track" where the memory has nothing).
  for (auto [name, w] :
       {std::pair{"mpc.longitudinal", &m.longitudinal}, std::pair{"mpc.lateral", &m.lateral},
        std::pair{"mpc.vertical", &m.vertical}, std::pair{"mpc.yaw", &m.yaw},
        std::pair{"mpc.guess.longitudinal", &m.guess_longitudinal},
        std::pair{"mpc.guess.lateral", &m.guess_lateral},
        std::pair{"mpc.guess.vertical", &m.guess_vertical},
        std::pair{"mpc.guess.yaw", &m.guess_yaw}}) {
    const std::string section = name;
    const bool guess = section.starts_with("mpc.guess.");
    b.push_back({section, "perceived_force", &w->perceived_force,
                 guess ? "weight on the perceived specific-force error, (m/s^2)^-2; this "
                         "section's weights plan a guessed future (every prediction but "
                         "\"oracle\"; \"track\" where the memory has nothing)"
                       : "weight on the perceived specific-force error, (m/s^2)^-2",
                 kWeight});
    b.push_back({section, "perceived_rate", &w->perceived_rate,
                 "weight on the perceived angular-rate error, (rad/s)^-2", kWeight});
    b.push_back(
        {section, "position", &w->position, "washout weight on platform position, m^-2", kWeight});
    b.push_back({section, "velocity", &w->velocity, "washout weight on platform velocity, (m/s)^-2",
                 kWeight});
    b.push_back({section, "angle", &w->angle, "washout weight on platform angle, rad^-2", kWeight});
    b.push_back(
        {section, "rate", &w->rate, "weight on platform angular rate, (rad/s)^-2", kWeight});
    b.push_back({section, "linear_input", &w->linear_input,
                 "weight on linear acceleration, (m/s^2)^-2", kWeight});
    b.push_back({section, "angular_input", &w->angular_input,
                 "weight on angular acceleration, (rad/s^2)^-2", kWeight});
  }

  EvaluationSettings& e = c.evaluation;
  b.push_back({"evaluation", "vestibular_model", &e.vestibular_model,
               "\"telban-cardullo\" or \"reid-nahon\""});
  b.push_back({"evaluation", "head_offset", &e.head_offset,
               "driver's head from the vehicle's reference point, body axes [x, y, z], m",
               R{.min = -10.0,
                 .max = 10.0,
                 .warn_min = -3.0,
                 .warn_max = 3.0,
                 .warn_why = "farther from the reference point than a car is long",
                 .unit = "m"}});
  b.push_back({"evaluation", "max_delay_s", &e.max_delay_s,
               "largest lag searched by the delay metric, s",
               R{.min = 0.0, .max = 60.0, .min_open = true, .unit = "s"}});
  b.push_back({"evaluation", "oversteer_threshold", &e.oversteer_threshold,
               "oversteer windows: where |v_y'| exceeds this, widened by 0.2 s each side, m/s^2",
               R{.min = 0.0, .max = 100.0, .min_open = true, .unit = "m/s^2"}});
  return b;
}

std::string format_double(double v) {
  std::string s = fmt::format("{:.12g}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float, not integer
  return s;
}

std::string format_number(double v) { return fmt::format("{:.6g}", v); }

// "(0, 50) Hz" or "0 (off) or (0, 50) Hz": the valid range at this control period.
std::string describe_valid(const SettingRange& r, double sample_time) {
  double max = r.max;
  bool max_open = r.max_open;
  if (r.nyquist > 0.0 && sample_time > 0.0 && r.nyquist / sample_time <= max) {
    max = r.nyquist / sample_time;
    max_open = true;
  }
  std::string text;
  if (r.zero_is_off) text = "0 (off) or ";
  if (r.min == -kInf && max == kInf) {
    text += "any finite value";
  } else if (max == kInf) {
    text += fmt::format("{} {}", r.min_open ? ">" : ">=", format_number(r.min));
  } else if (r.min == -kInf) {
    text += fmt::format("{} {}", max_open ? "<" : "<=", format_number(max));
  } else {
    text += fmt::format("{}{}, {}{}", r.min_open ? "(" : "[", format_number(r.min),
                        format_number(max), max_open ? ")" : "]");
  }
  if (!r.unit.empty()) text += fmt::format(" {}", r.unit);
  if (r.nyquist > 0.0)
    text += fmt::format(" (below the Nyquist frequency at the {} s control period)",
                        format_number(sample_time));
  return text;
}

std::string describe_plausible(const SettingRange& r) {
  if (r.warn_min == -kInf && r.warn_max == kInf) return "";
  if (r.warn_max == kInf) return fmt::format("plausible >= {}", format_number(r.warn_min));
  if (r.warn_min == -kInf) return fmt::format("plausible <= {}", format_number(r.warn_max));
  return fmt::format("plausible {} to {}", format_number(r.warn_min), format_number(r.warn_max));
}

void emit_warning(std::vector<std::string>* warnings, std::string text) {
  if (warnings)
    warnings->push_back(std::move(text));
  else
    std::cerr << "mpcue: warning: " << text << "\n";
}

std::string key_name(const Binding& b) { return fmt::format("[{}] {}", b.section, b.key); }

// Checks that involve several keys or derived quantities (the MPC's stage layout).
void cross_checks(const RunConfiguration& c, std::string_view source,
                  std::vector<std::string>* warnings) {
  const PreprocessingParameters& p = c.preprocessing;
  if (!(p.fade_speed_high > p.fade_speed_low))
    throw ConfigError(fmt::format(
        "{}: [preprocessing] fade_speed_high = {} must be above fade_speed_low = {} m/s", source,
        format_number(p.fade_speed_high), format_number(p.fade_speed_low)));
  const std::pair<const char*, const ChannelShaping*> channels[] = {
      {"lateral", &p.lateral},           {"yaw_rate", &p.yaw_rate},
      {"centrifugal", &p.centrifugal},   {"course_rate", &p.course_rate},
      {"longitudinal", &p.longitudinal}, {"vertical", &p.vertical},
      {"roll_rate", &p.roll_rate},       {"pitch_rate", &p.pitch_rate}};
  for (const auto& [name, ch] : channels)
    if (ch->high_pass_hz > 0.0 && ch->low_pass_hz > 0.0 && ch->high_pass_hz >= ch->low_pass_hz)
      emit_warning(warnings, fmt::format("{}: [preprocessing.{}] high_pass_hz = {} is not below "
                                         "low_pass_hz = {}: the channel passes almost nothing",
                                         source, name, format_number(ch->high_pass_hz),
                                         format_number(ch->low_pass_hz)));
  MpcStageLayout layout;
  try {
    layout = mpc_stage_layout(c.mpc, c.sample_time);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", source, e.what()));
  }
  const double block = layout.block_periods * c.sample_time;
  if (c.mpc.block_times.empty() && c.mpc.block_time > 0.0 &&
      std::abs(block - c.mpc.block_time) > 0.1 * c.mpc.block_time)
    emit_warning(warnings,
                 fmt::format("{}: [mpc] block_time = {} s becomes {} control periods "
                             "({} s) at the {} s control period",
                             source, format_number(c.mpc.block_time), layout.block_periods,
                             format_number(block), format_number(c.sample_time)));
  if (layout.stages > 100)
    emit_warning(warnings,
                 fmt::format("{}: [mpc] horizon_time / block_time gives {} QP stages (plausible "
                             "<= 100): the cost per tick grows with the stages",
                             source, layout.stages));
  if (c.mpc.time_budget_s > c.sample_time)
    emit_warning(warnings, fmt::format("{}: [mpc] time_budget_s = {} s is longer than the control "
                                       "period ({} s): a slow solve misses the tick",
                                       source, format_number(c.mpc.time_budget_s),
                                       format_number(c.sample_time)));
}

void check_all(RunConfiguration& c, std::string_view source, std::vector<std::string>* warnings) {
  // The control period first: the Nyquist bounds of the cut-offs depend on it.
  const std::vector<Binding> table = bindings(c);
  for (const Binding& b : table)
    if (b.section == "run" && b.key == "sample_time")
      check_setting(source, key_name(b), c.sample_time, b.range, 0.0, warnings);
  for (const Binding& b : table) {
    if (b.section == "run" && b.key == "sample_time") continue;
    if (auto* d = std::get_if<double*>(&b.target))
      check_setting(source, key_name(b), **d, b.range, c.sample_time, warnings);
    else if (auto* i = std::get_if<int*>(&b.target))
      check_setting(source, key_name(b), static_cast<double>(**i), b.range, c.sample_time,
                    warnings);
    else if (auto* v = std::get_if<Eigen::Vector3d*>(&b.target))
      for (int k = 0; k < 3; ++k)
        check_setting(source, fmt::format("{}[{}]", key_name(b), k), (**v)[k], b.range,
                      c.sample_time, warnings);
    else if (auto* list = std::get_if<std::vector<double>*>(&b.target))
      for (std::size_t k = 0; k < (*list)->size(); ++k)
        check_setting(source, fmt::format("{}[{}]", key_name(b), k), (**list)[k], b.range,
                      c.sample_time, warnings);
  }
  cross_checks(c, source, warnings);
  try {
    if (!(c.input.max_gap >= c.sample_time))
      throw std::invalid_argument(
          fmt::format("[input] max_gap = {} s must be at least [run] sample_time = {} s",
                      format_number(c.input.max_gap), format_number(c.sample_time)));
    if (c.evaluation.vestibular_model != "telban-cardullo" &&
        c.evaluation.vestibular_model != "reid-nahon")
      throw std::invalid_argument(
          "[evaluation] vestibular_model must be \"telban-cardullo\" or \"reid-nahon\"");
    try {
      (void)VestibularParameters::from_name(c.mpc.vestibular_model);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("[mpc] vestibular_model: {}", e.what()));
    }
    // The stages check their own parameters at construction (a second line of defence).
    (void)InputValidator(c.input_limits, c.sample_time);
    (void)Preprocessor(c.preprocessing, c.sample_time);
    (void)ClassicalWashout(c.washout, c.sample_time);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", source, e.what()));
  }
}

// Warnings are shown only for a configuration that is accepted: a refused one gives its one
// error line alone.
void validate(RunConfiguration& c, std::string_view source, std::vector<std::string>* warnings) {
  std::vector<std::string> found;
  check_all(c, source, &found);
  for (std::string& w : found) emit_warning(warnings, std::move(w));
}

}  // namespace

void check_setting(std::string_view source, std::string_view name, double value,
                   const SettingRange& r, double sample_time, std::vector<std::string>* warnings) {
  const bool off = r.zero_is_off && value == 0.0;
  bool valid = std::isfinite(value) && (r.min_open ? value > r.min : value >= r.min) &&
               (r.max_open ? value < r.max : value <= r.max);
  if (r.nyquist > 0.0 && sample_time > 0.0 && !(value < r.nyquist / sample_time)) valid = false;
  // "file: [section] key = value", or only the value for a command-line option (CLI11 names it).
  std::string subject = source.empty() ? "" : fmt::format("{}: ", source);
  subject +=
      name.empty() ? format_number(value) : fmt::format("{} = {}", name, format_number(value));
  if (!off && !valid)
    throw ConfigError(
        fmt::format("{} is outside its valid range: {}", subject, describe_valid(r, sample_time)));
  if (!off && (value < r.warn_min || value > r.warn_max))
    emit_warning(warnings,
                 fmt::format("{} is legal but implausible ({}{}{})", subject, describe_plausible(r),
                             r.warn_why.empty() ? "" : ": ", r.warn_why));
}

void validate_configuration(const RunConfiguration& configuration, std::string_view source,
                            std::vector<std::string>* warnings) {
  RunConfiguration c = configuration;  // bindings() needs mutable storage; nothing is changed
  validate(c, source, warnings);
}

RunConfiguration default_configuration() { return RunConfiguration{}; }

RunConfiguration parse_configuration(std::string_view text, std::string_view source,
                                     std::optional<double> sample_time,
                                     std::vector<std::string>* warnings) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  RunConfiguration c = default_configuration();
  std::set<std::string> known_tables;
  std::map<std::string, const Binding*> by_path;
  const std::vector<Binding> table = bindings(c);
  for (const Binding& b : table) {
    by_path[b.section + "." + b.key] = &b;
    std::string s = b.section;
    for (;;) {
      known_tables.insert(s);
      const auto dot = s.rfind('.');
      if (dot == std::string::npos) break;
      s = s.substr(0, dot);
    }
  }
  // Walk the document: every leaf must be a known key of the right type.
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, node] : t) {
          const std::string path =
              prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          if (const toml::table* sub = node.as_table()) {
            if (!known_tables.count(path))
              throw ConfigError(fmt::format("{}: unknown table [{}]", source, path));
            walk(*sub, path);
            continue;
          }
          const auto it = by_path.find(path);
          if (it == by_path.end()) {
            // The horizon and blocking were once in control periods (they changed the cueing
            // with the rate); say what replaces them.
            if (path == "mpc.horizon" || path == "mpc.block")
              throw ConfigError(fmt::format(
                  "{}: [mpc] {} (control periods) is no longer read: give [mpc] {}_time in "
                  "seconds instead (the defaults 1.0 and 0.05 s are today's 100 and 5 periods "
                  "at 100 Hz)",
                  source, k.str(), k.str()));
            throw ConfigError(fmt::format("{}: unknown key '{}'", source, path));
          }
          const Target& target = it->second->target;
          const auto wrong = [&](const char* want) {
            return ConfigError(
                fmt::format("{}: {} must be {}", source, key_name(*it->second), want));
          };
          if (auto* d = std::get_if<double*>(&target)) {
            const auto v = node.value<double>();
            if (!v || !std::isfinite(*v)) throw wrong("a finite number");
            **d = *v;
          } else if (auto* s = std::get_if<std::string*>(&target)) {
            const auto v = node.value<std::string>();
            if (!v) throw wrong("a string");
            **s = *v;
          } else if (auto* m = std::get_if<PreprocessingMode*>(&target)) {
            const auto v = node.value<std::string>();
            if (!v) throw wrong("\"baseline\", \"side-slip\" or \"vehicle\"");
            try {
              **m = preprocessing_mode_from_string(*v);
            } catch (const std::invalid_argument&) {
              throw wrong("\"baseline\", \"side-slip\" or \"vehicle\"");
            }
          } else if (auto* i = std::get_if<int*>(&target)) {
            const auto v = node.value<int64_t>();
            if (!v || !node.is_integer() || *v < -1000000000 || *v > 1000000000)
              throw wrong("an integer");
            **i = static_cast<int>(*v);
          } else if (auto* rp = std::get_if<ReferencePrediction*>(&target)) {
            const auto v = node.value<std::string>();
            constexpr const char* kPredictions =
                "\"hold\", \"decay\", \"vehicle\", \"track\", \"linear\" or \"oracle\"";
            if (!v) throw wrong(kPredictions);
            try {
              **rp = reference_prediction_from_string(*v);
            } catch (const std::invalid_argument&) {
              throw wrong(kPredictions);
            }
          } else if (auto* vec = std::get_if<Eigen::Vector3d*>(&target)) {
            const toml::array* arr = node.as_array();
            if (!arr || arr->size() != 3) throw wrong("an array of 3 numbers");
            for (int i = 0; i < 3; ++i) {
              const auto v = (*arr)[static_cast<std::size_t>(i)].value<double>();
              if (!v || !std::isfinite(*v)) throw wrong("an array of 3 numbers");
              (**vec)[i] = *v;
            }
          } else if (auto* list = std::get_if<std::vector<double>*>(&target)) {
            const toml::array* arr = node.as_array();
            if (!arr || arr->empty())
              throw wrong(
                  "a non-empty array of times, s (for uniform stages give horizon_time and "
                  "block_time without it)");
            (*list)->clear();
            for (const toml::node& e : *arr) {
              const auto v = e.value<double>();
              if (!v || !std::isfinite(*v)) throw wrong("an array of times, s");
              (*list)->push_back(*v);
            }
          }
        }
      };
  walk(doc, "");
  // A file that gives the uniform horizon (horizon_time or block_time) and no block_times means
  // uniform stages: the default non-uniform list would otherwise replace what it set. With
  // block_times given too, a uniform key changed from its default is not used: say so.
  if (const toml::table* mpc = doc["mpc"].as_table()) {
    const bool uniform_given = mpc->contains("horizon_time") || mpc->contains("block_time");
    if (uniform_given && !mpc->contains("block_times")) c.mpc.block_times.clear();
    const MpcParameters defaults;
    if (mpc->contains("block_times") &&
        (c.mpc.horizon_time != defaults.horizon_time || c.mpc.block_time != defaults.block_time))
      emit_warning(warnings, fmt::format("{}: [mpc] horizon_time and block_time are not used: "
                                         "block_times gives the stages (leave it out for uniform "
                                         "stages)",
                                         source));
  }
  if (sample_time) c.sample_time = *sample_time;
  validate(c, source, warnings);
  return c;
}

RunConfiguration load_configuration(const std::filesystem::path& path,
                                    std::optional<double> sample_time,
                                    std::vector<std::string>* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the configuration file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_configuration(text.str(), path.string(), sample_time, warnings);
}

std::string to_toml(const RunConfiguration& configuration) {
  RunConfiguration c = configuration;  // bindings() needs mutable storage; nothing is changed
  std::string out =
      "# mpcue run configuration. Every key is optional: a missing key keeps its default.\n"
      "# SI units (m, s, rad); cut-offs in Hz where the key says so.\n"
      "# Each number's comment gives its valid range (a value outside is refused) and where\n"
      "# given its plausible range (a value outside runs, with a warning on standard error).\n";
  std::string section;
  for (const Binding& b : bindings(c)) {
    if (b.section != section) {
      section = b.section;
      out += fmt::format("\n[{}]\n", section);
    }
    std::string value;
    if (auto* d = std::get_if<double*>(&b.target)) value = format_double(**d);
    if (auto* s = std::get_if<std::string*>(&b.target)) value = fmt::format("\"{}\"", **s);
    if (auto* m = std::get_if<PreprocessingMode*>(&b.target))
      value = fmt::format("\"{}\"", to_string(**m));
    if (auto* i = std::get_if<int*>(&b.target)) value = fmt::format("{}", **i);
    if (auto* rp = std::get_if<ReferencePrediction*>(&b.target))
      value = fmt::format("\"{}\"", to_string(**rp));
    if (auto* v = std::get_if<Eigen::Vector3d*>(&b.target))
      value = fmt::format("[{}, {}, {}]", format_double((**v)[0]), format_double((**v)[1]),
                          format_double((**v)[2]));
    bool unset = false;
    if (auto* list = std::get_if<std::vector<double>*>(&b.target)) {
      unset = (*list)->empty();
      std::vector<std::string> entries;
      for (double e : **list) entries.push_back(format_double(e));
      value = fmt::format("[{}]", fmt::join(entries, ", "));
    }
    const bool ranged = !std::holds_alternative<std::string*>(b.target) &&
                        !std::holds_alternative<PreprocessingMode*>(b.target) &&
                        !std::holds_alternative<ReferencePrediction*>(b.target);
    std::string range;
    if (ranged) {
      range = fmt::format("; valid {}", describe_valid(b.range, c.sample_time));
      const std::string plausible = describe_plausible(b.range);
      if (!plausible.empty()) range += fmt::format(", {}", plausible);
    }
    out += fmt::format("{}{} = {}  # {}{}\n", unset ? "# " : "", b.key, value, b.comment, range);
  }
  return out;
}

}  // namespace mpcue
