#include "cli.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <string_view>

#include "mpcue/config/configuration.hpp"
#include "mpcue/config/platform_file.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/report/bound_report.hpp"
#include "mpcue/report/results_table.hpp"
#include "mpcue/report/run_report.hpp"
#include "mpcue/report/workspace_report.hpp"
#include "mpcue/run/drive.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/run/run_bound.hpp"
#include "mpcue/run/run_evaluation.hpp"
#include "mpcue/signals/units.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/vehicle/scenarios.hpp"
#include "mpcue/version.hpp"
#include "report_python.hpp"
#include "serve.hpp"

#include <unistd.h>

namespace mpcue {
namespace {

// Exit codes (README, "Command line"): 0 done, 1 an error in a file, a setting or while running,
// 2 a command-line usage error, 3 a command left the platform limits (a bug).
constexpr int kUsageError = 2;

struct RunOptions {
  std::string scenario;
  std::string input;
  std::vector<std::string> algorithms;
  std::vector<std::string> preprocess;
  std::string platform = "generic-mid";
  std::string config;
  std::string out = "out";
  std::string dump_qp;
  int dump_every = 100;
  std::string lap_memory;  // the MPC's lap memory kept between drives (docs/mpc.md)
  bool quiet = false;
  bool bound = false;  // also the achievable bound and the gap closed (docs/bound.md)
  bool plots = true;   // figures and report.html, drawn by Python (report_python.hpp)
};

// The progress line of `mpcue run`: on stderr when it is a terminal, never with --quiet;
// MPCUE_PROGRESS=1 forces it (any other value but 0), MPCUE_PROGRESS=0 turns it off.
bool progress_wanted(bool quiet) {
  if (quiet) return false;
  if (const char* forced = std::getenv("MPCUE_PROGRESS")) return std::string_view(forced) != "0";
  return isatty(STDERR_FILENO) != 0;
}

// One line refreshed in place (\r) at most four times a second, cleared at the end of the run.
RunProgress progress_line(const std::string& label, double sample_time,
                          std::chrono::steady_clock::time_point start) {
  RunProgress p;
  p.every = 100;
  p.report = [label, sample_time, start,
              last = std::optional<std::chrono::steady_clock::time_point>{}](
                 std::size_t done, std::size_t total) mutable {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && last && now - *last < std::chrono::milliseconds(250)) return;
    last = now;
    const std::string line = fmt::format(
        "  {:<22} {:3.0f} %  {:.1f} of {:.1f} s simulated  {:.1f} s elapsed", label,
        100.0 * static_cast<double>(done) / static_cast<double>(total),
        static_cast<double>(done) * sample_time, static_cast<double>(total) * sample_time,
        std::chrono::duration<double>(now - start).count());
    std::cerr << '\r' << line;
    if (done == total) std::cerr << '\r' << std::string(line.size(), ' ') << '\r';
    std::cerr.flush();
  };
  return p;
}

// The bound's progress on the same line: its QPs solved (one per channel and target).
BoundProgress bound_progress_line(const std::string& label,
                                  std::chrono::steady_clock::time_point start) {
  return [label, start](int done, int total) {
    const std::string line = fmt::format(
        "  {:<22} bound: {:2d} of {} whole-drive QPs  {:.1f} s elapsed", label, done, total,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::cerr << '\r' << line;
    if (done == total) std::cerr << '\r' << std::string(line.size(), ' ') << '\r';
    std::cerr.flush();
  };
}

// The drive of --scenario or --input (double-s when neither is given).
Drive load_drive(const std::string& scenario, const std::string& input,
                 const RunConfiguration& config) {
  if (!scenario.empty() && !input.empty())
    throw std::invalid_argument("give --scenario or --input, not both");
  return input.empty()
             ? load_scenario_drive(scenario.empty() ? "double-s" : scenario, config.sample_time)
             : load_log_drive(input, config.sample_time, config.input.max_gap);
}

// A command-line number checked against its valid range (check_setting, the same rules as the
// configuration's keys): a usage error (exit code 2) outside it, a warning when implausible.
CLI::Validator setting_range(std::string option, const SettingRange& range) {
  return CLI::Validator(
      [option, range](std::string& text) -> std::string {
        double v = 0.0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        std::vector<std::string> warnings;
        try {
          check_setting("", "", v, range, 0.0, &warnings);
        } catch (const ConfigError& e) {
          return e.what();  // CLI11 puts the option's name in front
        }
        for (const std::string& w : warnings)
          std::cerr << "mpcue: warning: " << option << " " << w << "\n";
        return "";
      },
      "");
}

// CLI11's message for a usage error, on one line (the README promises one line).
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// ", 99 rows with a repeated time stamp merged, resampled ..." for the drive's summary line.
std::string drive_notes(const Drive& d) {
  std::string notes;
  if (d.repeated_time_samples)
    notes += fmt::format(", {} rows with a repeated time stamp merged (the last kept)",
                         d.repeated_time_samples);
  if (d.non_finite_time_samples)
    notes += fmt::format(", {} rows with a non-finite time dropped", d.non_finite_time_samples);
  if (d.decimated)
    notes += ", anti-alias filtered to the control rate";
  else if (d.resampled)
    notes += ", interpolated to the control rate";
  return notes;
}

int run_command(const RunOptions& o) {
  RunConfiguration config =
      o.config.empty() ? default_configuration() : load_configuration(o.config);
  const PlatformDescription description = resolve_platform_description(o.platform);
  const PlatformLimits& platform = description.limits;
  const Drive drive = load_drive(o.scenario, o.input, config);
  // Replaced values change what is cued: say so, one line per column (docs/input-format.md).
  for (const NonFiniteColumn& c : drive.non_finite_columns)
    std::cerr << fmt::format(
        "mpcue: warning: {}: column '{}' has {} non-finite values of {}, replaced by the last "
        "finite value\n",
        o.input, c.name, c.count, drive.source_samples);

  std::vector<std::string> algorithms = o.algorithms;
  if (algorithms.empty()) algorithms = {"washout", "mpc"};
  for (const std::string& a : algorithms)
    (void)make_algorithm(a, config, platform);  // fail early on a bad name
  std::vector<PreprocessingMode> modes;
  for (const std::string& p : o.preprocess) {
    if (p == "both") {
      modes = {PreprocessingMode::kBaseline, PreprocessingMode::kSideSlip};
      break;
    }
    modes.push_back(preprocessing_mode_from_string(p));
  }
  const bool compare = o.preprocess.empty() && o.algorithms.empty() && o.config.empty();
  if (modes.empty())
    modes = compare ? std::vector<PreprocessingMode>{PreprocessingMode::kBaseline,
                                                     PreprocessingMode::kSideSlip}
                    : std::vector<PreprocessingMode>{config.preprocessing.mode};

  const std::filesystem::path out(o.out);
  const bool several = algorithms.size() * modes.size() > 1;
  if (!o.lap_memory.empty() && several)
    throw std::invalid_argument(
        "--lap-memory takes one run: give --algorithm mpc and one --preprocess");
  if (!o.quiet)
    std::cout << fmt::format("mpcue: drive '{}' ({} samples, {:.1f} s{}), platform '{}'\n",
                             drive.name, drive.samples.size(),
                             drive.samples.size() * config.sample_time, drive_notes(drive),
                             platform.name);
  std::vector<RunResult> runs;
  std::vector<RunMetrics> metrics;
  std::map<PreprocessingMode, AchievableBound> bounds;
  const bool show_progress = progress_wanted(o.quiet);
  for (const std::string& algorithm : algorithms) {
    for (PreprocessingMode mode : modes) {
      RunSettings settings;
      settings.algorithm = algorithm;
      settings.config = config;
      settings.config.preprocessing.mode = mode;
      settings.platform = platform;
      settings.hexapod = description.hexapod;
      if (!o.dump_qp.empty() && algorithm == "mpc")
        settings.dump_qp_dir =
            (std::filesystem::path(o.dump_qp) / variant_name(algorithm, mode)).string();
      settings.dump_every = o.dump_every;
      settings.lap_memory = o.lap_memory;
      const auto start = std::chrono::steady_clock::now();
      std::optional<RunProgress> progress;
      if (show_progress)
        progress = progress_line(variant_name(algorithm, mode), config.sample_time, start);
      runs.push_back(run_offline(drive, settings, progress ? &*progress : nullptr));
      metrics.push_back(evaluate_run(runs.back()));
      if (o.bound) {
        // One bound per pre-processing mode: the tracking target depends on it, not on the
        // algorithm.
        auto known = bounds.find(mode);
        if (known == bounds.end()) {
          const BoundProgress bound_progress =
              show_progress ? bound_progress_line(variant_name(algorithm, mode), start)
                            : BoundProgress{};
          known = bounds.emplace(mode, drive_bound(runs.back(), bound_progress)).first;
        }
        metrics.back().bound = run_bound(runs.back(), known->second);
      }
      const std::filesystem::path dir = several ? out / variant_name(algorithm, mode) : out;
      write_run_outputs(runs.back(), metrics.back(), dir);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!o.quiet)
        std::cout << fmt::format("  {:<22} {:.2f} s  -> {}\n", variant_name(algorithm, mode),
                                 seconds, dir.string());
      if (!o.quiet && !o.lap_memory.empty())
        std::cout << fmt::format(
            "  lap memory {}: {}, {}\n", o.lap_memory,
            runs.back().lap_memory_loaded ? "read before the drive" : "no file yet",
            runs.back().lap_memory_saved ? "this drive's lap written"
                                         : "no lap closed, not written");
      if (!o.quiet && metrics.back().bound)
        print_bound_table(std::cout, *metrics.back().bound, true);
    }
  }
  if (o.plots) {
    // One Python process draws every figure and report.html: each run's, and with several runs
    // the comparisons in OUT (Figs. 5-7 per algorithm, the MPC's unprefixed; docs/outputs.md).
    std::vector<std::string> args{"run", out.string()};
    if (several) {
      args.push_back("--variants");
      for (const RunResult& r : runs)
        args.push_back(variant_name(r.settings.algorithm, r.settings.config.preprocessing.mode));
    }
    if (o.quiet) args.push_back("--quiet");
    (void)detail::draw_report(args);
  }
  if (!o.quiet) print_results_table(std::cout, runs, metrics);
  for (const RunMetrics& m : metrics)
    if (m.limit_violations != 0 || m.non_finite_commands != 0 || m.actuator_violations != 0) {
      std::cerr << "mpcue: error: a command left the platform limits (a bug: please report it)\n";
      return 3;
    }
  return 0;
}

struct BoundOptions {
  std::string scenario, input, preprocess, platform = "generic-mid", config, out;
  bool tilt_trade_off = false;
  bool quiet = false;
};

// `mpcue bound`: the drive's targets from a (cheap) washout run, whose own figures are not
// shown: the targets do not depend on the algorithm.
int bound_command(const BoundOptions& o) {
  RunConfiguration config =
      o.config.empty() ? default_configuration() : load_configuration(o.config);
  if (!o.preprocess.empty())
    config.preprocessing.mode = preprocessing_mode_from_string(o.preprocess);
  const PlatformDescription description = resolve_platform_description(o.platform);
  const Drive drive = load_drive(o.scenario, o.input, config);
  RunSettings settings;
  settings.algorithm = "washout";
  settings.config = config;
  settings.platform = description.limits;
  settings.hexapod = description.hexapod;
  const auto start = std::chrono::steady_clock::now();
  const bool show_progress = progress_wanted(o.quiet);
  const std::string label = fmt::format("{} {}", drive.name, to_string(config.preprocessing.mode));
  std::optional<RunProgress> progress;
  if (show_progress) progress = progress_line(label, config.sample_time, start);
  const RunResult run = run_offline(drive, settings, progress ? &*progress : nullptr);
  // The tilt trade-off (docs/bound.md) only when asked: its 16 QPs more than double the time.
  const RunBound bound = run_bound(
      run, drive_bound(run, show_progress ? bound_progress_line(label, start) : BoundProgress{},
                       o.tilt_trade_off ? std::span<const double>(kTiltTradeOffWeights)
                                        : std::span<const double>{}));
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const std::filesystem::path path = std::filesystem::path(o.out) / "bound.json";
    std::ofstream f(path);
    if (!(f << bound_json(bound))) throw std::runtime_error("cannot write " + path.string());
  }
  if (!o.quiet) {
    std::cout << fmt::format(
        "mpcue: achievable bound of '{}' ({} samples, {:.1f} s{}), platform '{}', {} "
        "pre-processing: {:.2f} s\n",
        drive.name, drive.samples.size(), drive.samples.size() * config.sample_time,
        drive_notes(drive), description.limits.name, to_string(config.preprocessing.mode),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    std::cout << "  perceived RMSE (linear model; joint: the per-channel optima as one motion, "
                 "full kinematics; docs/bound.md)\n";
    print_bound_table(std::cout, bound, false);
  }
  return 0;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{
      "mpcue: real-time motion cueing (MPC with side-slip dynamics, Bruschetta et al. DSC 2018).\n"
      "Turns a vehicle's motion into platform motion that feels the same and stays inside the\n"
      "platform's workspace. With no command, runs `mpcue run`.",
      "mpcue"};
  app.set_version_flag("--version", std::string("mpcue ") + kVersion);
  app.require_subcommand(0, 1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Cue a drive offline and write trajectory.csv, metrics.json, config.toml, the figures and\n"
      "report.html (drawn by Python with matplotlib, docs/outputs.md). With no options: the\n"
      "double-s scenario, washout and MPC, each with baseline and side-slip pre-processing, into "
      "./out/.");
  run_cmd->add_option("--scenario", run.scenario,
                      "built-in scenario (see `mpcue scenarios`); default double-s");
  run_cmd
      ->add_option("--input", run.input,
                   "vehicle log: mpcue CSV schema or TORCS CSV (told apart by the header)")
      ->check(CLI::ExistingFile);
  run_cmd
      ->add_option("--algorithm", run.algorithms,
                   "cueing algorithm(s): washout, mpc (comma-separated; default both)")
      ->delimiter(',');
  run_cmd
      ->add_option("--preprocess", run.preprocess,
                   "baseline | side-slip | both (Table 1) | vehicle (the unscaled vehicle) "
                   "(default: the config's, side-slip)")
      ->delimiter(',')
      ->check(CLI::IsMember({"baseline", "side-slip", "both", "vehicle"}));
  run_cmd
      ->add_option("--platform", run.platform,
                   "platform preset (see `mpcue platforms`) or TOML file")
      ->capture_default_str();
  run_cmd
      ->add_option("--config", run.config,
                   "TOML configuration (see `mpcue config`); missing keys keep defaults")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out, "output directory")->capture_default_str();
  run_cmd->add_option(
      "--dump-qp", run.dump_qp,
      "MPC: write the QPs of every K-th tick and of the slowest tick into this directory "
      "(solver dump format, docs/solver.md)");
  run_cmd->add_option("--lap-memory", run.lap_memory,
                      "the MPC's lap memory kept between drives: read from FILE before the drive "
                      "when it exists, this drive's lap written there after it (docs/mpc.md)");
  run_cmd->add_option("--dump-every", run.dump_every, "K for --dump-qp (0: only the slowest tick)")
      ->check(setting_range("--dump-every", {.min = 0.0, .max = 1e9, .unit = "ticks"}))
      ->capture_default_str();
  run_cmd->add_flag("--quiet,-q", run.quiet, "print nothing but errors");
  run_cmd->add_flag("!--no-plots", run.plots,
                    "write no figures and no report.html (only the CSV, JSON and TOML files): "
                    "no Python is started");
  run_cmd->add_flag("--bound", run.bound,
                    "also the achievable bound per channel and the share of its gap each run "
                    "closed (metrics.json \"bound\", docs/bound.md)");

  BoundOptions bound;
  CLI::App* bound_cmd = app.add_subcommand(
      "bound",
      "The achievable bound of a drive: per channel, the least perceived RMSE any algorithm\n"
      "could reach inside the MPC's limits knowing the whole drive, against the pre-processed\n"
      "reference (tracking) and the unscaled vehicle (fidelity); docs/bound.md.");
  bound_cmd->add_option("--scenario", bound.scenario, "built-in scenario; default double-s");
  bound_cmd->add_option("--input", bound.input, "vehicle log (mpcue CSV or TORCS CSV)")
      ->check(CLI::ExistingFile);
  bound_cmd
      ->add_option("--preprocess", bound.preprocess,
                   "baseline | side-slip | vehicle (default: the config's, side-slip)")
      ->check(CLI::IsMember({"baseline", "side-slip", "vehicle"}));
  bound_cmd->add_option("--platform", bound.platform, "platform preset or TOML file")
      ->capture_default_str();
  bound_cmd->add_option("--config", bound.config, "TOML configuration")->check(CLI::ExistingFile);
  bound_cmd->add_option("--out", bound.out, "also write bound.json into this directory");
  bound_cmd->add_flag("--tilt-trade-off", bound.tilt_trade_off,
                      "also trace f_x's and f_y's tracking against the omega_y and omega_x "
                      "fidelity their tilt costs (bound.json \"tilt_trade_off\", docs/bound.md)");
  bound_cmd->add_flag("--quiet,-q", bound.quiet, "print nothing but errors");

  CLI::App* scenarios_cmd = app.add_subcommand("scenarios", "List the built-in driving scenarios.");
  std::string show_platform;
  CLI::App* platforms_cmd =
      app.add_subcommand("platforms", "List the platform presets, or print one as TOML.");
  platforms_cmd->add_option("--show", show_platform,
                            "print this preset in the TOML form --platform reads");
  std::string workspace_platform = "generic-hexapod", workspace_out = "out";
  CLI::App* workspace_cmd = app.add_subcommand(
      "workspace",
      "Print a hexapod's reachable ranges per axis and the boxes reachable in combination, and\n"
      "plot the reachable set in the surge-pitch and sway-roll planes into --out (CSV; PNG and\n"
      "SVG drawn by Python with matplotlib).");
  workspace_cmd
      ->add_option("--platform", workspace_platform, "hexapod preset or TOML file with [hexapod]")
      ->capture_default_str();
  workspace_cmd->add_option("--out", workspace_out, "output directory")->capture_default_str();
  std::vector<std::string> workspace_combination;
  bool workspace_plots = true;
  workspace_cmd->add_flag("!--no-plots", workspace_plots, "write no figures: no Python is started");
  workspace_cmd
      ->add_option("--combination", workspace_combination,
                   "also the box reachable with these axes together, e.g. x,pitch,roll (axes: x, "
                   "y, z, roll, pitch, yaw)")
      ->delimiter(',');
  ServeOptions serve_options;
  CLI::App* serve_cmd = app.add_subcommand(
      "serve",
      "Real-time motion server: simulator telemetry in over UDP, the cueing chain at a fixed "
      "rate,\n"
      "platform commands out over UDP (docs/protocol.md). Parks the platform on SIGINT/SIGTERM.");
  serve_cmd->add_option("--listen", serve_options.listen, "telemetry in, HOST:PORT")
      ->capture_default_str();
  serve_cmd->add_option("--send", serve_options.send, "output packets to HOST:PORT")
      ->capture_default_str();
  serve_cmd->add_option("--source", serve_options.source,
                        "accept telemetry only from this IPv4 host");
  serve_cmd->add_option("--control", serve_options.control,
                        "control port HOST:PORT (text datagrams: park, resume, stop, quit)");
  serve_cmd->add_option("--control-source", serve_options.control_sources,
                        "also obey control commands from these IPv4 hosts (always: 127.0.0.1; "
                        "others are refused and counted)");
  serve_cmd
      ->add_option("--format", serve_options.server.format,
                   fmt::format("telemetry format: {}", fmt::join(telemetry_format_names(), ", ")))
      ->capture_default_str();
  serve_cmd->add_option("--rate", serve_options.rate, "control rate, Hz, in [10, 2000]")
      ->check(setting_range("--rate", {.min = 10.0, .max = 2000.0, .unit = "Hz"}))
      ->capture_default_str();
  serve_cmd->add_option("--output-rate", serve_options.output_rate,
                        "output packets per second, a whole multiple of --rate (e.g. 1000): "
                        "between control ticks the last command is carried forward with its "
                        "velocity and acceleration (default: --rate)");
  serve_cmd->add_option("--algorithm", serve_options.algorithm, "washout or mpc")
      ->capture_default_str();
  serve_cmd->add_option("--platform", serve_options.platform, "platform preset or TOML file")
      ->capture_default_str();
  serve_cmd->add_option("--config", serve_options.config, "TOML configuration")
      ->check(CLI::ExistingFile);
  serve_cmd->add_option("--lap-memory", serve_options.lap_memory,
                        "the MPC's lap memory kept between sessions: read from FILE at the start "
                        "when it exists, written there when the server stops (docs/mpc.md)");
  serve_cmd
      ->add_option("--input-timeout", serve_options.server.input_timeout,
                   "s without valid telemetry before washing out to neutral, in (0, 60]")
      ->check(setting_range("--input-timeout",
                            {.min = 0.0,
                             .max = 60.0,
                             .min_open = true,
                             .warn_min = 0.02,
                             .warn_max = 2.0,
                             .warn_why = "the rig washes out on every jitter, or keeps cueing "
                                         "stale telemetry for seconds",
                             .unit = "s"}))
      ->capture_default_str();
  serve_cmd
      ->add_option("--park-after", serve_options.server.park_after,
                   "s without valid telemetry before a hexapod parks, in (0, 3600] and at "
                   "least --input-timeout")
      ->check(setting_range("--park-after",
                            {.min = 0.0,
                             .max = 3600.0,
                             .min_open = true,
                             .warn_min = 0.5,
                             .warn_max = 120.0,
                             .warn_why = "the rig parks on a short hiccup, or stays raised "
                                         "minutes after the simulator stopped",
                             .unit = "s"}))
      ->capture_default_str();
  serve_cmd
      ->add_option("--pause-after", serve_options.server.pause_after,
                   "s the simulator's paused flag must last before the platform washes out and "
                   "a hexapod parks (shorter: cued as not paused), 0 .. --park-after")
      ->capture_default_str();
  serve_cmd->add_option("--duration", serve_options.duration,
                        "s, then park and exit (default: run until a signal)");
  serve_cmd->add_option("--status-json", serve_options.status_json,
                        "JSON status lines, one a second, to this file (- for standard output)");
  serve_cmd->add_option("--controller-output", serve_options.controller_output,
                        "TOML file: frames for a motion controller (template or preset) over "
                        "serial or UDP, besides the output packets (docs/controller-output.md)");
  serve_cmd->add_flag("--quiet,-q", serve_options.quiet, "no console status line");
  serve_cmd->add_option("--http", serve_options.http,
                        "live view in a browser on [HOST:]PORT (HOST default 127.0.0.1; "
                        "docs/live-view.md)");
  serve_cmd->add_flag("--realtime", serve_options.realtime,
                      "lock memory (mlockall) and run the loop under SCHED_FIFO; needs root or "
                      "CAP_SYS_NICE");
  serve_cmd
      ->add_option("--rt-priority", serve_options.realtime_priority,
                   "SCHED_FIFO priority with --realtime, 1..99")
      ->capture_default_str();
  std::string config_out;
  CLI::App* config_cmd =
      app.add_subcommand("config", "Print every tunable parameter with its default, as TOML.");
  config_cmd->add_option("--out", config_out, "write to this file instead of standard output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line and one exit code for every usage error (CLI11's own are 105-114).
    std::cerr << "mpcue: error: " << one_line(e.what()) << " (see mpcue --help)\n";
    return kUsageError;
  }
  try {
    if (*scenarios_cmd) {
      for (const ScenarioInfo& s : scenario_catalogue())
        std::cout << fmt::format("{:<14}{:>6.1f} s  {}\n", s.name, s.duration_s, s.description);
      return 0;
    }
    if (*platforms_cmd) {
      if (!show_platform.empty()) {
        std::cout << platform_to_toml(resolve_platform_description(show_platform));
        return 0;
      }
      // One line per preset: its kind and main travel (the Cartesian box the cueing algorithms
      // use, m and deg; for a hexapod also its legs' stroke), so a rig can be picked by size.
      const auto range = [](const AxisLimits& a, double scale, int digits) {
        const double lo = a.min_position * scale, hi = a.max_position * scale;
        if (std::abs(lo + hi) <= 0.5 * std::pow(10.0, -digits))
          return fmt::format("±{:.{}f}", hi, digits);
        return fmt::format("{:+.{}f}/{:+.{}f}", lo, digits, hi, digits);
      };
      const auto hexapods = hexapod_preset_names();
      for (const std::string& name : all_platform_preset_names()) {
        const PlatformLimits box = platform_preset(name);
        const bool hexapod = std::find(hexapods.begin(), hexapods.end(), name) != hexapods.end();
        std::string line = fmt::format("{:<15} {:<8} ", name, hexapod ? "hexapod" : "box");
        for (int a = 0; a < 3; ++a)
          line += fmt::format("{} {} ", kAxisNames[static_cast<std::size_t>(a)],
                              range(box.axes[static_cast<std::size_t>(a)], 1.0, 3));
        line += "m, ";
        for (int a = 3; a < kAxes; ++a)
          line += fmt::format("{} {} ", kAxisNames[static_cast<std::size_t>(a)],
                              range(box.axes[static_cast<std::size_t>(a)], rad_to_deg(1.0), 1));
        line += "deg";
        if (hexapod) {
          const HexapodGeometry g = hexapod_preset(name);
          double shortest = g.actuators[0].min_length, longest = g.actuators[0].max_length;
          for (const ActuatorLimits& leg : g.actuators) {
            shortest = std::min(shortest, leg.min_length);
            longest = std::max(longest, leg.max_length);
          }
          line += fmt::format(", legs {:.3f}-{:.3f} m", shortest, longest);
        }
        std::cout << line << '\n';
      }
      return 0;
    }
    if (*workspace_cmd) {
      std::cout << write_workspace_report(resolve_platform_description(workspace_platform),
                                          workspace_out, workspace_combination);
      if (workspace_plots) (void)detail::draw_report({"workspace", workspace_out});
      return 0;
    }
    if (*bound_cmd) return bound_command(bound);
    if (*serve_cmd) return serve(serve_options);
    if (*config_cmd) {
      const std::string text = to_toml(default_configuration());
      if (config_out.empty()) {
        std::cout << text;
      } else {
        std::ofstream f(config_out);
        if (!(f << text)) throw std::runtime_error("cannot write " + config_out);
      }
      return 0;
    }
    return run_command(run);
  } catch (const std::exception& e) {
    std::cerr << "mpcue: error: " << one_line(e.what()) << "\n";
    return 1;
  }
}

}  // namespace mpcue
