// mpcue._mpcue: the Python binding of the library (docs/python.md). Thin: every figure comes from
// the library's own functions (run_offline, evaluate_run, metrics_json, trajectory_table, the
// hexapod kinematics); the public Python API is python/mpcue/__init__.py, which wraps this.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/platform/platform_output.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/platform/workspace.hpp"
#include "mpcue/report/run_report.hpp"
#include "mpcue/run/drive.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/run/run_bound.hpp"
#include "mpcue/run/run_evaluation.hpp"
#include "mpcue/vehicle/scenarios.hpp"

namespace py = pybind11;

namespace mpcue::detail {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The configuration of `config_path` (a TOML file) or `config_text` (TOML), else the defaults;
// the warnings of implausible values are returned, for Python's warnings module.
RunConfiguration configuration_of(const std::string& config_path, const std::string& config_text,
                                  std::vector<std::string>& warnings) {
  if (!config_path.empty()) return load_configuration(config_path, {}, &warnings);
  if (!config_text.empty()) return parse_configuration(config_text, "<config>", {}, &warnings);
  return default_configuration();
}

// Numpy arrays of 6 (Eigen vectors convert to them; std::array would become a list).
PoseVector axis_values(const PlatformCommand& c, double AxisState::*member) {
  PoseVector v;
  for (int a = 0; a < kAxes; ++a) v[a] = c.axes[static_cast<std::size_t>(a)].*member;
  return v;
}

// A whole offline run and its metrics, kept in C++: Python reads the columns and the metrics'
// JSON text, each built once by the library's own writers.
struct OfflineRun {
  RunResult run;
  RunMetrics metrics;
  std::string metrics_text;
  std::vector<std::string> warnings;
};

std::shared_ptr<OfflineRun> run_offline_py(const std::string& scenario, const std::string& input,
                                           const std::string& algorithm,
                                           const std::string& preprocess,
                                           const std::string& platform,
                                           const std::string& config_path,
                                           const std::string& config_text, bool bound) {
  auto result = std::make_shared<OfflineRun>();
  {
    // The run itself needs no Python: other Python threads (Dask's) run meanwhile.
    py::gil_scoped_release release;
    RunConfiguration config = configuration_of(config_path, config_text, result->warnings);
    const PlatformDescription description = resolve_platform_description(platform);
    if (!scenario.empty() && !input.empty())
      throw std::invalid_argument("give scenario or input, not both");
    const Drive drive =
        input.empty()
            ? load_scenario_drive(scenario.empty() ? "double-s" : scenario, config.sample_time)
            : load_log_drive(input, config.sample_time, config.input.max_gap);
    for (const NonFiniteColumn& c : drive.non_finite_columns)
      result->warnings.push_back(input + ": column '" + c.name + "' has " +
                                 std::to_string(c.count) + " non-finite values of " +
                                 std::to_string(drive.source_samples) +
                                 ", replaced by the last finite value");
    RunSettings settings;
    settings.algorithm = algorithm;
    settings.config = config;
    if (!preprocess.empty())
      settings.config.preprocessing.mode = preprocessing_mode_from_string(preprocess);
    settings.platform = description.limits;
    settings.hexapod = description.hexapod;
    result->run = run_offline(drive, settings);
    result->metrics = evaluate_run(result->run);
    if (bound) result->metrics.bound = run_bound(result->run);
    result->metrics_text = metrics_json(result->run, result->metrics);
  }
  return result;
}

// trajectory.csv's columns: (names, array of shape (columns, ticks)), each row contiguous.
py::tuple trajectory_columns(const OfflineRun& r) {
  std::optional<CsvTable> table;
  {
    py::gil_scoped_release release;
    table.emplace(trajectory_table(r.run));
  }
  const std::size_t rows = table->row_count(), cols = table->column_names().size();
  Array out({static_cast<py::ssize_t>(cols), static_cast<py::ssize_t>(rows)});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) m(j, i) = table->at(i, j);
  return py::make_tuple(table->column_names(), out);
}

// The cueing chain of one rig tick by tick, with the platform output stage behind it (the
// hexapod's actuator envelope): the same stages, in the same order, as run_offline.
class Chain {
 public:
  Chain(const std::string& algorithm, const std::string& preprocess, const std::string& platform,
        const std::string& config_path, const std::string& config_text) {
    config_ = configuration_of(config_path, config_text, warnings_);
    if (!preprocess.empty())
      config_.preprocessing.mode = preprocessing_mode_from_string(preprocess);
    description_ = resolve_platform_description(platform);
    chain_ = std::make_unique<MotionCueingChain>(
        config_.input_limits, config_.preprocessing,
        make_algorithm(algorithm, config_, description_.limits,
                       description_.hexapod ? &*description_.hexapod : nullptr),
        description_.limits, config_.sample_time);
    output_ = std::make_unique<PlatformOutput>(description_.limits, description_.hexapod,
                                               config_.sample_time, PlatformStart::kCueing);
  }

  const ChainTick& tick(const VehicleSample& sample) {
    const ChainTick& t = chain_->tick(sample);
    actuator_ = output_->tick(&t.command, t.limited);
    return t;
  }
  void reset() {
    chain_->reset();
    output_ = std::make_unique<PlatformOutput>(description_.limits, description_.hexapod,
                                               config_.sample_time, PlatformStart::kCueing);
    actuator_ = ActuatorCommand{};
  }
  const ActuatorCommand& output() const { return actuator_; }
  const MotionCueingChain& chain() const { return *chain_; }
  const RunConfiguration& config() const { return config_; }
  const PlatformDescription& platform() const { return description_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  RunConfiguration config_;
  PlatformDescription description_;
  std::unique_ptr<MotionCueingChain> chain_;
  std::unique_ptr<PlatformOutput> output_;
  ActuatorCommand actuator_;
  std::vector<std::string> warnings_;
};

PoseVector pose_from(const Array& a) {
  if (a.ndim() != 1 || a.shape(0) != 6)
    throw std::invalid_argument("a pose has 6 values: x, y, z (m), roll, pitch, yaw (rad)");
  return Eigen::Map<const PoseVector>(a.data());
}

// Row i of an (n, 6) array, or the one pose of a (6,) array, mapped through f to 6 values.
template <class F>
Array per_pose(const Array& poses, F f) {
  if (poses.ndim() == 1) {
    const LegVector v = f(pose_from(poses));
    Array out(6);
    std::copy(v.data(), v.data() + 6, out.mutable_data());
    return out;
  }
  if (poses.ndim() != 2 || poses.shape(1) != 6)
    throw std::invalid_argument("poses: an array of shape (6,) or (n, 6)");
  const py::ssize_t n = poses.shape(0);
  Array out({n, py::ssize_t{6}});
  auto in = poses.unchecked<2>();
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    PoseVector q;
    for (int j = 0; j < 6; ++j) q[j] = in(i, j);
    const LegVector v = f(q);
    for (int j = 0; j < 6; ++j) o(i, j) = v[j];
  }
  return out;
}

py::dict axis_limits_dict(const PlatformLimits& l) {
  py::dict d;
  for (int a = 0; a < kAxes; ++a) {
    const AxisLimits& x = l.axes[static_cast<std::size_t>(a)];
    py::dict axis;
    axis["min_position"] = x.min_position;
    axis["max_position"] = x.max_position;
    axis["max_velocity"] = x.max_velocity;
    axis["max_acceleration"] = x.max_acceleration;
    d[kAxisNames[static_cast<std::size_t>(a)]] = axis;
  }
  return d;
}

Eigen::Matrix<double, kLegs, 3, Eigen::RowMajor> joints(
    const std::array<Eigen::Vector3d, kLegs>& j) {
  Eigen::Matrix<double, kLegs, 3, Eigen::RowMajor> m;
  for (int i = 0; i < kLegs; ++i) m.row(i) = j[static_cast<std::size_t>(i)].transpose();
  return m;
}

HexapodGeometry hexapod_of(const std::string& preset_or_file) {
  const PlatformDescription d = resolve_platform_description(preset_or_file);
  if (!d.hexapod)
    throw std::invalid_argument("platform '" + d.limits.name +
                                "' has no hexapod geometry (hexapod presets: generic-hexapod, "
                                "dim-hexapod)");
  return *d.hexapod;
}

}  // namespace
}  // namespace mpcue::detail

PYBIND11_MODULE(_mpcue, m) {
  using namespace mpcue;
  using namespace mpcue::detail;
  m.doc() = "mpcue's C++ library (use the package mpcue, docs/python.md)";

  // The library's exceptions, with their one-line messages; std::invalid_argument is ValueError.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const ConfigError& e) {
      PyErr_SetString(config_error.ptr(), e.what());
    }
  });

  py::class_<VehicleSample>(m, "VehicleSample",
                            "One sample of the vehicle's motion, body axes, SI (ISO 8855)")
      .def(py::init<>())
      .def_readwrite("t", &VehicleSample::t)
      .def_readwrite("specific_force", &VehicleSample::specific_force)
      .def_readwrite("angular_velocity", &VehicleSample::angular_velocity)
      .def_readwrite("velocity", &VehicleSample::velocity)
      .def_readwrite("angular_acceleration", &VehicleSample::angular_acceleration)
      .def_readwrite("attitude", &VehicleSample::attitude)
      .def_readwrite("position", &VehicleSample::position)
      .def_readwrite("lap_distance", &VehicleSample::lap_distance)
      .def_readwrite("distance_travelled", &VehicleSample::distance_travelled)
      .def_readwrite("has_angular_acceleration", &VehicleSample::has_angular_acceleration)
      .def_readwrite("has_attitude", &VehicleSample::has_attitude)
      .def_readwrite("has_position", &VehicleSample::has_position)
      .def_readwrite("has_lap_distance", &VehicleSample::has_lap_distance)
      .def_readwrite("has_distance_travelled", &VehicleSample::has_distance_travelled)
      .def_readwrite("paused", &VehicleSample::paused);

  py::class_<PlatformCommand>(m, "PlatformCommand",
                              "Per axis (x, y, z, roll, pitch, yaw): position, velocity, "
                              "acceleration (m, rad)")
      .def_property_readonly(
          "position", [](const PlatformCommand& c) { return axis_values(c, &AxisState::position); })
      .def_property_readonly(
          "velocity", [](const PlatformCommand& c) { return axis_values(c, &AxisState::velocity); })
      .def_property_readonly("acceleration", [](const PlatformCommand& c) {
        return axis_values(c, &AxisState::acceleration);
      });

  py::class_<CueingReference>(m, "CueingReference")
      .def_readonly("t", &CueingReference::t)
      .def_readonly("specific_force", &CueingReference::specific_force)
      .def_readonly("angular_velocity", &CueingReference::angular_velocity)
      .def_readonly("paused", &CueingReference::paused);

  py::class_<ChainTick>(m, "ChainTick")
      .def_readonly("vehicle", &ChainTick::vehicle)
      .def_readonly("reference", &ChainTick::reference)
      .def_readonly("desired", &ChainTick::desired)
      .def_readonly("command", &ChainTick::command)
      .def_readonly("limited", &ChainTick::limited);

  py::class_<ActuatorCommand>(m, "ActuatorCommand")
      .def_readonly("pose", &ActuatorCommand::pose)
      .def_property_readonly("leg_lengths",
                             [](const ActuatorCommand& a) {
                               LegVector v;
                               for (int i = 0; i < kLegs; ++i) v[i] = a.legs[i].length;
                               return v;
                             })
      .def_readonly("limited", &ActuatorCommand::limited);

  py::class_<Chain>(m, "Chain")
      .def(py::init<const std::string&, const std::string&, const std::string&, const std::string&,
                    const std::string&>(),
           py::arg("algorithm"), py::arg("preprocess"), py::arg("platform"), py::arg("config_path"),
           py::arg("config_text"))
      .def("tick", &Chain::tick, py::arg("sample"), py::return_value_policy::copy)
      .def("reset", &Chain::reset)
      .def_property_readonly("output", &Chain::output, py::return_value_policy::copy)
      .def_property_readonly("sample_time", [](const Chain& c) { return c.config().sample_time; })
      .def_property_readonly(
          "algorithm", [](const Chain& c) { return std::string(c.chain().algorithm().name()); })
      .def_property_readonly(
          "preprocess",
          [](const Chain& c) { return std::string(to_string(c.config().preprocessing.mode)); })
      .def_property_readonly("platform", [](const Chain& c) { return c.platform().limits.name; })
      .def_property_readonly("has_hexapod",
                             [](const Chain& c) { return c.platform().hexapod.has_value(); })
      .def_property_readonly("warnings", &Chain::warnings);

  py::class_<OfflineRun, std::shared_ptr<OfflineRun>>(m, "OfflineRun")
      .def_property_readonly("metrics_json", [](const OfflineRun& r) { return r.metrics_text; })
      .def_property_readonly("warnings", [](const OfflineRun& r) { return r.warnings; })
      .def_property_readonly("drive", [](const OfflineRun& r) { return r.run.drive_name; })
      .def_property_readonly("algorithm",
                             [](const OfflineRun& r) { return r.run.settings.algorithm; })
      .def_property_readonly(
          "preprocess",
          [](const OfflineRun& r) {
            return std::string(to_string(r.run.settings.config.preprocessing.mode));
          })
      .def_property_readonly("platform",
                             [](const OfflineRun& r) { return r.run.settings.platform.name; })
      .def_property_readonly("sample_time",
                             [](const OfflineRun& r) { return r.run.settings.config.sample_time; })
      .def_property_readonly("ticks", [](const OfflineRun& r) { return r.run.ticks.size(); })
      .def("trajectory_columns", &trajectory_columns);

  m.def("run_offline", &run_offline_py, py::arg("scenario"), py::arg("input"), py::arg("algorithm"),
        py::arg("preprocess"), py::arg("platform"), py::arg("config_path"), py::arg("config_text"),
        py::arg("bound"));

  m.def(
      "drive_samples",
      [](const std::string& scenario, const std::string& input, const std::string& config_path,
         const std::string& config_text) {
        std::vector<std::string> warnings;
        Drive d;
        {
          py::gil_scoped_release release;
          const RunConfiguration c = configuration_of(config_path, config_text, warnings);
          d = input.empty()
                  ? load_scenario_drive(scenario.empty() ? "double-s" : scenario, c.sample_time)
                  : load_log_drive(input, c.sample_time, c.input.max_gap);
        }
        return py::make_tuple(d.name, d.samples);
      },
      py::arg("scenario"), py::arg("input"), py::arg("config_path"), py::arg("config_text"));

  m.def("scenarios", [] {
    py::list out;
    for (const ScenarioInfo& s : scenario_catalogue()) {
      py::dict d;
      d["name"] = s.name;
      d["description"] = s.description;
      d["duration_s"] = s.duration_s;
      out.append(d);
    }
    return out;
  });
  m.def("platform_presets", &all_platform_preset_names);
  m.def("hexapod_presets", &hexapod_preset_names);
  m.def(
      "platform_limits",
      [](const std::string& p) {
        const PlatformDescription d = resolve_platform_description(p);
        return py::make_tuple(d.limits.name, axis_limits_dict(d.limits), d.hexapod.has_value(),
                              platform_to_toml(d));
      },
      py::arg("preset_or_file"));
  m.def("default_config_toml", [] { return to_toml(default_configuration()); });

  py::class_<HexapodKinematics>(m, "HexapodKinematics")
      .def(py::init([](const std::string& p) { return HexapodKinematics(hexapod_of(p)); }),
           py::arg("preset_or_file"))
      .def_property_readonly("name", [](const HexapodKinematics& h) { return h.geometry().name; })
      .def_property_readonly(
          "base_joints",
          [](const HexapodKinematics& h) { return joints(h.geometry().base_joints); })
      .def_property_readonly(
          "platform_joints",
          [](const HexapodKinematics& h) { return joints(h.geometry().platform_joints); })
      .def_property_readonly("motion_reference_point",
                             [](const HexapodKinematics& h) {
                               return Eigen::Vector3d(h.geometry().motion_reference_point);
                             })
      .def_property_readonly("neutral_height",
                             [](const HexapodKinematics& h) { return h.geometry().neutral_height; })
      .def_property_readonly(
          "park", [](const HexapodKinematics& h) { return PoseVector(h.geometry().park); })
      .def_property_readonly("strokes",
                             [](const HexapodKinematics& h) {
                               Eigen::Matrix<double, kLegs, 2, Eigen::RowMajor> s;
                               for (int i = 0; i < kLegs; ++i)
                                 s.row(i) << h.geometry().actuators[i].min_length,
                                     h.geometry().actuators[i].max_length;
                               return s;
                             })
      .def_property_readonly(
          "neutral_lengths",
          [](const HexapodKinematics& h) { return LegVector(h.neutral_lengths()); })
      .def(
          "leg_lengths",
          [](const HexapodKinematics& h, const Array& poses) {
            return per_pose(poses, [&](const PoseVector& q) { return h.leg_lengths(q); });
          },
          py::arg("pose"))
      .def(
          "jacobian",
          [](const HexapodKinematics& h, const Array& pose) {
            return Eigen::Matrix<double, kLegs, 6, Eigen::RowMajor>(h.jacobian(pose_from(pose)));
          },
          py::arg("pose"))
      .def(
          "forward",
          [](const HexapodKinematics& h, const Array& lengths, const Array& guess,
             int max_iterations, double tolerance) {
            const HexapodKinematics::Forward f =
                h.forward(pose_from(lengths), pose_from(guess), max_iterations, tolerance);
            return py::make_tuple(PoseVector(f.pose), f.converged, f.iterations, f.residual);
          },
          py::arg("lengths"), py::arg("guess"), py::arg("max_iterations") = 30,
          py::arg("tolerance") = 1e-12)
      .def(
          "reachable",
          [](const HexapodKinematics& h, const Array& pose) {
            return reachable(h, pose_from(pose));
          },
          py::arg("pose"))
      .def("single_axis_ranges", [](const HexapodKinematics& h) {
        const WorkspaceRanges r = single_axis_ranges(h);
        py::dict d;
        for (int a = 0; a < kAxes; ++a)
          d[kAxisNames[static_cast<std::size_t>(a)]] = py::make_tuple(
              r[static_cast<std::size_t>(a)].min, r[static_cast<std::size_t>(a)].max);
        return d;
      });
}
