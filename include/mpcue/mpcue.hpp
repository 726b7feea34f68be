#pragma once
// The whole mpcue library in one include: every public header, stage by stage in the direction
// data flows (CMakeLists.txt, MPCUE_STAGES). Include single headers to keep builds lean; this one
// is for quick starts, bindings and checks (tests/app/test_umbrella_header.cpp: it names every
// public header).

#include "mpcue/types.hpp"
#include "mpcue/version.hpp"

// signals: filters, LTI systems, attitude, units
#include "mpcue/signals/attitude.hpp"
#include "mpcue/signals/filters.hpp"
#include "mpcue/signals/lti.hpp"
#include "mpcue/signals/units.hpp"

// perception: the vestibular models (otolith, canal)
#include "mpcue/perception/vestibular.hpp"

// vehicle: the built-in single-track vehicle, driver and scenarios
#include "mpcue/vehicle/anti_alias_decimator.hpp"
#include "mpcue/vehicle/gt_car_parameters.hpp"
#include "mpcue/vehicle/magic_formula_tyre.hpp"
#include "mpcue/vehicle/path.hpp"
#include "mpcue/vehicle/path_following_driver.hpp"
#include "mpcue/vehicle/scenarios.hpp"
#include "mpcue/vehicle/simulation.hpp"
#include "mpcue/vehicle/single_track_model.hpp"
#include "mpcue/vehicle/speed_profile.hpp"

// platform: limits, presets, final limiter, hexapod, actuator envelope, supervisor, the platform
// output stage
#include "mpcue/platform/actuator_envelope.hpp"
#include "mpcue/platform/braking_envelope.hpp"
#include "mpcue/platform/final_limiter.hpp"
#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/intervention_counter.hpp"
#include "mpcue/platform/limits.hpp"
#include "mpcue/platform/motion_supervisor.hpp"
#include "mpcue/platform/platform_description.hpp"
#include "mpcue/platform/platform_output.hpp"
#include "mpcue/platform/presets.hpp"
#include "mpcue/platform/workspace.hpp"

// solver: the structure-exploiting QP solver (dual active set and Riccati interior point)
#include "mpcue/solver/qp_dump.hpp"
#include "mpcue/solver/qp_problem.hpp"
#include "mpcue/solver/qp_settings.hpp"
#include "mpcue/solver/qp_solution.hpp"
#include "mpcue/solver/qp_solver.hpp"
#include "mpcue/solver/riccati_qp.hpp"
#include "mpcue/solver/stage_vectors.hpp"

// cueing: input validation, pre-processing (eqs. 12-14), classical washout, the MPC and its leg
// constraints, the chain
#include "mpcue/cueing/algorithm_factory.hpp"
#include "mpcue/cueing/classical_washout.hpp"
#include "mpcue/cueing/cueing_algorithm.hpp"
#include "mpcue/cueing/input_validation.hpp"
#include "mpcue/cueing/leg_constraints.hpp"
#include "mpcue/cueing/linear_guess.hpp"
#include "mpcue/cueing/motion_cueing_chain.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/cueing/mpc_model.hpp"
#include "mpcue/cueing/preprocessing.hpp"
#include "mpcue/cueing/solver_diagnostics.hpp"
#include "mpcue/cueing/track_preview.hpp"

// evaluation: kinematics at the head, the perception a run is judged by, metrics, the achievable
// bound
#include "mpcue/evaluation/achievable_bound.hpp"
#include "mpcue/evaluation/evaluation_perception.hpp"
#include "mpcue/evaluation/kinematics.hpp"
#include "mpcue/evaluation/laps.hpp"
#include "mpcue/evaluation/metrics.hpp"
#include "mpcue/evaluation/run_metrics.hpp"

// telemetry: real-time telemetry: native protocol, simulator formats, the UDP socket
#include "mpcue/telemetry/beamng.hpp"
#include "mpcue/telemetry/decode_status.hpp"
#include "mpcue/telemetry/forza.hpp"
#include "mpcue/telemetry/native_protocol.hpp"
#include "mpcue/telemetry/telemetry_adapter.hpp"
#include "mpcue/telemetry/telemetry_sample.hpp"
#include "mpcue/telemetry/torcs.hpp"
#include "mpcue/telemetry/udp_socket.hpp"

// logs: vehicle logs, CSV tables, TORCS import
#include "mpcue/logs/csv_table.hpp"
#include "mpcue/logs/file_io.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/logs/vehicle_log.hpp"

// config: TOML configuration and platform files
#include "mpcue/config/configuration.hpp"
#include "mpcue/config/controller_output_file.hpp"
#include "mpcue/config/platform_file.hpp"

// run: drives and the offline run
#include "mpcue/run/drive.hpp"
#include "mpcue/run/lap_memory_file.hpp"
#include "mpcue/run/offline_run.hpp"
#include "mpcue/run/run_bound.hpp"
#include "mpcue/run/run_evaluation.hpp"

// report: output writers (the figures' data), workspace report, results table
#include "mpcue/report/bound_report.hpp"
#include "mpcue/report/results_table.hpp"
#include "mpcue/report/run_report.hpp"
#include "mpcue/report/workspace_report.hpp"

// server: the real-time motion server
#include "mpcue/server/control_port.hpp"
#include "mpcue/server/controller_frame.hpp"
#include "mpcue/server/controller_output.hpp"
#include "mpcue/server/input_guards.hpp"
#include "mpcue/server/live_frame.hpp"
#include "mpcue/server/live_view.hpp"
#include "mpcue/server/loop_statistics.hpp"
#include "mpcue/server/motion_server.hpp"
#include "mpcue/server/output_link.hpp"
#include "mpcue/server/real_time.hpp"
#include "mpcue/server/status_reporter.hpp"
#include "mpcue/server/telemetry_input.hpp"
