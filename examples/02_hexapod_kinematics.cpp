// Example 2: a hexapod's kinematics with a preset (docs/platform.md, "Hexapod").
//
// Inverse kinematics: the six leg lengths that put the platform in a pose (x, y, z in m, roll,
// pitch, yaw in rad: the motion reference point's displacement from neutral and the platform's
// orientation). Forward kinematics: the pose that six leg lengths give (Newton's method from a
// guess). A round trip pose -> legs -> pose recovers the pose.
//
//   02_hexapod_kinematics [generic-hexapod|dim-hexapod]

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "mpcue/platform/hexapod.hpp"
#include "mpcue/platform/presets.hpp"

int main(int argc, char** argv) {
  const std::string preset = argc > 1 ? argv[1] : "generic-hexapod";
  try {
    const mpcue::HexapodKinematics hexapod(mpcue::hexapod_preset(preset));
    const mpcue::LegVector neutral = hexapod.neutral_lengths();
    std::printf("hexapod %s: neutral legs", hexapod.geometry().name.c_str());
    for (int i = 0; i < mpcue::kLegs; ++i) std::printf(" %.4f", neutral[i]);
    std::printf(" m\n");

    // A few poses: surge, heave, a roll (tilt coordination's), yaw, and all at once.
    const double poses[][6] = {{0.10, 0.0, 0.0, 0.0, 0.0, 0.0},
                               {0.0, 0.0, 0.08, 0.0, 0.0, 0.0},
                               {0.0, 0.0, 0.0, 0.10, 0.0, 0.0},
                               {0.0, 0.0, 0.0, 0.0, 0.0, 0.15},
                               {0.05, -0.04, 0.03, 0.05, -0.06, 0.08}};
    double worst_pose_error = 0.0;
    for (const auto& p : poses) {
      const mpcue::PoseVector pose = Eigen::Map<const mpcue::PoseVector>(p);
      const mpcue::LegVector legs = hexapod.leg_lengths(pose);  // inverse kinematics
      const mpcue::HexapodKinematics::Forward fk =
          hexapod.forward(legs, mpcue::PoseVector::Zero());  // forward, from neutral
      const double error = (fk.pose - pose).cwiseAbs().maxCoeff();
      worst_pose_error = std::max(worst_pose_error, error);
      std::printf("pose [%+.2f %+.2f %+.2f %+.2f %+.2f %+.2f] -> legs", p[0], p[1], p[2], p[3],
                  p[4], p[5]);
      for (int i = 0; i < mpcue::kLegs; ++i) std::printf(" %.4f", legs[i]);
      std::printf(" -> pose error %.1e (%d Newton steps%s)\n", error, fk.iterations,
                  fk.converged ? "" : ", NOT converged");
    }
    std::printf("worst round-trip pose error: %.1e\n", worst_pose_error);

    // Leg velocities from the Jacobian: heaving up at 0.1 m/s lengthens every leg.
    const mpcue::HexapodJacobian J = hexapod.jacobian(mpcue::PoseVector::Zero());
    mpcue::PoseVector heave_rate = mpcue::PoseVector::Zero();
    heave_rate[2] = 0.1;
    const mpcue::LegVector leg_rates = J * heave_rate;
    std::printf("heave 0.1 m/s at neutral -> leg rates");
    for (int i = 0; i < mpcue::kLegs; ++i) std::printf(" %.4f", leg_rates[i]);
    std::printf(" m/s\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "02_hexapod_kinematics: %s\n", e.what());
    return 1;
  }
  return 0;
}
