#include "mpcue/platform/hexapod.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "mpcue/signals/attitude.hpp"

namespace mpcue {
namespace {

// Elementary rotations and their first and second derivatives with respect to the angle, for
// the Jacobian and the leg rates (product rule on R = Z Y X); R itself is signals/attitude.hpp.
enum class RotationAxis { kX, kY, kZ };

Eigen::Matrix3d elementary(RotationAxis axis, double angle, int derivative) noexcept {
  double c = std::cos(angle), s = std::sin(angle);
  // d/da (c, s) = (-s, c); d2/da2 (c, s) = (-c, -s); the constant 1 on the axis vanishes.
  double one = 1.0;
  if (derivative == 1) {
    const double c1 = -s, s1 = c;
    c = c1;
    s = s1;
    one = 0.0;
  } else if (derivative == 2) {
    c = -c;
    s = -s;
    one = 0.0;
  }
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  switch (axis) {
    case RotationAxis::kX:
      m << one, 0, 0, 0, c, -s, 0, s, c;
      break;
    case RotationAxis::kY:
      m << c, 0, s, 0, one, 0, -s, 0, c;
      break;
    case RotationAxis::kZ:
      m << c, -s, 0, s, c, 0, 0, 0, one;
      break;
  }
  return m;
}

// R(q) and its time derivatives for Euler angles e = (roll, pitch, yaw) with rates de and
// accelerations dde: R = Z Y X, product rule on the three factors.
struct RotationMotion {
  Eigen::Matrix3d R, dR, ddR;
};

RotationMotion rotation_motion(const Eigen::Vector3d& e, const Eigen::Vector3d& de,
                               const Eigen::Vector3d& dde) noexcept {
  const Eigen::Matrix3d X = elementary(RotationAxis::kX, e[0], 0);
  const Eigen::Matrix3d Y = elementary(RotationAxis::kY, e[1], 0);
  const Eigen::Matrix3d Z = elementary(RotationAxis::kZ, e[2], 0);
  const Eigen::Matrix3d X1 = elementary(RotationAxis::kX, e[0], 1) * de[0];
  const Eigen::Matrix3d Y1 = elementary(RotationAxis::kY, e[1], 1) * de[1];
  const Eigen::Matrix3d Z1 = elementary(RotationAxis::kZ, e[2], 1) * de[2];
  const Eigen::Matrix3d X2 = elementary(RotationAxis::kX, e[0], 2) * (de[0] * de[0]) +
                             elementary(RotationAxis::kX, e[0], 1) * dde[0];
  const Eigen::Matrix3d Y2 = elementary(RotationAxis::kY, e[1], 2) * (de[1] * de[1]) +
                             elementary(RotationAxis::kY, e[1], 1) * dde[1];
  const Eigen::Matrix3d Z2 = elementary(RotationAxis::kZ, e[2], 2) * (de[2] * de[2]) +
                             elementary(RotationAxis::kZ, e[2], 1) * dde[2];
  RotationMotion m;
  m.R = Z * Y * X;
  m.dR = Z1 * Y * X + Z * Y1 * X + Z * Y * X1;
  m.ddR = Z2 * Y * X + Z * Y2 * X + Z * Y * X2 + 2.0 * (Z1 * Y1 * X + Z1 * Y * X1 + Z * Y1 * X1);
  return m;
}

struct Core {
  Eigen::Vector3d m0;
  std::array<Eigen::Vector3d, kLegs> r;
  std::array<Eigen::Vector3d, kLegs> b;
};

Core core_of(const HexapodGeometry& g) {
  Core c;
  c.m0 = Eigen::Vector3d(0.0, 0.0, g.neutral_height) + g.motion_reference_point;
  for (int i = 0; i < kLegs; ++i) {
    c.r[i] = g.platform_joints[i] - g.motion_reference_point;
    c.b[i] = g.base_joints[i];
  }
  return c;
}

LegVector lengths(const Core& c, const PoseVector& q) noexcept {
  const Eigen::Matrix3d R = rotation_from_euler(q[3], q[4], q[5]);
  const Eigen::Vector3d m = c.m0 + q.head<3>();
  LegVector L;
  for (int i = 0; i < kLegs; ++i) L[i] = (m + R * c.r[i] - c.b[i]).norm();
  return L;
}

HexapodJacobian jacobian_of(const Core& c, const PoseVector& q) noexcept {
  const Eigen::Matrix3d X = elementary(RotationAxis::kX, q[3], 0);
  const Eigen::Matrix3d Y = elementary(RotationAxis::kY, q[4], 0);
  const Eigen::Matrix3d Z = elementary(RotationAxis::kZ, q[5], 0);
  const Eigen::Matrix3d R = Z * Y * X;
  const Eigen::Matrix3d R_roll = Z * Y * elementary(RotationAxis::kX, q[3], 1);
  const Eigen::Matrix3d R_pitch = Z * elementary(RotationAxis::kY, q[4], 1) * X;
  const Eigen::Matrix3d R_yaw = elementary(RotationAxis::kZ, q[5], 1) * Y * X;
  const Eigen::Vector3d m = c.m0 + q.head<3>();
  HexapodJacobian J;
  for (int i = 0; i < kLegs; ++i) {
    const Eigen::Vector3d l = m + R * c.r[i] - c.b[i];
    const Eigen::Vector3d n = l / l.norm();
    J.block<1, 3>(i, 0) = n.transpose();
    J(i, 3) = n.dot(R_roll * c.r[i]);
    J(i, 4) = n.dot(R_pitch * c.r[i]);
    J(i, 5) = n.dot(R_yaw * c.r[i]);
  }
  return J;
}

std::string prefix(const HexapodGeometry& g) {
  return "hexapod '" + (g.name.empty() ? std::string("unnamed") : g.name) + "': ";
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

std::array<Eigen::Vector3d, kLegs> joints_on_circle(double radius,
                                                    const std::array<double, kLegs>& angles,
                                                    double z) {
  std::array<Eigen::Vector3d, kLegs> j{};
  for (int i = 0; i < kLegs; ++i)
    j[i] = Eigen::Vector3d(radius * std::cos(angles[i]), radius * std::sin(angles[i]), z);
  return j;
}

double neutral_height_for_leg_length(const HexapodGeometry& g, int leg, double leg_length) {
  const Eigen::Vector3d d = g.platform_joints[leg] - g.base_joints[leg];
  const double horizontal2 = d.head<2>().squaredNorm();
  if (!(leg_length * leg_length > horizontal2))
    throw std::invalid_argument(prefix(g) + "leg " + std::to_string(leg + 1) +
                                " cannot reach its joints with length " +
                                std::to_string(leg_length) + " m");
  // The leg's vertical extent is the neutral height plus the joints' own heights.
  return std::sqrt(leg_length * leg_length - horizontal2) - d.z();
}

// A number as a person reads it: 3 significant digits (std::to_string gives a condition number
// of 1e35 as 36 digits).
std::string sane(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Joints all at one point or on one line cannot resist a rotation about that line: no length
// of the legs then fixes the pose (the kinematics is singular everywhere, not only at neutral).
void check_joint_spread(const std::array<Eigen::Vector3d, kLegs>& joints, const std::string& p,
                        const char* which) {
  Eigen::Matrix<double, kLegs, 3> centred;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& j : joints) mean += j / kLegs;
  for (int i = 0; i < kLegs; ++i) centred.row(i) = (joints[i] - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix<double, kLegs, 3>> svd(centred);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s[0] > 1e-6))
    throw std::invalid_argument(p + which + " joints all coincide: a hexapod needs them spread " +
                                "over a plane (check " + which + "_joints or " + which +
                                "_radius)");
  if (!(s[1] > 1e-6 * s[0]))
    throw std::invalid_argument(p + which + " joints are collinear (all on one line): nothing " +
                                "resists a rotation about that line (check " + which + "_joints)");
}

void validate(const HexapodGeometry& g) {
  const std::string p = prefix(g);
  for (int i = 0; i < kLegs; ++i) {
    const std::string leg = "leg " + std::to_string(i + 1);
    if (!finite(g.base_joints[i]) || !finite(g.platform_joints[i]))
      throw std::invalid_argument(p + leg + ": joint coordinates must be finite");
    const ActuatorLimits& a = g.actuators[i];
    if (!(std::isfinite(a.min_length) && std::isfinite(a.max_length) && a.min_length > 0.0 &&
          a.min_length < a.max_length))
      throw std::invalid_argument(p + leg + ": stroke needs finite 0 < min_length < max_length");
    if (!(std::isfinite(a.max_velocity) && a.max_velocity > 0.0 &&
          std::isfinite(a.max_acceleration) && a.max_acceleration > 0.0 &&
          std::isfinite(a.max_jerk) && a.max_jerk > 0.0))
      throw std::invalid_argument(
          p + leg + ": max_velocity, max_acceleration and max_jerk must be finite and > 0");
  }
  if (!finite(g.motion_reference_point))
    throw std::invalid_argument(p + "motion_reference_point must be finite");
  if (!(std::isfinite(g.neutral_height) && g.neutral_height > 0.0))
    throw std::invalid_argument(p + "neutral_height must be finite and > 0");
  if (!g.park.allFinite()) throw std::invalid_argument(p + "park pose must be finite");
  check_joint_spread(g.base_joints, p, "base");
  check_joint_spread(g.platform_joints, p, "platform");
  const Core c = core_of(g);
  const LegVector neutral = lengths(c, PoseVector::Zero());
  const LegVector park = lengths(c, g.park);
  for (int i = 0; i < kLegs; ++i) {
    const ActuatorLimits& a = g.actuators[i];
    const std::string leg = "leg " + std::to_string(i + 1);
    if (!(neutral[i] > a.min_length && neutral[i] < a.max_length))
      throw std::invalid_argument(p + "neutral pose outside the stroke: " + leg + " is " +
                                  std::to_string(neutral[i]) + " m, stroke [" +
                                  std::to_string(a.min_length) + ", " +
                                  std::to_string(a.max_length) + "] m");
    if (!(park[i] >= a.min_length && park[i] <= a.max_length))
      throw std::invalid_argument(p + "park pose outside the stroke: " + leg + " is " +
                                  std::to_string(park[i]) + " m, stroke [" +
                                  std::to_string(a.min_length) + ", " +
                                  std::to_string(a.max_length) + "] m");
  }
  // A singular configuration (e.g. coincident joints, all legs parallel, a flat platform with
  // vertical legs) leaves some motion unresisted and forward kinematics undefined.
  const Eigen::JacobiSVD<HexapodJacobian> svd(jacobian_of(c, PoseVector::Zero()));
  const auto& s = svd.singularValues();
  if (!(s[kLegs - 1] > 0.0 && s[0] / s[kLegs - 1] < 1e6))
    throw std::invalid_argument(
        p + "singular geometry: the Jacobian at neutral has condition number " +
        (s[kLegs - 1] > 0.0 ? sane(s[0] / s[kLegs - 1]) : std::string("infinite")) +
        " (at most 1e6): some motion is unresisted (legs parallel, or a flat platform with "
        "vertical legs?)");
}

HexapodKinematics::HexapodKinematics(HexapodGeometry geometry) : geometry_(std::move(geometry)) {
  validate(geometry_);
  const Core c = core_of(geometry_);
  m0_ = c.m0;
  r_ = c.r;
  neutral_lengths_ = lengths(c, PoseVector::Zero());
}

LegVector HexapodKinematics::leg_lengths(const PoseVector& pose) const noexcept {
  const Eigen::Matrix3d R = rotation_from_euler(pose[3], pose[4], pose[5]);
  const Eigen::Vector3d m = m0_ + pose.head<3>();
  LegVector L;
  for (int i = 0; i < kLegs; ++i) L[i] = (m + R * r_[i] - geometry_.base_joints[i]).norm();
  return L;
}

HexapodJacobian HexapodKinematics::jacobian(const PoseVector& pose) const noexcept {
  Core c{m0_, r_, geometry_.base_joints};
  return jacobian_of(c, pose);
}

LegStates HexapodKinematics::legs(const PlatformCommand& command) const noexcept {
  Eigen::Vector3d e, de, dde, t, v, a;
  for (int k = 0; k < 3; ++k) {
    t[k] = command.axes[k].position;
    v[k] = command.axes[k].velocity;
    a[k] = command.axes[k].acceleration;
    e[k] = command.axes[k + 3].position;
    de[k] = command.axes[k + 3].velocity;
    dde[k] = command.axes[k + 3].acceleration;
  }
  const RotationMotion rm = rotation_motion(e, de, dde);
  const Eigen::Vector3d m = m0_ + t;
  LegStates out{};
  for (int i = 0; i < kLegs; ++i) {
    const Eigen::Vector3d l = m + rm.R * r_[i] - geometry_.base_joints[i];
    const Eigen::Vector3d dl = v + rm.dR * r_[i];
    const Eigen::Vector3d ddl = a + rm.ddR * r_[i];
    const double L = l.norm();
    const double dL = l.dot(dl) / L;
    // L L' = l.l'  =>  L'^2 + L L'' = l'.l' + l.l''.
    out[i] = {L, dL, (dl.squaredNorm() + l.dot(ddl) - dL * dL) / L};
  }
  return out;
}

HexapodKinematics::Forward HexapodKinematics::forward(const LegVector& target,
                                                      const PoseVector& guess, int max_iterations,
                                                      double tolerance) const noexcept {
  Forward f;
  f.pose = guess.allFinite() ? guess : PoseVector::Zero();
  for (;;) {
    const LegVector residual = leg_lengths(f.pose) - target;
    f.residual = residual.cwiseAbs().maxCoeff();
    if (!std::isfinite(f.residual)) break;
    if (f.residual <= tolerance) {
      f.converged = true;
      break;
    }
    if (f.iterations >= max_iterations) break;
    const Eigen::PartialPivLU<HexapodJacobian> lu(jacobian(f.pose));
    const PoseVector step = lu.solve(residual);
    if (!step.allFinite()) break;
    f.pose -= step;
    ++f.iterations;
  }
  return f;
}

PlatformCommand HexapodKinematics::command(const LegStates& legs, const PoseVector& guess,
                                           bool* converged) const noexcept {
  LegVector L, dL, ddL;
  for (int i = 0; i < kLegs; ++i) {
    L[i] = legs[i].length;
    dL[i] = legs[i].velocity;
    ddL[i] = legs[i].acceleration;
  }
  const Forward f = forward(L, guess, 20, 1e-10);
  if (converged) *converged = f.converged;
  if (!f.converged) return command_at_rest(guess.allFinite() ? guess : PoseVector::Zero());
  const Eigen::PartialPivLU<HexapodJacobian> lu(jacobian(f.pose));
  const PoseVector dq = lu.solve(dL);
  PlatformCommand c = command_at_rest(f.pose);
  for (int k = 0; k < 6; ++k) c.axes[k].velocity = dq[k];
  // c(q, q') is L'' with zero pose acceleration.
  const LegStates bias = this->legs(c);
  LegVector b;
  for (int i = 0; i < kLegs; ++i) b[i] = bias[i].acceleration;
  const PoseVector ddq = lu.solve(ddL - b);
  for (int k = 0; k < 6; ++k) c.axes[k].acceleration = ddq[k];
  return c;
}

PoseVector pose_of(const PlatformCommand& command) noexcept {
  PoseVector q;
  for (int k = 0; k < 6; ++k) q[k] = command.axes[k].position;
  return q;
}

PlatformCommand command_at_rest(const PoseVector& pose) noexcept {
  PlatformCommand c;
  for (int k = 0; k < 6; ++k) c.axes[k].position = pose[k];
  return c;
}

}  // namespace mpcue
