// End to end through the real CLI with hexapod platforms: legs in trajectory.csv inside the
// actuator limits, actuator metrics, the workspace command, and hexapod platform files.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "mpcue/config/platform_file.hpp"
#include "mpcue/cueing/mpc_cueing.hpp"
#include "mpcue/platform/presets.hpp"

#include "cli_runner.hpp"
#include "support/hexapod_truth.hpp"

namespace {

namespace fs = std::filesystem;

using mpcue::cli_test::Outcome;
using mpcue::cli_test::read_csv;
using mpcue::cli_test::read_json;
using mpcue::cli_test::run;

fs::path fresh_dir(const std::string& name) {
  return mpcue::cli_test::fresh_dir("mpcue_hexapod_cli_", name);
}

// The legs of the trajectory against the preset's actuator limits, read independently.
void expect_legs_inside(const std::map<std::string, std::vector<double>>& cols,
                        const std::string& preset) {
  const mpcue::HexapodGeometry g = mpcue::hexapod_preset(preset);
  const double dt = cols.at("t")[1] - cols.at("t")[0];
  for (int i = 0; i < mpcue::kLegs; ++i) {
    const std::string leg = "leg_" + std::to_string(i + 1);
    ASSERT_TRUE(cols.count(leg)) << leg;
    const auto& L = cols.at(leg);
    ASSERT_EQ(L.size(), cols.at("t").size());
    for (std::size_t k = 0; k < L.size(); ++k) {
      ASSERT_TRUE(std::isfinite(L[k]));
      ASSERT_GE(L[k], g.actuators[i].min_length) << leg << " " << k;
      ASSERT_LE(L[k], g.actuators[i].max_length) << leg << " " << k;
      // The written lengths move no further in a tick than the velocity and acceleration
      // limits allow (the bang-bang bound), CSV rounding aside.
      if (k > 0) {
        const mpcue::ActuatorLimits& a = g.actuators[i];
        ASSERT_LE(std::abs(L[k] - L[k - 1]),
                  a.max_velocity * dt + a.max_acceleration * dt * dt / 4 + 1e-6);
      }
    }
    for (double v : cols.at(leg + "_velocity"))
      ASSERT_LE(std::abs(v), g.actuators[i].max_velocity + 1e-9);
  }
}

class HexapodRun : public ::testing::TestWithParam<std::string> {};

TEST_P(HexapodRun, DoubleSWithLegsInsideTheActuatorLimits) {
  const fs::path out = fresh_dir("double_s_" + GetParam());
  const Outcome o =
      run("run --no-plots --scenario double-s --algorithm washout --preprocess side-slip "
          "--platform " +
          GetParam() + " --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("actuators: legs"), std::string::npos) << o.output;
  const auto cols = read_csv(out / "trajectory.csv");
  expect_legs_inside(cols, GetParam());
  // The legs move: the run is not trivially inside.
  const auto& L = cols.at("leg_1");
  EXPECT_GT(*std::max_element(L.begin(), L.end()) - *std::min_element(L.begin(), L.end()), 0.02);
  const nlohmann::json m = read_json(out / "metrics.json");
  ASSERT_TRUE(m.contains("actuators"));
  EXPECT_EQ(m["actuators"]["violations"], 0);
  EXPECT_TRUE(m["actuators"].contains("limit_hits"));
  EXPECT_TRUE(m["actuators"]["limit_hits_per_leg"].contains("leg_6"));
  EXPECT_EQ(m["limit_violations"], 0);
  EXPECT_EQ(m["platform"], GetParam());
}

TEST_P(HexapodRun, TorcsLogWithLegsInsideTheActuatorLimits) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  ASSERT_TRUE(fs::exists(log)) << "the repository's TORCS lap is missing: " << log;
  const fs::path out = fresh_dir("torcs_" + GetParam());
  const Outcome o = run("run --no-plots --input " + log.string() +
                        " --algorithm washout --preprocess side-slip --platform " + GetParam() +
                        " --out " + out.string() + " --quiet");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  expect_legs_inside(read_csv(out / "trajectory.csv"), GetParam());
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_EQ(m["actuators"]["violations"], 0);
  EXPECT_EQ(m["non_finite_commands"], 0);
}

INSTANTIATE_TEST_SUITE_P(Presets, HexapodRun, ::testing::Values("generic-hexapod", "dim-hexapod"));

// The MPC over double-s on a hexapod, planning inside the legs ("legs", the default) or inside
// the Cartesian box only ("box"), into DIR/out (empty on failure).
fs::path mpc_double_s(const std::string& platform, const std::string& workspace,
                      const std::string& input = "--scenario double-s",
                      const std::string& live_guess = "linear",
                      const std::string& prediction = "track", const std::string& more = "") {
  const fs::path dir =
      fresh_dir("mpc_" + fs::path(platform).stem().string() + "_" + workspace + "_" + live_guess +
                "_" + prediction + (more.empty() ? "" : "_more"));
  fs::create_directories(dir);
  const fs::path config = dir / "workspace.toml";
  std::ofstream(config) << "[mpc]\nworkspace = \"" << workspace << "\"\nlive_guess = \""
                        << live_guess << "\"\nprediction = \"" << prediction << "\"\n"
                        << more;
  const Outcome o =
      run("run --no-plots " + input + " --algorithm mpc --preprocess side-slip --platform " +
          platform + " --quiet --config " + config.string() + " --out " + (dir / "out").string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  return o.exit_code == 0 ? dir / "out" : fs::path();
}

// The weights for a known future as the guess weights too ([mpc.guess.*]): the MPC issue 14's
// figures were measured with, before it had guess weights of its own.
std::string known_weights_on_a_guess() {
  const mpcue::MpcParameters p;
  std::ostringstream out;
  out << std::setprecision(17);
  for (const auto& [name, w] :
       {std::pair{"longitudinal", &p.longitudinal}, std::pair{"lateral", &p.lateral}}) {
    out << "[mpc.guess." << name << "]\nperceived_force = " << w->perceived_force
        << "\nperceived_rate = " << w->perceived_rate << "\nposition = " << w->position
        << "\nvelocity = " << w->velocity << "\nangle = " << w->angle << "\nrate = " << w->rate
        << "\nlinear_input = " << w->linear_input << "\nangular_input = " << w->angular_input
        << "\n";
  }
  return out.str();
}

// The MPC on dim-hexapod in the Cartesian box, run once for the tests that read it.
const fs::path& mpc_on_dim_hexapod() {
  static const fs::path out = mpc_double_s("dim-hexapod", "box");
  return out;
}

TEST(HexapodCli, MpcDrivenIntoTheStrokesStaysInsideThem) {
  // In the Cartesian box the MPC's combined corners need legs beyond their strokes
  // (docs/platform.md, workspace): the envelope must intervene, and every leg stay inside.
  const fs::path& out = mpc_on_dim_hexapod();
  ASSERT_FALSE(out.empty());
  const auto cols = read_csv(out / "trajectory.csv");
  expect_legs_inside(cols, "dim-hexapod");
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_GT(m["actuators"]["limit_hits"].get<int>(), 0);
  EXPECT_EQ(m["actuators"]["violations"], 0);
  EXPECT_EQ(m["actuators"]["forward_kinematics_failures"], 0);
  double limited = 0;
  for (double v : cols.at("actuator_limited")) limited += v;
  EXPECT_EQ(limited, m["actuators"]["limit_hits"].get<double>());
}

// Issue 14: the MPC that plans inside the legs (linearised every tick, docs/mpc.md "Leg
// constraints") against the one that plans in the Cartesian box, on the same hexapod and drive:
// the envelope (which the box MPC needs on most ticks) alters at most 1 % of the ticks, no leg
// leaves its stroke, no QP falls back, the linearised legs are within 1 mm RMS of the true ones
// over the horizon, and the tracking of f_x and f_y is better (ω_z is not, on dim-hexapod:
// docs/mpc.md).
class MpcLegs : public ::testing::TestWithParam<std::string> {};

TEST_P(MpcLegs, OnDoubleSTheEnvelopeRarelyActsAndTheForcesTrackBetter) {
  // With the decay guess and one set of weights, as issue 14's figures were measured: this
  // compares the workspaces. With the default linear guess the box MPC's f_y on generic-hexapod
  // improves to 1.44 m/s^2 and passes the legs' 1.50 (docs/mpc.md, "The linear guess"); with
  // the guess weights, which wash the platform's velocity out harder, the box MPC needs the
  // envelope less and tracks f_y at 1.45 against the legs' 1.47.
  const fs::path legs = mpc_double_s(GetParam(), "legs", "--scenario double-s", "decay", "track",
                                     known_weights_on_a_guess());
  const fs::path box = mpc_double_s(GetParam(), "box", "--scenario double-s", "decay", "track",
                                    known_weights_on_a_guess());
  ASSERT_FALSE(legs.empty());
  ASSERT_FALSE(box.empty());
  const auto cols = read_csv(legs / "trajectory.csv");
  expect_legs_inside(cols, GetParam());
  const nlohmann::json m = read_json(legs / "metrics.json");
  const nlohmann::json b = read_json(box / "metrics.json");
  const auto ticks = static_cast<double>(cols.at("t").size());
  double limited = 0;
  for (double v : cols.at("actuator_limited")) limited += v;
  EXPECT_LE(limited, 0.01 * ticks);
  EXPECT_GT(b["actuators"]["limit_hits"].get<double>(), 0.3 * ticks);  // what the legs remove
  EXPECT_EQ(m["actuators"]["violations"], 0);
  EXPECT_EQ(m["solver"]["fallbacks"], 0);
  EXPECT_EQ(m["solver"]["workspace"], "legs");
  EXPECT_EQ(b["solver"]["workspace"], "box");
  EXPECT_FALSE(b["solver"].contains("leg_linearisation_error_m"));
  const nlohmann::json& e = m["solver"]["leg_linearisation_error_m"];
  EXPECT_GT(e["samples"].get<double>(), 6 * ticks);
  EXPECT_LT(e["rms"].get<double>(), 1e-3);
  EXPECT_GT(e["rms"].get<double>(), 0.0);  // measured, not a placeholder
  for (const char* c : {"f_x", "f_y"})
    EXPECT_LT(m["channels"][c]["reference_rmse"].get<double>(),
              0.97 * b["channels"][c]["reference_rmse"].get<double>())
        << c;
}

INSTANTIATE_TEST_SUITE_P(Presets, MpcLegs, ::testing::Values("generic-hexapod", "dim-hexapod"));

TEST(HexapodCli, MpcPlansInsideTheLegsOnTheTorcsLap) {
  const fs::path log = fs::path(MPCUE_DATA_DIR) / "torcs_forza_berniw_100hz.csv";
  const fs::path out = mpc_double_s("dim-hexapod", "legs", "--input " + log.string());
  ASSERT_FALSE(out.empty());
  const auto cols = read_csv(out / "trajectory.csv");
  expect_legs_inside(cols, "dim-hexapod");
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_LE(m["actuators"]["limit_hits"].get<double>(),
            0.01 * static_cast<double>(cols.at("t").size()));
  EXPECT_EQ(m["solver"]["fallbacks"], 0);
  EXPECT_LT(m["solver"]["leg_linearisation_error_m"]["rms"].get<double>(), 1e-3);
}

TEST(HexapodCli, MpcWithTheTrueFutureLeavesTheEnvelopeAloneToo) {
  // With the true future on dim-hexapod the plans press the strokes harder than the default's
  // (docs/mpc.md, "Leg constraints"). The boxes about the last plan make QPs infeasible (it,
  // sampled at the new stage ends, is a trajectory the new stages cannot follow): they are
  // solved again about the last plan re-blocked onto the new stages, not at the unmargined
  // strokes (32 relaxed QPs before). And the legs arrive at their strokes no faster than the
  // envelope can brake them (before, it altered 109 ticks, then 110 with the re-blocking).
  const fs::path out =
      mpc_double_s("dim-hexapod", "legs", "--scenario double-s", "linear", "oracle");
  ASSERT_FALSE(out.empty());
  const auto cols = read_csv(out / "trajectory.csv");
  expect_legs_inside(cols, "dim-hexapod");
  const nlohmann::json m = read_json(out / "metrics.json");
  EXPECT_GT(m["solver"]["leg_relinearisations"].get<int>(), 0);
  EXPECT_LE(m["solver"]["relaxed_solves"].get<int>(), 3);
  EXPECT_EQ(m["solver"]["fallbacks"], 0);
  EXPECT_LE(m["actuators"]["limit_hits"].get<double>(),
            0.01 * static_cast<double>(cols.at("t").size()));
  EXPECT_EQ(m["actuators"]["violations"], 0);
}

TEST(HexapodCli, MpcKeepsSlowLegsWithinTheirVelocityLimit) {
  // dim-hexapod with legs of 0.3 m/s (a platform file): the strokes alone do not keep the
  // legs' rates; the rate boxes do (docs/mpc.md, "Leg constraints": without them the envelope
  // altered 672 of 1001 ticks).
  const fs::path dir = fresh_dir("slow_legs");
  fs::create_directories(dir);
  const Outcome shown = run("platforms --show dim-hexapod");
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  std::string toml = shown.output;
  const std::string fast = "\nmax_velocity = 0.8";
  const std::size_t at = toml.find(fast, toml.find("[hexapod.actuator]"));
  ASSERT_NE(at, std::string::npos) << toml;
  toml.replace(at, fast.size(), "\nmax_velocity = 0.3");
  std::ofstream(dir / "slow.toml") << toml;
  const fs::path out = mpc_double_s((dir / "slow.toml").string(), "legs");
  ASSERT_FALSE(out.empty());
  const auto cols = read_csv(out / "trajectory.csv");
  double limited = 0, fastest = 0;
  for (double v : cols.at("actuator_limited")) limited += v;
  for (int i = 1; i <= mpcue::kLegs; ++i)
    for (double v : cols.at("leg_" + std::to_string(i) + "_velocity"))
      fastest = std::max(fastest, std::abs(v));
  EXPECT_LE(limited, 0.01 * static_cast<double>(cols.at("t").size()));
  EXPECT_LE(fastest, 0.3 + 1e-9);
  EXPECT_GT(fastest, 0.2);  // the legs do move fast enough for the limit to matter
}

TEST(HexapodCli, PoseColumnsAreThePoseTheLegsTake) {
  // Issue 9, item 8: on a hexapod the platform_* columns, the specific force and angular
  // velocity the platform gives (and so the perceived signals) and workspace_use are those of the
  // motion the enveloped legs make, not the algorithm's desired pose. The truth: inverse
  // kinematics of the pose columns written in the test (support/hexapod_truth.hpp) reproduces
  // the leg columns in every row; the platform's specific force and body rates follow from the
  // pose columns by rigid-body kinematics.
  const fs::path& out = mpc_on_dim_hexapod();
  ASSERT_FALSE(out.empty());
  const auto cols = read_csv(out / "trajectory.csv");
  const mpcue::HexapodGeometry g = mpcue::hexapod_preset("dim-hexapod");
  const mpcue::PlatformLimits box = mpcue::platform_preset("dim-hexapod");
  const std::size_t n = cols.at("t").size();
  const auto& names = mpcue::kAxisNames;
  const auto col = [&](const std::string& name, std::size_t k) { return cols.at(name).at(k); };
  std::size_t rows_off_desired = 0;
  double worst_leg = 0.0, worst_rate = 0.0, worst_force = 0.0, worst_omega = 0.0;
  std::array<double, mpcue::kAxes> use{};
  for (std::size_t k = 0; k < n; ++k) {
    mpcue::PoseVector q, dq, ddq;
    for (int a = 0; a < mpcue::kAxes; ++a) {
      const std::string axis = names[static_cast<std::size_t>(a)];
      q[a] = col("platform_" + axis, k);
      dq[a] = col("platform_" + axis + "_velocity", k);
      ddq[a] = col("platform_" + axis + "_acceleration", k);
      const mpcue::AxisLimits& l = box.axes[static_cast<std::size_t>(a)];
      use[static_cast<std::size_t>(a)] =
          std::max(use[static_cast<std::size_t>(a)],
                   q[a] >= 0 ? q[a] / l.max_position : q[a] / l.min_position);
      if (std::abs(q[a] - col("desired_" + axis, k)) >
          (a < 3 ? 2e-3 : 0.1 * std::numbers::pi / 180)) {
        ++rows_off_desired;
        // Off the algorithm's pose only where the final limiter or the envelope intervened.
        EXPECT_TRUE(col("actuator_limited", k) == 1.0 || col("limited", k) == 1.0) << "row " << k;
      }
    }
    const mpcue::LegVector L = mpcue::test::leg_lengths_of(g, q);
    const mpcue::LegVector dL = mpcue::test::leg_rates_of(g, q, dq);
    for (int i = 0; i < mpcue::kLegs; ++i) {
      const std::string leg = "leg_" + std::to_string(i + 1);
      worst_leg = std::max(worst_leg, std::abs(L[i] - col(leg, k)));
      worst_rate = std::max(worst_rate, std::abs(dL[i] - col(leg + "_velocity", k)));
    }
    // f = R^T (a - g), g = (0, 0, -9.81); omega from R^T R' (R' by a central difference).
    const auto R = [](const mpcue::PoseVector& p) {
      return (Eigen::AngleAxisd(p[5], Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(p[4], Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
    };
    const Eigen::Vector3d f = R(q).transpose() * (ddq.head<3>() + Eigen::Vector3d(0, 0, 9.81)) -
                              Eigen::Vector3d(0, 0, 9.81);
    constexpr double h = 1e-6;
    const Eigen::Matrix3d W = R(q).transpose() * (R(q + h * dq) - R(q - h * dq)) / (2 * h);
    const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
    for (int c = 0; c < 3; ++c) {
      static const std::array<const char*, 3> fs{"f_x", "f_y", "f_z"},
          ws{"omega_x", "omega_y", "omega_z"};
      worst_force =
          std::max(worst_force, std::abs(f[c] - col(std::string("platform_") + fs[c], k)));
      worst_omega =
          std::max(worst_omega, std::abs(w[c] - col(std::string("platform_") + ws[c], k)));
    }
  }
  EXPECT_LT(worst_leg, 1e-6) << "m, inverse kinematics of the pose columns against the legs";
  EXPECT_LT(worst_rate, 1e-6) << "m/s, J q' of the pose columns against the leg velocities";
  EXPECT_LT(worst_force, 1e-6) << "m/s^2, platform specific force against the pose columns";
  EXPECT_LT(worst_omega, 1e-6) << "rad/s, platform angular velocity against the pose columns";
  // The envelope reshaped the motion (the run is not trivially consistent), and workspace_use
  // is that of the pose the legs take.
  EXPECT_GT(rows_off_desired, 50u);
  const nlohmann::json m = read_json(out / "metrics.json");
  for (int a = 0; a < mpcue::kAxes; ++a)
    EXPECT_NEAR(m["workspace_use"][names[static_cast<std::size_t>(a)]].get<double>(),
                use[static_cast<std::size_t>(a)], 1e-6)
        << names[static_cast<std::size_t>(a)];
}

TEST(HexapodCli, CartesianPlatformsHaveNoLegColumns) {
  const fs::path out = fresh_dir("cartesian");
  const Outcome o =
      run("run --no-plots --scenario double-s --algorithm washout --preprocess side-slip "
          "--platform generic-mid --quiet --out " +
          out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_FALSE(read_csv(out / "trajectory.csv").count("leg_1"));
  EXPECT_FALSE(read_json(out / "metrics.json").contains("actuators"));
}

TEST(HexapodCli, WorkspacePrintsRangesAndWritesPlots) {
  const fs::path out = fresh_dir("workspace");
  const Outcome o = run("workspace --platform dim-hexapod --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  // The data (C++) and the figures drawn from it (Python, mpcue.report).
  for (const char* f : {"workspace.json", "workspace_surge_pitch.csv", "workspace_sway_roll.csv",
                        "workspace_surge_pitch.png", "workspace_sway_roll.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(o.output.find("pitch"), std::string::npos);
  const nlohmann::json w = read_json(out / "workspace.json");
  // Heave: the closed form of pure heave reaching the top of the stroke (all legs alike).
  const mpcue::HexapodGeometry g = mpcue::dim_hexapod_geometry();
  const Eigen::Vector3d d = g.platform_joints[0] - g.base_joints[0];
  const double top = std::sqrt(std::pow(g.actuators[0].max_length, 2) - d.head<2>().squaredNorm()) -
                     g.neutral_height - d.z();
  EXPECT_NEAR(w["single_axis"]["z"][1].get<double>(), top, 1e-8);
  const double all = w["box_scale"]["all"];
  EXPECT_GT(all, 0.0);
  EXPECT_LT(all, w["box_scale"]["surge_pitch"].get<double>());
  // A combination: one axis alone reaches its whole range; a bad axis name is an error.
  const Outcome one = run("workspace --platform dim-hexapod --combination z --out " + out.string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(read_json(out / "workspace.json")["box_scale"]["combination"]["scale"], 1.0);
  const Outcome two =
      run("workspace --platform dim-hexapod --combination y,roll --out " + out.string());
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const nlohmann::json w2 = read_json(out / "workspace.json");
  EXPECT_NEAR(w2["box_scale"]["combination"]["scale"].get<double>(),
              w2["box_scale"]["sway_roll"].get<double>(), 1e-12);
  const Outcome axis = run("workspace --platform dim-hexapod --combination x,heave");
  EXPECT_EQ(axis.exit_code, 1);
  EXPECT_NE(axis.output.find("unknown axis 'heave'"), std::string::npos) << axis.output;
  // A Cartesian-only platform has no workspace to compute.
  const Outcome bad = run("workspace --platform generic-mid --out " + out.string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("no hexapod geometry"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("generic-hexapod"), std::string::npos) << bad.output;  // the choices
}

TEST(HexapodCli, PlatformFilesRoundTripAndRunWithTheRadiusAngleForm) {
  const fs::path dir = fresh_dir("files");
  fs::create_directories(dir);
  // The printed preset reads back to the same geometry.
  const Outcome shown = run("platforms --show dim-hexapod");
  ASSERT_EQ(shown.exit_code, 0) << shown.output;
  std::ofstream(dir / "dim.toml") << shown.output;
  const mpcue::PlatformDescription back =
      mpcue::resolve_platform_description((dir / "dim.toml").string());
  ASSERT_TRUE(back.hexapod);
  const mpcue::HexapodGeometry g = mpcue::dim_hexapod_geometry();
  for (int i = 0; i < mpcue::kLegs; ++i) {
    EXPECT_EQ(back.hexapod->base_joints[i], g.base_joints[i]);
    EXPECT_EQ(back.hexapod->platform_joints[i], g.platform_joints[i]);
    EXPECT_EQ(back.hexapod->actuators[i].max_jerk, g.actuators[i].max_jerk);
  }
  EXPECT_EQ(back.hexapod->neutral_height, g.neutral_height);
  EXPECT_EQ(back.limits.axes[4].min_position, mpcue::dim_hexapod_limits().axes[4].min_position);
  // A file with the radius/angle form, a neutral leg length and no Cartesian tables (derived).
  const std::string rig = R"(name = "my-rig"
[hexapod]
base_radius = 1.0
base_angles_deg = [-10, 10, 110, 130, 230, 250]
platform_radius = 0.6
platform_angles_deg = [-50, 50, 70, 170, 190, 290]
neutral_leg_length = 1.3
motion_reference_point = [0.0, 0.0, 0.6]
park = [0, 0, -0.22, 0, 0, 0]
[hexapod.actuator]
min_length = 1.1
max_length = 1.5
max_velocity = 0.8
max_acceleration = 10.0
max_jerk = 400.0
)";
  std::ofstream(dir / "rig.toml") << rig;
  const mpcue::PlatformDescription r =
      mpcue::resolve_platform_description((dir / "rig.toml").string());
  ASSERT_TRUE(r.hexapod);
  // The radius/angle form and the neutral leg length give the generic hexapod's geometry (built
  // in code from joint coordinates), and so its derived box.
  const mpcue::HexapodGeometry generic = mpcue::generic_hexapod_geometry();
  for (int i = 0; i < mpcue::kLegs; ++i) {
    EXPECT_LT((r.hexapod->base_joints[i] - generic.base_joints[i]).norm(), 1e-12) << i;
    EXPECT_LT((r.hexapod->platform_joints[i] - generic.platform_joints[i]).norm(), 1e-12) << i;
  }
  EXPECT_NEAR(r.hexapod->neutral_height, generic.neutral_height, 1e-12);
  const mpcue::PlatformLimits derived = mpcue::generic_hexapod_limits();
  for (int k = 0; k < mpcue::kAxes; ++k)
    EXPECT_NEAR(r.limits.axes[k].max_position, derived.axes[k].max_position, 1e-9);
  const fs::path out = dir / "run";
  const Outcome o =
      run("run --no-plots --scenario double-s --algorithm washout --preprocess side-slip "
          "--quiet --platform " +
          (dir / "rig.toml").string() + " --out " + out.string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(read_csv(out / "trajectory.csv").count("leg_6"));
  // Clear errors: neutral outside the stroke, unknown keys, missing actuator table.
  const auto expect_error = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(dir / "bad.toml") << text;
    const Outcome b =
        run("run --no-plots --scenario double-s --algorithm washout --quiet --platform " +
            (dir / "bad.toml").string() + " --out " + out.string());
    EXPECT_EQ(b.exit_code, 1) << text;
    EXPECT_NE(b.output.find(fragment), std::string::npos) << b.output;
  };
  std::string outside = rig;
  outside.replace(outside.find("max_length = 1.5"), 16, "max_length = 1.2");
  expect_error(outside, "neutral pose outside the stroke");
  std::string unknown = rig;
  unknown.replace(unknown.find("base_radius"), 11, "base_radiuz");
  expect_error(unknown, "unknown key 'hexapod.base_radiuz'");
  expect_error(rig.substr(0, rig.find("[hexapod.actuator]")), "missing table [hexapod.actuator]");
}

TEST(HexapodCli, PlatformsListsTheHexapods) {
  const Outcome o = run("platforms");
  ASSERT_EQ(o.exit_code, 0);
  for (const char* n : {"generic-mid", "dim-hexapod", "generic-hexapod"})
    EXPECT_NE(o.output.find(n), std::string::npos) << n;
}

}  // namespace
