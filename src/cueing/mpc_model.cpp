#include "mpcue/cueing/mpc_model.hpp"

#include <stdexcept>

#include "mpcue/signals/lti.hpp"
#include "mpcue/types.hpp"

namespace mpcue {

std::string_view to_string(MpcSubsystemKind kind) noexcept {
  switch (kind) {
    case MpcSubsystemKind::kLongitudinalPitch:
      return "longitudinal-pitch";
    case MpcSubsystemKind::kLateralRoll:
      return "lateral-roll";
    case MpcSubsystemKind::kVertical:
      return "vertical";
    case MpcSubsystemKind::kYaw:
      return "yaw";
  }
  return "?";
}

MpcSubsystemModel make_mpc_subsystem(MpcSubsystemKind kind, const VestibularParameters& vestibular,
                                     double sample_time) {
  MpcSubsystemModel m;
  m.kind = kind;
  const bool tilt =
      kind == MpcSubsystemKind::kLongitudinalPitch || kind == MpcSubsystemKind::kLateralRoll;
  const bool translation = kind != MpcSubsystemKind::kYaw;
  const bool rotation = kind != MpcSubsystemKind::kVertical;
  const int axis = kind == MpcSubsystemKind::kLongitudinalPitch ? 0
                   : kind == MpcSubsystemKind::kLateralRoll     ? 1
                                                                : 2;
  // Which rotation goes with which translation: x with pitch (index 1), y with roll (index 0).
  const int rot_axis = kind == MpcSubsystemKind::kLongitudinalPitch ? 1
                       : kind == MpcSubsystemKind::kLateralRoll     ? 0
                                                                    : 2;

  ContinuousStateSpace oto, scc;
  if (translation) oto = otolith_state_space(vestibular, axis);
  if (rotation) scc = semicircular_canal_state_space(vestibular, rot_axis);
  if (translation && oto.D.size() > 0 && oto.D(0, 0) != 0.0)
    throw std::invalid_argument("MPC model: the otolith model must be strictly proper");

  int n = 0;
  if (translation) {
    m.position = n++;
    m.velocity = n++;
  }
  if (rotation) {
    m.angle = n++;
    m.rate = n++;
  }
  const int oto0 = n;
  if (translation) n += oto.states();
  const int scc0 = n;
  if (rotation) n += scc.states();
  const int nu = (translation ? 1 : 0) + (rotation ? 1 : 0);

  m.A = Eigen::MatrixXd::Zero(n, n);
  m.B = Eigen::MatrixXd::Zero(n, nu);
  m.perceived_force = Eigen::RowVectorXd::Zero(n);
  m.perceived_rate = Eigen::RowVectorXd::Zero(n);
  int input = 0;
  if (translation) {
    m.linear_input = input++;
    m.A(m.position, m.velocity) = 1.0;
    m.B(m.velocity, m.linear_input) = 1.0;
    m.A.block(oto0, oto0, oto.states(), oto.states()) = oto.A;
    // Otolith input: the specific force a + (gravity component of the tilt).
    m.B.block(oto0, m.linear_input, oto.states(), 1) = oto.B;
    if (tilt) {
      const double sign = kind == MpcSubsystemKind::kLongitudinalPitch
                              ? -1.0
                              : 1.0;  // f_x = a - g theta, f_y = a + g phi
      m.A.block(oto0, m.angle, oto.states(), 1) = sign * kGravity * oto.B;
    }
    m.perceived_force.segment(oto0, oto.states()) = oto.C;
    m.has_force = true;
    m.force_channel = axis;
    m.linear_axis = static_cast<Axis>(axis);
  }
  if (rotation) {
    m.angular_input = input++;
    m.A(m.angle, m.rate) = 1.0;
    m.B(m.rate, m.angular_input) = 1.0;
    m.A.block(scc0, scc0, scc.states(), scc.states()) = scc.A;
    m.A.block(scc0, m.rate, scc.states(), 1) = scc.B;
    m.perceived_rate.segment(scc0, scc.states()) = scc.C;
    m.perceived_rate(m.rate) += scc.D(0, 0);
    m.has_rate = true;
    m.rate_channel = rot_axis;
    m.angular_axis = static_cast<Axis>(3 + rot_axis);
  }
  ContinuousStateSpace sys;
  sys.A = m.A;
  sys.B = m.B;
  sys.C = Eigen::MatrixXd::Zero(0, n);
  sys.D = Eigen::MatrixXd::Zero(0, nu);
  const DiscreteStateSpace d = discretize_zoh(sys, sample_time);
  m.Ad = d.Ad;
  m.Bd = d.Bd;
  return m;
}

}  // namespace mpcue
