#pragma once
// Every tunable parameter of a run, with the shipped defaults, and its TOML form. One binding
// table (configuration.cpp) maps each parameter to its TOML key, so reading, writing and the
// documentation of defaults cannot drift apart.

#include <Eigen/Core>
#include <filesystem>
#include <string>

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

/// The shipped defaults (the same as config/default.toml).
[[nodiscard]] RunConfiguration default_configuration();
/// Defaults overridden by the keys of a TOML document. Unknown keys, wrong types and invalid
/// values throw ConfigError naming the file and the key.
[[nodiscard]] RunConfiguration parse_configuration(std::string_view toml_text,
                                                   std::string_view source_name);
[[nodiscard]] RunConfiguration load_configuration(const std::filesystem::path& path);
/// The whole configuration as a commented TOML document (round-trips through parse_configuration).
[[nodiscard]] std::string to_toml(const RunConfiguration& configuration);

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace mpcue
