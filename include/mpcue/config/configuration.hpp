#pragma once
// Every tunable parameter of a run, with the shipped defaults, and its TOML form. One binding
// table (configuration.cpp) maps each parameter to its TOML key, so reading, writing and the
// documentation of defaults cannot drift apart.

#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/input_validation.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/preprocessing.hpp"

namespace mpcue {

struct EvaluationSettings {
  /// "telban-cardullo" (default) or "reid-nahon".
  std::string vestibular_model = "telban-cardullo";
  /// Driver's head relative to the vehicle's reference point (CG), body axes, m.
  Eigen::Vector3d head_offset = Eigen::Vector3d::Zero();
  /// Largest lag searched for the delay metric, s.
  double max_delay_s = 1.0;
  /// Oversteer windows: where |v_y'| exceeds this (m/s^2), widened by 0.2 s on each side.
  double oversteer_threshold = 2.5;
};

/// [input]: how a log is read (drive.hpp).
struct InputSettings {
  double max_gap = 1.0;  ///< longest step between two time stamps, s; a longer one is refused
};

struct RunConfiguration {
  double sample_time = 0.01;  ///< control period, s
  InputSettings input;
  InputLimits input_limits;
  PreprocessingParameters preprocessing;
  WashoutParameters washout;
  MpcParameters mpc;
  EvaluationSettings evaluation;
};

/// A setting's valid range (outside it: refused) and its plausible range (outside it, but valid:
/// accepted with a warning). One table (configuration.cpp) gives one of these to every key.
struct SettingRange {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double min = -kInf, max = kInf;
  bool min_open = false, max_open = false;  ///< exclusive bounds
  bool zero_is_off = false;                 ///< 0 is valid too (switches the feature off)
  /// > 0: the value must also be below this / sample_time (exclusive), e.g. 0.5 for a cut-off
  /// in Hz (the Nyquist frequency 1/(2T)), pi for a corner in rad/s.
  double nyquist = 0.0;
  double warn_min = -kInf, warn_max = kInf;  ///< plausible range (inclusive)
  std::string_view warn_why{};               ///< what goes wrong outside the plausible range
  std::string_view unit{};
};

/// Checks one value against its range: throws ConfigError "SOURCE: NAME = VALUE is outside its
/// valid range ..." (one line), or appends "SOURCE: warning: NAME = ..." to `warnings` (to
/// standard error if null) for a legal but implausible value.
void check_setting(std::string_view source, std::string_view name, double value,
                   const SettingRange& range, double sample_time,
                   std::vector<std::string>* warnings = nullptr);

/// The shipped defaults (the same as config/default.toml).
[[nodiscard]] RunConfiguration default_configuration();
/// Defaults overridden by the keys of a TOML document. Unknown keys, wrong types and values
/// outside their valid range throw ConfigError naming the file and the key ("[section] key");
/// legal but implausible values are accepted with one warning line each in `warnings` (written
/// to standard error as "mpcue: warning: ..." when null). `sample_time`, if given, replaces the
/// file's [run] sample_time before the checks (serve --rate).
[[nodiscard]] RunConfiguration parse_configuration(std::string_view toml_text,
                                                   std::string_view source_name,
                                                   std::optional<double> sample_time = {},
                                                   std::vector<std::string>* warnings = nullptr);
[[nodiscard]] RunConfiguration load_configuration(const std::filesystem::path& path,
                                                  std::optional<double> sample_time = {},
                                                  std::vector<std::string>* warnings = nullptr);
/// The range checks of parse_configuration on a configuration built in code (e.g. the defaults
/// at another control rate).
void validate_configuration(const RunConfiguration& configuration, std::string_view source_name,
                            std::vector<std::string>* warnings = nullptr);
/// The whole configuration as a commented TOML document, each key with its valid range
/// (round-trips through parse_configuration).
[[nodiscard]] std::string to_toml(const RunConfiguration& configuration);

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace mpcue
