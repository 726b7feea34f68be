#include "mpcue/app/configuration.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <variant>
#include <vector>

namespace mpcue {
namespace {

using Target = std::variant<double*, std::string*, Eigen::Vector3d*, PreprocessingMode*, int*,
                            ReferencePrediction*>;

struct Binding {
  std::string section;  // dotted table path
  std::string key;
  Target target;
  std::string comment;
};

void bind_channel(std::vector<Binding>& b, const std::string& section, ChannelShaping& c,
                  const std::string& what) {
  b.push_back({section, "gain", &c.gain, "gain on " + what});
  b.push_back(
      {section, "high_pass_hz", &c.high_pass_hz, "first-order high-pass cut-off, Hz (0 = off)"});
  b.push_back(
      {section, "low_pass_hz", &c.low_pass_hz, "first-order low-pass cut-off, Hz (0 = off)"});
}

void bind_translation(std::vector<Binding>& b, const std::string& section,
                      WashoutParameters::Translation& t) {
  b.push_back({section, "gain", &t.gain, "gain on the reference specific force"});
  b.push_back({section, "omega_n", &t.omega_n, "second-order high-pass corner, rad/s"});
  b.push_back({section, "zeta", &t.zeta, "second-order high-pass damping"});
  b.push_back(
      {section, "omega_b", &t.omega_b, "first-order high-pass corner (third order in all), rad/s"});
}

void bind_rotation(std::vector<Binding>& b, const std::string& section,
                   WashoutParameters::Rotation& r) {
  b.push_back({section, "gain", &r.gain, "gain on the reference angular rate"});
  b.push_back({section, "omega_n", &r.omega_n, "second-order high-pass corner, rad/s"});
  b.push_back({section, "zeta", &r.zeta, "second-order high-pass damping"});
  b.push_back(
      {section, "smoothing_time", &r.smoothing_time, "first-order smoothing of the rate, s"});
}

// The one table of every parameter: its TOML place, its storage, its meaning.
std::vector<Binding> bindings(RunConfiguration& c) {
  std::vector<Binding> b;
  b.push_back({"run", "sample_time", &c.sample_time, "control period, s"});
  b.push_back({"input", "max_gap", &c.input.max_gap,
               "longest step between two time stamps of a log, s (a longer one is refused)"});

  InputLimits& in = c.input_limits;
  b.push_back({"input_limits", "max_specific_force_xy", &in.max_specific_force_xy,
               "|f_x|, |f_y| clamp, m/s^2"});
  b.push_back(
      {"input_limits", "max_specific_force_z", &in.max_specific_force_z, "|f_z - g| clamp, m/s^2"});
  b.push_back(
      {"input_limits", "max_angular_velocity", &in.max_angular_velocity, "per axis, rad/s"});
  b.push_back({"input_limits", "max_speed", &in.max_speed, "per axis of body velocity, m/s"});
  b.push_back({"input_limits", "max_angular_acceleration", &in.max_angular_acceleration,
               "per axis, rad/s^2"});
  b.push_back(
      {"input_limits", "max_jerk", &in.max_jerk, "slew limit on specific force, m/s^3 (0 = off)"});
  b.push_back({"input_limits", "max_angular_acceleration_rate", &in.max_angular_acceleration_rate,
               "slew limit on angular velocity, rad/s^2 (0 = off)"});

  PreprocessingParameters& p = c.preprocessing;
  b.push_back(
      {"preprocessing", "mode", &p.mode, "\"baseline\" or \"side-slip\" (--preprocess overrides)"});
  b.push_back({"preprocessing", "fade_speed_low", &p.fade_speed_low,
               "below this planar speed the side-slip path is off (classical path), m/s"});
  b.push_back({"preprocessing", "fade_speed_high", &p.fade_speed_high, "above it fully on, m/s"});
  b.push_back({"preprocessing", "direct_lateral_gain", &p.k_direct_lateral,
               "k_vy (Table 1: 0.5), side-slip only"});
  b.push_back({"preprocessing", "side_slip_rate_gain", &p.k_side_slip_rate,
               "k_beta (Table 1: 1), side-slip only"});
  b.push_back({"preprocessing", "side_slip_washout_time", &p.side_slip_washout_time,
               "washout of v_y' and beta': a sustained one decays with this, s [0.05, 10]"});
  b.push_back({"preprocessing", "max_direct_lateral_acceleration",
               &p.max_direct_lateral_acceleration, "bound of the cued v_y', m/s^2 (0, 50]"});
  b.push_back({"preprocessing", "max_side_slip_rate", &p.max_side_slip_rate,
               "bound of the cued beta', rad/s (0, 10]"});
  b.push_back({"preprocessing", "side_slip_fade_angle_low", &p.side_slip_fade_angle_low,
               "implied side-slip angle where the side-slip terms start to fade, rad"});
  b.push_back({"preprocessing", "side_slip_fade_angle_high", &p.side_slip_fade_angle_high,
               "implied side-slip angle beyond which they are off, rad (low < high <= 1.5)"});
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
               "gain on the sustained f_x (pitch)"});
  b.push_back(
      {"washout.tilt", "lateral_gain", &w.tilt.lateral_gain, "gain on the sustained f_y (roll)"});
  b.push_back({"washout.tilt", "omega_n", &w.tilt.omega_n, "second-order low-pass corner, rad/s"});
  b.push_back({"washout.tilt", "zeta", &w.tilt.zeta, "second-order low-pass damping"});
  b.push_back({"washout.tilt", "max_angle", &w.tilt.max_angle, "rad"});
  b.push_back({"washout.tilt", "max_rate", &w.tilt.max_rate,
               "rad/s (3 deg/s: below the tilt-rate threshold)"});
  b.push_back({"washout.tilt", "max_acceleration", &w.tilt.max_acceleration, "rad/s^2"});

  MpcParameters& m = c.mpc;
  b.push_back({"mpc", "horizon", &m.horizon, "prediction horizon, control periods"});
  b.push_back({"mpc", "block", &m.block,
               "move blocking: control periods per QP stage (divides the horizon; 1 = none)"});
  b.push_back({"mpc", "prediction", &m.prediction,
               "reference over the horizon: \"hold\", \"decay\", \"vehicle\" or \"oracle\" "
               "(offline upper bound)"});
  b.push_back({"mpc", "decay_time", &m.decay_time, "time constant of the \"decay\" prediction, s"});
  b.push_back({"mpc", "transient_time", &m.transient_time,
               "\"vehicle\" prediction: decay time of the side-slip transients v_y', beta', s"});
  b.push_back(
      {"mpc", "vestibular_model", &m.vestibular_model, "\"telban-cardullo\" or \"reid-nahon\""});
  b.push_back({"mpc", "terminal_scale", &m.terminal_scale,
               "terminal cost = this x the infinite-horizon cost-to-go"});
  b.push_back(
      {"mpc", "max_tilt_rate", &m.max_tilt_rate, "roll and pitch rate limit, rad/s (3 deg/s)"});
  b.push_back({"mpc", "limit_margin", &m.limit_margin,
               "constraints use the platform limits shrunk by this share"});
  b.push_back({"mpc", "max_iterations", &m.max_iterations, "QP iteration cap"});
  b.push_back({"mpc", "tolerance", &m.tolerance, "QP primal/dual residual tolerance"});
  b.push_back({"mpc", "time_budget_s", &m.time_budget_s, "wall-clock budget per QP, s (0 = none)"});
  b.push_back({"mpc", "correctors", &m.correctors,
               "Gondzio centrality correctors per QP iteration (0 = plain Mehrotra)"});
  b.push_back({"mpc", "warm_restart_iterations", &m.warm_restart_iterations,
               "a warm-started QP unsolved after this many iterations restarts cold (0 = never)"});
  for (auto [name, w] :
       {std::pair{"mpc.longitudinal", &m.longitudinal}, std::pair{"mpc.lateral", &m.lateral},
        std::pair{"mpc.vertical", &m.vertical}, std::pair{"mpc.yaw", &m.yaw}}) {
    const std::string section = name;
    b.push_back({section, "perceived_force", &w->perceived_force,
                 "weight on the perceived specific-force error, (m/s^2)^-2"});
    b.push_back({section, "perceived_rate", &w->perceived_rate,
                 "weight on the perceived angular-rate error, (rad/s)^-2"});
    b.push_back({section, "position", &w->position, "washout weight on platform position, m^-2"});
    b.push_back(
        {section, "velocity", &w->velocity, "washout weight on platform velocity, (m/s)^-2"});
    b.push_back({section, "angle", &w->angle, "washout weight on platform angle, rad^-2"});
    b.push_back({section, "rate", &w->rate, "weight on platform angular rate, (rad/s)^-2"});
    b.push_back(
        {section, "linear_input", &w->linear_input, "weight on linear acceleration, (m/s^2)^-2"});
    b.push_back({section, "angular_input", &w->angular_input,
                 "weight on angular acceleration, (rad/s^2)^-2"});
  }

  EvaluationSettings& e = c.evaluation;
  b.push_back({"evaluation", "vestibular_model", &e.vestibular_model,
               "\"telban-cardullo\" or \"reid-nahon\""});
  b.push_back({"evaluation", "head_offset", &e.head_offset,
               "driver's head from the vehicle's reference point, body axes [x, y, z], m"});
  b.push_back(
      {"evaluation", "max_delay_s", &e.max_delay_s, "largest lag searched by the delay metric, s"});
  return b;
}

std::string format_double(double v) {
  std::string s = fmt::format("{:.12g}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML float, not integer
  return s;
}

void validate(const RunConfiguration& c, std::string_view source) {
  try {
    if (!(c.sample_time > 0.0 && c.sample_time <= 0.1))
      throw std::invalid_argument("run.sample_time must be in (0, 0.1] s");
    if (!(c.input.max_gap >= c.sample_time && c.input.max_gap <= 60.0))
      throw std::invalid_argument("input.max_gap must be in [run.sample_time, 60] s");
    if (c.evaluation.vestibular_model != "telban-cardullo" &&
        c.evaluation.vestibular_model != "reid-nahon")
      throw std::invalid_argument(
          "evaluation.vestibular_model must be \"telban-cardullo\" or \"reid-nahon\"");
    if (!(c.evaluation.max_delay_s > 0.0))
      throw std::invalid_argument("evaluation.max_delay_s must be positive");
    // The stages check their own parameters at construction.
    (void)InputValidator(c.input_limits, c.sample_time);
    (void)Preprocessor(c.preprocessing, c.sample_time);
    (void)ClassicalWashout(c.washout, c.sample_time);
    (void)VestibularParameters::from_name(c.mpc.vestibular_model);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: {}", source, e.what()));
  }
}

}  // namespace

RunConfiguration default_configuration() { return RunConfiguration{}; }

RunConfiguration parse_configuration(std::string_view text, std::string_view source) {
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
          if (it == by_path.end())
            throw ConfigError(fmt::format("{}: unknown key '{}'", source, path));
          const Target& target = it->second->target;
          const auto wrong = [&](const char* want) {
            return ConfigError(fmt::format("{}: '{}' must be {}", source, path, want));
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
            if (!v) throw wrong("\"baseline\" or \"side-slip\"");
            try {
              **m = preprocessing_mode_from_string(*v);
            } catch (const std::invalid_argument&) {
              throw wrong("\"baseline\" or \"side-slip\"");
            }
          } else if (auto* i = std::get_if<int*>(&target)) {
            const auto v = node.value<int64_t>();
            if (!v || !node.is_integer()) throw wrong("an integer");
            **i = static_cast<int>(*v);
          } else if (auto* rp = std::get_if<ReferencePrediction*>(&target)) {
            const auto v = node.value<std::string>();
            if (!v) throw wrong("\"hold\", \"decay\", \"vehicle\" or \"oracle\"");
            try {
              **rp = reference_prediction_from_string(*v);
            } catch (const std::invalid_argument&) {
              throw wrong("\"hold\", \"decay\", \"vehicle\" or \"oracle\"");
            }
          } else if (auto* vec = std::get_if<Eigen::Vector3d*>(&target)) {
            const toml::array* arr = node.as_array();
            if (!arr || arr->size() != 3) throw wrong("an array of 3 numbers");
            for (int i = 0; i < 3; ++i) {
              const auto v = (*arr)[static_cast<std::size_t>(i)].value<double>();
              if (!v || !std::isfinite(*v)) throw wrong("an array of 3 numbers");
              (**vec)[i] = *v;
            }
          }
        }
      };
  walk(doc, "");
  validate(c, source);
  return c;
}

RunConfiguration load_configuration(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot open the configuration file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_configuration(text.str(), path.string());
}

std::string to_toml(const RunConfiguration& configuration) {
  RunConfiguration c = configuration;  // bindings() needs mutable storage; nothing is changed
  std::string out =
      "# mpcue run configuration. Every key is optional: a missing key keeps its default.\n"
      "# SI units (m, s, rad); cut-offs in Hz where the key says so.\n";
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
    out += fmt::format("{} = {}  # {}\n", b.key, value, b.comment);
  }
  return out;
}

}  // namespace mpcue
